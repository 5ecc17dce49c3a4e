#!/usr/bin/env bash
# summary.html in a real browser (headless Chromium): a 2 x 2 oracle campaign
# swept and merged; the page is screenshotted (the PNG must not be blank: a
# blank page's rows hold one or two byte values, text and plots dozens), loaded with console logging (no console error), and a
# copy of it with a checking script appended is loaded with --dump-dom: every
# <svg> and every box, median and dot of the plots must have a non-zero
# rendered size.
# Usage: scripts/sweep/test-browser.sh BUILD_DIR [WORK_DIR]
# Exit 0 pass, 1 fail, 77 skipped (no chromium: apt-get install chromium).
set -euo pipefail
BUILD_DIR=$(cd "${1:?usage: test-browser.sh BUILD_DIR [WORK_DIR]}" && pwd)
ASV="$BUILD_DIR/app/asv"
[ -x "$ASV" ] || { echo "test-browser: no program at $ASV (build it first)" >&2; exit 1; }
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
[ -n "$CHROMIUM" ] || { echo "test-browser: SKIPPED: chromium is not installed (apt-get install chromium)"; exit 77; }
KEEP=${2:-}
WORK=${2:-$(mktemp -d /tmp/asv_browser.XXXXXX)}
mkdir -p "$WORK"
[ -n "$KEEP" ] || trap 'rm -rf "$WORK"' EXIT
fail() { echo "test-browser: FAIL: $*" >&2; exit 1; }
export LP_NUM_THREADS=1
printf 'scenarios: [indoor-test2, wall-pi]\nseeds: 1-2\nperception: oracle\npose: mocap\noptions: {max_time: 30}\n' \
  > "$WORK/campaign.yaml"
rm -rf "$WORK/sweep" "$WORK/summary"
"$ASV" sweep "$WORK/campaign.yaml" --out "$WORK/sweep" --jobs 2 2>/dev/null || fail "sweep"
"$ASV" sweep merge "$WORK/sweep" --out "$WORK/summary" 2>/dev/null || fail "merge"
page="$WORK/summary/summary.html"
browse() { timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$WORK/profile" \
  --window-size=1000,1600 "$@"; }

browse --screenshot="$WORK/summary.png" "file://$page" > "$WORK/screenshot.log" 2>&1 || fail "screenshot ($WORK/screenshot.log)"
python3 - "$WORK/summary.png" <<'PY' || fail "the screenshot is blank"
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, w = 8, b"", 0
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    if kind == b"IHDR": w, h = struct.unpack(">II", data[pos + 8:pos + 16])
    if kind == b"IDAT": idat += data[pos + 8:pos + 8 + n]
    pos += 12 + n
raw = zlib.decompress(idat)
levels = len(set(raw))
print(f"test-browser: screenshot {w} x {h}, {levels} distinct byte values in its (filtered) rows")
sys.exit(0 if levels >= 8 else 1)
PY

browse --enable-logging=stderr --v=0 --dump-dom "file://$page" > "$WORK/dom.html" 2> "$WORK/console.log" || fail "load"
if grep -E "CONSOLE.*(error|Error)|Uncaught" "$WORK/console.log"; then fail "console errors"; fi

# A copy with a check appended: the title says how many plot elements have no size.
sed 's|</body>|<script>let bad=0,n=0;for(const e of document.querySelectorAll("svg, svg .box, svg .median, svg .dot")){n++;const r=e.getBoundingClientRect();if(!(r.width>0\|\|r.height>0))bad++;}document.title="plot-check "+n+" "+bad;</script></body>|' \
  "$page" > "$WORK/summary/check.html"
browse --dump-dom "file://$WORK/summary/check.html" > "$WORK/check-dom.html" 2>/dev/null || fail "load of the check page"
read -r n bad < <(sed -n 's|.*<title>plot-check \([0-9]*\) \([0-9]*\)</title>.*|\1 \2|p' "$WORK/check-dom.html")
[ -n "${n:-}" ] || fail "the check page did not report"
[ "$n" -gt 10 ] && [ "$bad" -eq 0 ] || fail "$bad of $n plot elements have no rendered size"
echo "test-browser: $n plot elements rendered with a size; no console error; screenshot $WORK/summary.png"
echo "test-browser: PASS"
