#!/usr/bin/env bash
# report.html and summary.html in a real browser (headless Chromium): a 2 x 2
# oracle campaign swept and merged; a run's report.html (indoor-test2 seed 1)
# and the campaign's summary.html are each screenshotted (the PNG must not be
# blank: a blank page's rows hold one or two byte values, text and plots
# dozens), loaded with console logging (no console error), and loaded as a copy
# with a checking script appended (--dump-dom): every <svg> and every drawn plot
# element (boxes, medians, dots; map objects, cubes, paths, reactions; time
# series, markers; timeline bars and ticks) must have a non-zero rendered size,
# and each page must hold at least its expected number of them.
# Usage: scripts/sweep/test-browser.sh BUILD_DIR [WORK_DIR]
#   WORK_DIR kept afterwards (report.png and summary.png are the screenshots);
#   without it a temporary folder is used and removed.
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
printf 'scenarios: [indoor-test2, wall-pi]\nseeds: 1-2\nperception: oracle\npose: mocap\noptions: {max_time: 300}\n' \
  > "$WORK/campaign.yaml"
rm -rf "$WORK/sweep" "$WORK/summary"
"$ASV" sweep "$WORK/campaign.yaml" --out "$WORK/sweep" --jobs 2 2>/dev/null || fail "sweep"
"$ASV" sweep merge "$WORK/sweep" --out "$WORK/summary" 2>/dev/null || fail "merge"
browse() { timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$WORK/profile" \
  --window-size=1000,1600 "$@"; }

# check_page PAGE NAME SELECTOR MIN_ELEMENTS REQUIRED: every element SELECTOR
# matches must have a rendered size, there must be at least MIN_ELEMENTS of them,
# and every selector of the comma-separated REQUIRED must match at least one.
check_page() {
  local page=$1 name=$2 selector=$3 min=$4 required=$5 dir
  dir=$(dirname "$page")
  [ -s "$page" ] || fail "$name: no page at $page"
  browse --screenshot="$WORK/$name.png" "file://$page" > "$WORK/$name-screenshot.log" 2>&1 ||
    fail "$name: screenshot ($WORK/$name-screenshot.log)"
  python3 - "$WORK/$name.png" "$name" <<'PY' || fail "$name: the screenshot is blank"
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
print(f"test-browser: {sys.argv[2]}: screenshot {w} x {h}, {levels} distinct byte values in its (filtered) rows")
sys.exit(0 if levels >= 8 else 1)
PY
  browse --enable-logging=stderr --v=0 --dump-dom "file://$page" > "$WORK/$name-dom.html" 2> "$WORK/$name-console.log" ||
    fail "$name: load"
  if grep -E "CONSOLE.*(error|Error)|Uncaught" "$WORK/$name-console.log"; then fail "$name: console errors"; fi
  # A copy with a check appended: the title says how many plot elements there are and how many have no size.
  sed "s|</body>|<script>let bad=0,n=0;for(const e of document.querySelectorAll('$selector')){n++;const r=e.getBoundingClientRect();if(!(r.width>0\|\|r.height>0))bad++;}const miss='$required'.split(',').filter(s=>!document.querySelector(s)).join('+')\|\|'none';document.title='plot-check '+n+' '+bad+' '+miss;</script></body>|" \
    "$page" > "$dir/check-$name.html"
  browse --dump-dom "file://$dir/check-$name.html" > "$WORK/$name-check-dom.html" 2>/dev/null || fail "$name: load of the check page"
  rm -f "$dir/check-$name.html"
  local n bad miss
  read -r n bad miss < <(sed -n 's|.*<title>plot-check \([0-9]*\) \([0-9]*\) \([^<]*\)</title>.*|\1 \2 \3|p' "$WORK/$name-check-dom.html")
  [ -n "${n:-}" ] || fail "$name: the check page did not report"
  [ "$miss" = none ] || fail "$name: no element drawn for $miss"
  [ "$n" -ge "$min" ] && [ "$bad" -eq 0 ] || fail "$name: $bad of $n plot elements have no rendered size (at least $min expected)"
  echo "test-browser: $name: $n plot elements rendered with a size; no console error; screenshot $WORK/$name.png"
}

# A run's page: 2 map views + 4 time plots + the timeline (7 svg), the
# scenario's objects, the flown path, at least one planned path, the series,
# the timeline's bars.
check_page "$WORK/sweep/indoor-test2-oracle-mocap-s1/report.html" report \
  "svg, svg .object, svg .cube, svg .flown, svg .planned, svg .reaction, svg .series, svg .marker, svg .bar, svg .tick" 20 \
  "svg.mapview,svg.timeplot,svg.timeline,.object,.flown,.planned,path.series,.bar"
check_page "$WORK/summary/summary.html" summary "svg, svg .box, svg .median, svg .dot" 10 "svg,.box,.median,.dot"
echo "test-browser: PASS"
