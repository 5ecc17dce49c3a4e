#!/usr/bin/env bash
# Size limits of the module sources (STYLE.md): no non-test source file under
# core render datasets vision mapping planning sim executive app longer than
# MAX_FILE lines (600), no function body longer than MAX_FUNC lines (120).
# Usage: scripts/check-sizes.sh [SOURCE_DIR] [--top N]
#   exit 0 when every file and function is within the limits, 1 otherwise
#   (each offender printed as path:line: what); --top N also prints the N
#   largest files and longest functions.
#
# How functions are found (a scan, not a parser): comments, string and
# character literals and preprocessor lines are blanked first; then every `{`
# whose previous significant token is `)` -- optionally followed by const,
# noexcept, override, final, mutable, `-> type` or a member-initialiser list --
# opens a function body, unless the `(` matching that `)` follows if, for,
# while, switch or catch. Lambdas with a parameter list count as functions of
# their own (their lines also count towards the enclosing function). A
# function's length runs from the line of its name to the line of its closing
# brace, both included. Non-test: *_test.cc, *_testdata.h, test_util.h and
# test_worlds.h are skipped.
set -euo pipefail
SRC=.
TOP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --top) TOP=$2; shift 2 ;;
    *) SRC=$1; shift ;;
  esac
done
exec python3 - "$SRC" "$TOP" <<'PY'
import os, re, sys

MAX_FILE, MAX_FUNC = 600, 120
MODULES = "core render datasets vision mapping planning sim executive app".split()
src, top = sys.argv[1], int(sys.argv[2])
SKIP = re.compile(r"(_test\.cc|_testdata\.h|/test_util\.h|/test_worlds\.h)$")
CONTROL = {"if", "for", "while", "switch", "catch", "return", "sizeof", "decltype", "alignof", "noexcept",
           "static_assert", "requires"}
SUFFIX = {"const", "noexcept", "override", "final", "mutable", "volatile", "&", "&&"}


def blank(text):
    """Comments, literals and preprocessor lines replaced by spaces (newlines kept)."""
    out, i, n = [], 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":  # preprocessor line (with continuations)
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append(" \n"); i += 2; continue
                out.append(" "); i += 1
            continue
        if c == "\n":
            out.append(c); i += 1; line_start = True; continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" "); i += 1
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2); j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j])); i = j; continue
        m = re.match(r'R"([^(\s]*)\(', text[i:i + 20])
        if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j])); i = j; continue
        if c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" "); i += 1; continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i)); i = j + 1; continue
        out.append(c); i += 1
    return "".join(out)


TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|->|&&|::|\d[\w.']*|\S")


def functions(text):
    """(name, first line, last line) of every function body in text."""
    toks = []  # (token, line)
    for ln, line in enumerate(blank(text).split("\n"), 1):
        toks += [(m.group(0), ln) for m in TOKEN.finditer(line)]
    match = {}  # index of ')' -> index of its '('
    stack = []
    for k, (t, _) in enumerate(toks):
        if t == "(":
            stack.append(k)
        elif t == ")" and stack:
            match[k] = stack.pop()
    found, open_fn = [], []  # open_fn: stack of (brace index, name, start line) or None
    for k, (t, ln) in enumerate(toks):
        if t == "{":
            open_fn.append(head(toks, match, k))
        elif t == "}" and open_fn:
            f = open_fn.pop()
            if f is not None:
                found.append((f[0], f[1], ln))
    return found


def head(toks, match, k):
    """(name, line) when the '{' at k opens a function body, else None."""
    j = k - 1
    while j >= 0:
        t = toks[j][0]
        if t in SUFFIX:
            j -= 1; continue
        if t == ")" and j in match:
            p = match[j]
            before = toks[p - 1][0] if p > 0 else ""
            # A member-initialiser entry `name_(x)` or `name_{x}`: walk back to the ':'.
            q = p - 1
            while q > 0 and (re.match(r"[A-Za-z_]\w*$", toks[q][0]) or toks[q][0] in ("::", ",")):
                q -= 1
            if toks[q][0] == ":" and q > 0 and toks[q - 1][0] == ")" and (q - 1) in match:
                j = q - 1
                continue
            if before in CONTROL:
                return None
            if before in ("]", ">") or re.match(r"[A-Za-z_~]\w*$", before) or before == "operator":
                name_tok = p - 1
                if before == "]":  # lambda: its name is where it is bound, if anywhere
                    lb = name_tok
                    while lb > 0 and toks[lb][0] != "[":
                        lb -= 1
                    name = "lambda"
                    if lb >= 2 and toks[lb - 1][0] == "=":
                        name = "lambda " + toks[lb - 2][0]
                    return (name, toks[lb][1])
                if before == ">":  # a templated name such as Foo<T>::Bar
                    return (toks[p - 1][0], toks[p - 1][1])
                name = before
                q = name_tok
                while q >= 2 and toks[q - 1][0] == "::":
                    name = toks[q - 2][0] + "::" + name
                    q -= 2
                return (name, toks[name_tok][1])
            return None
        if t == "]":  # a lambda without a parameter list: [&] { ... }
            return None
        # `-> type` of a trailing return: skip back over the type to the ')'.
        q = j
        while q >= 0 and toks[q][0] not in ("->", ";", "{", "}", ")"):
            q -= 1
        if q >= 0 and toks[q][0] == "->" and q > 0 and toks[q - 1][0] in SUFFIX | {")"}:
            j = q - 1
            continue
        return None
    return None


files = []
for m in MODULES:
    for root, _, names in os.walk(os.path.join(src, m)):
        for nm in names:
            p = os.path.join(root, nm)
            if nm.endswith((".cc", ".h")) and not SKIP.search(p):
                files.append(p)
bad = 0
sizes, funcs = [], []
for p in sorted(files):
    text = open(p, encoding="utf-8", errors="replace").read()
    rel = os.path.relpath(p, src)
    n = text.count("\n")
    sizes.append((n, rel))
    if n > MAX_FILE:
        print(f"{rel}:1: {n} lines (limit {MAX_FILE})"); bad += 1
    for name, a, b in functions(text):
        length = b - a + 1
        funcs.append((length, rel, a, name))
        if length > MAX_FUNC:
            print(f"{rel}:{a}: function {name} is {length} lines (limit {MAX_FUNC})"); bad += 1
if top:
    print(f"-- {top} largest files (lines)")
    for n, rel in sorted(sizes, reverse=True)[:top]:
        print(f"{n:6d} {rel}")
    print(f"-- {top} longest functions (lines)")
    for length, rel, a, name in sorted(funcs, reverse=True)[:top]:
        print(f"{length:6d} {rel}:{a} {name}")
print(f"check-sizes: {len(files)} files, {len(funcs)} functions, {bad} over the limits")
sys.exit(1 if bad else 0)
PY
