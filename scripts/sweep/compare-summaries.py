#!/usr/bin/env python3
"""Compares two `asv sweep merge` summary.json files apart from the wall-clock
metrics they name (wall_clock_metrics). Exit 0 when equal, 1 with the first
differences printed otherwise.
Usage: compare-summaries.py A/summary.json B/summary.json"""
import json
import sys


def simulated(path):
    with open(path) as f:
        s = json.load(f)
    for g in s["groups"]:
        for name in s["wall_clock_metrics"]:
            g["metrics"].pop(name, None)
    return s


def diff(a, b, where, out):
    if type(a) is not type(b):
        out.append(f"{where}: {a!r} != {b!r}")
    elif isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{where}.{k}: only in {'B' if k not in a else 'A'}")
            else:
                diff(a[k], b[k], f"{where}.{k}", out)
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append(f"{where}: {len(a)} items != {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            diff(x, y, f"{where}[{i}]", out)
    elif a != b:
        out.append(f"{where}: {a!r} != {b!r}")


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    out = []
    diff(simulated(sys.argv[1]), simulated(sys.argv[2]), "summary", out)
    for line in out[:20]:
        print(line)
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())
