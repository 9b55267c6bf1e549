#!/usr/bin/python3
"""The shipped blocked fields (issue 41, docs/model.md §4), made again by:

    scripts/make_fields.py [--check]

scenarios/fields/city.pgm    a 50 x 50 heightmap of city blocks: 6 x 6 blocks of
                             buildings between streets two cells wide, each block
                             its own height (12-60 m, one grey level a metre);
                             scenarios/city.yaml sees it from a street corner.
scenarios/fields/valley.csv  a 50 x 50 heightmap in metres: a valley running north
                             to south between two ridges, a spur across its
                             floor; scenarios/valley.yaml sees it from the floor.

Deterministic (a fixed seed, no numpy). --check rewrites nothing and exits 1
when a shipped file differs from what this script makes.
"""
import math
import os
import random
import sys

SIZE = 50
HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "fields")


def city():
    rng = random.Random(41)
    block = 8  # 6 cells of buildings, 2 of street
    heights = {}
    rows = []
    for y in range(SIZE):
        row = []
        for x in range(SIZE):
            if x % block < 2 or y % block < 2:
                row.append(0)  # a street
                continue
            key = (x // block, y // block)
            if key not in heights:
                heights[key] = rng.randint(12, 60)
            row.append(heights[key])
        rows.append(row)
    lines = ["P2", "# scripts/make_fields.py: city blocks, one grey level a metre", f"{SIZE} {SIZE}", "255"]
    lines += [" ".join(str(v) for v in row) for row in rows]
    return "\n".join(lines) + "\n"


def valley():
    rows = []
    for y in range(SIZE):
        row = []
        for x in range(SIZE):
            across = abs(x - 24.5)
            ridge = 70 * math.exp(-((across - 15) / 4.0) ** 2)   # the two ridges
            outside = 15 if across > 15 else 0                     # the land beyond them
            spur = 45 * math.exp(-((y - 18) / 2.5) ** 2) * (1 if x < 30 else 0)  # a spur from the west
            row.append(round(max(ridge, outside) + spur, 1))
        rows.append(row)
    return "\n".join(",".join(f"{v:g}" for v in row) for row in rows) + "\n"


def main():
    check = "--check" in sys.argv[1:]
    stale = []
    for name, text in (("city.pgm", city()), ("valley.csv", valley())):
        path = os.path.join(HERE, name)
        if check:
            if not os.path.exists(path) or open(path).read() != text:
                stale.append(name)
            continue
        os.makedirs(HERE, exist_ok=True)
        with open(path, "w") as out:
            out.write(text)
        print(f"wrote {os.path.relpath(path)}")
    if stale:
        print("not what scripts/make_fields.py makes: " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
