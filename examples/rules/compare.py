#!/usr/bin/env python3
"""Compares learning series side by side (docs/your-team.md, step a): per series folder
(scripts/series.sh --out DIR) the games, the goals of each team, red's ball touches per game
and red's share of play in each role, averaged over its robots and games.

    examples/rules/compare.py logs/tutorial/red logs/tutorial/red_support
"""
import re
import sys
from collections import defaultdict

ROBOT = re.compile(r"^\s+red/\d+: touches (\d+),.*?; roles((?: [a-z_0-9]+ \d+%)*)")
FINAL = re.compile(r"^final: red (\d+) : (\d+) blue")


def series(folder):
    games, red, blue, touches = 0, 0, 0, 0
    shares = defaultdict(float)
    robots = 0
    with open(folder + "/summary.txt") as f:
        for line in f:
            if m := FINAL.match(line):
                games += 1
                red += int(m[1])
                blue += int(m[2])
            elif m := ROBOT.match(line):
                robots += 1
                touches += int(m[1])
                for role, pct in re.findall(r" ([a-z_0-9]+) (\d+)%", m[2]):
                    shares[role] += int(pct)
    if games == 0:
        sys.exit(f"compare: {folder}/summary.txt holds no finished game")
    return games, red, blue, touches / games, {r: s / robots for r, s in shares.items()}


def main(folders):
    if not folders:
        sys.exit(__doc__)
    rows = {f: series(f) for f in folders}
    roles = sorted({r for row in rows.values() for r in row[4]})
    print("series".ljust(28), "games  goals red:blue  red touches/game  " +
          "  ".join(f"{r} %" for r in roles))
    for f, (games, red, blue, touches, shares) in rows.items():
        cells = "  ".join(f"{shares.get(r, 0):{len(r) + 2}.0f}" for r in roles)
        print(f"{f:28} {games:5}  {red:>8}:{blue:<5}  {touches:16.1f}  {cells}")


if __name__ == "__main__":
    main(sys.argv[1:])
