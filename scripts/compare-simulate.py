#!/usr/bin/env python3
"""The lockstep regression oracle: compares two `dartcatch-cli simulate --detail --json -` outputs
throw by throw (same area, miss distance to 1e-9 m) and prints every difference.

Usage: scripts/compare-simulate.py BEFORE.json AFTER.json   (exit 1 if any throw differs)
"""
import json
import sys


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    before, after = (json.load(open(p)) for p in sys.argv[1:])
    a, b = before["throws_detail"], after["throws_detail"]
    if len(a) != len(b):
        print(f"throw counts differ: {len(a)} vs {len(b)}")
        return 1
    differ = 0
    for x, y in zip(a, b):
        dmiss = abs(x["miss_mm"] - y["miss_mm"]) * 1e-3 if x["miss_mm"] is not None and y["miss_mm"] is not None else 0.0
        if x["area"] != y["area"] or dmiss > 1e-9 or x["fault"] != y["fault"]:
            differ += 1
            print(f"throw {x['index']}: {x['area']} {x['miss_mm']} mm -> {y['area']} {y['miss_mm']} mm"
                  f" (fault {x['fault']} -> {y['fault']})")
    print(f"{before['target']}: {len(a)} throws, {differ} differ; hits {before['hits']} -> {after['hits']}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
