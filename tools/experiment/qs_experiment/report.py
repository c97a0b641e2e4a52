"""The experiment report (docs/experiments.md) generated from a results file: what was run,
per C a game-by-game table (score, winner, red's role shares, red's top rules), three plots
(goal difference per game for every C on one chart, red's role shares per game, the weights
of red's top rules over the games; matplotlib, PNG), the paper's reported outcomes side by
side with what was measured, and the experiment file's keys. With several replicates per C
every figure is the mean over replicates with a 95 % interval (Student t). Reads the
results file; writes the report and its PNGs. Costs about a second (matplotlib)."""

import datetime
import json
import math
import os
import sqlite3
from collections import defaultdict

from . import outcomes, schema

# two-sided 95 % Student t quantiles by degrees of freedom (1..30); 1.96 beyond
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
       2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def mean_ci(values):
    """(mean, half width of the 95 % interval or None for one value)."""
    v = [x for x in values if x is not None and not math.isnan(x)]
    if not v:
        return float("nan"), None
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, None
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    t = T95[len(v) - 2] if len(v) - 1 <= len(T95) else 1.96
    return m, t * sd / math.sqrt(len(v))


def fmt(m, h, digits=1, unit=""):
    if m != m:
        return "n/a"
    text = f"{m:.{digits}f}{unit}"
    return text if h is None else f"{text} ± {h:.{digits}f}{unit}"


class Data:
    """The results file in memory: games by (C, replicate, game), red's shares and weights."""

    def __init__(self, path):
        db = sqlite3.connect(path)
        self.path = path
        self.description = dict(db.execute("SELECT key, value FROM experiment"))
        cols = [c[1] for c in db.execute("PRAGMA table_info(games)")]
        self.games = [dict(zip(cols, r)) for r in db.execute("SELECT * FROM games ORDER BY C DESC, replicate, game")]
        self.Cs = sorted({g["C"] for g in self.games}, reverse=True)
        self.replicates = sorted({g["replicate"] for g in self.games})
        self.by = {(g["C"], g["replicate"], g["game"]): g for g in self.games}
        key_of = {(g["series"], g["game"]): (g["C"], g["replicate"], g["game"]) for g in self.games}
        self.shares = defaultdict(lambda: defaultdict(float))  # key -> role -> mean share over red robots
        self.red_robots = defaultdict(set)
        for series, game, robot in db.execute("SELECT series, game, robot FROM robots WHERE team = 'red'"):
            self.red_robots[key_of[(series, game)]].add(robot)
        for series, game, robot, role, share in db.execute(
                "SELECT series, game, robot, role, share FROM roles WHERE robot LIKE 'red/%'"):
            k = key_of[(series, game)]
            self.shares[k][role] += share / max(1, len(self.red_robots[k]))
        self.weights = defaultdict(lambda: defaultdict(list))  # key -> rule -> [end weight per red robot]
        self.start = defaultdict(lambda: defaultdict(list))
        for series, game, robot, rule, w0, w1 in db.execute(
                "SELECT series, game, robot, rule, weight_start, weight_end FROM weights WHERE robot LIKE 'red/%'"):
            self.weights[key_of[(series, game)]][rule].append(w1)
            self.start[key_of[(series, game)]][rule].append(w0)
        self.touches = defaultdict(lambda: defaultdict(int))  # key -> team -> touches
        for series, game, team, touches in db.execute("SELECT series, game, team, touches FROM robots"):
            self.touches[key_of[(series, game)]][team] += touches
        db.close()

    def games_of(self, C):
        return sorted({g for (c, _, g) in self.by if c == C})

    def team_weight(self, key, rule, start=False):
        w = (self.start if start else self.weights)[key].get(rule, [])
        return sum(w) / len(w) if w else float("nan")

    def across(self, C, game, f):
        """f(key) for every replicate that has this game: mean and 95 % half width."""
        return mean_ci([f((C, r, game)) for r in self.replicates if (C, r, game) in self.by])

    def roles(self):
        return sorted({role for s in self.shares.values() for role in s})

    def top_rules(self, C, n, game=None):
        """Red's n rules of highest team-mean weight at the end of `game` (default: the last)."""
        game = game or max(self.games_of(C))
        rules = {rule for r in self.replicates for rule in self.weights.get((C, r, game), {})}
        mean = {rule: self.across(C, game, lambda k: self.team_weight(k, rule))[0] for rule in rules}
        return sorted(rules, key=lambda rule: -mean[rule])[:n]


def goal_diff(data, k):
    g = data.by[k]
    return g["score_red"] - g["score_blue"]


def _what_was_run(d: Data) -> list:
    desc = d.description
    walls = [g["wall_s"] for g in d.games]
    ends = [datetime.datetime.fromisoformat(g["finished_at"]) for g in d.games]
    starts = [e - datetime.timedelta(seconds=g["wall_s"]) for e, g in zip(ends, d.games)]
    stretches = _stretches(sorted(zip(starts, ends)))
    seeds = sorted({g["seed"] for g in d.games})
    played = [g["match_time_s"] or 0 for g in d.games]
    per_c = ", ".join(f"{len([g for g in d.games if g['C'] == c])} at C = {c:g}" for c in d.Cs)
    return [
        "## What was run", "",
        f"- Experiment `{desc.get('name', '?')}`: match file `{desc.get('match', '?')}`"
        f"{'' if desc.get('duration', 'null') == 'null' else ', ' + desc['duration'] + ' s per game'}"
        f"{_teams(desc)}; B = {desc.get('B')}, epsilon = {desc.get('epsilon')} per 200 ms; "
        f"{_selection(desc)}"
        f"{desc.get('games')} games per series planned, {len(d.replicates)} replicate(s) per C.",
        f"- Games in this file: {len(d.games)} ({per_c}); seeds {_ranges(seeds)}; "
        f"{sum(played) / max(1, len(played)):.0f} s of play per game on average.",
        "- Wall time: " + "; ".join(f"{n} games in {(b - a).total_seconds() / 60:.1f} min from {a:%Y-%m-%d %H:%M}"
                                     for a, b, n in stretches) + "; "
        f"{sum(walls) / 60:.1f} min of game wall time in all, median {sorted(walls)[len(walls) // 2]:.0f} s per game "
        f"(games of different series run side by side).",
        f"- Games whose launcher reported a degraded run (exit 1): "
        f"{sum(1 for g in d.games if g['exit_code'] == 1)}.", ""]


def _stretches(intervals):
    """The runs: games whose wall intervals overlap or follow within a minute, as (start, end, games)."""
    out = []
    for a, b in intervals:
        if out and (a - out[-1][1]).total_seconds() < 60:
            out[-1] = (out[-1][0], max(out[-1][1], b), out[-1][2] + 1)
        else:
            out.append((a, b, 1))
    return out


def _selection(desc: dict) -> str:
    """The rule selection the experiment set, if it set one."""
    value = json.loads(desc.get("selection", "null"))
    return "" if value is None else f"rule selection {value} (docs/strategy.md); "


def _teams(desc):
    red, blue = desc.get("red", "null"), desc.get("blue", "null")
    if red == "null" and blue == "null":
        return ""
    match = "the match's"
    return f", {match if red == 'null' else red} red v {match if blue == 'null' else blue} blue"


def _ranges(values):
    out, i = [], 0
    while i < len(values):
        j = i
        while j + 1 < len(values) and values[j + 1] == values[j] + 1:
            j += 1
        out.append(f"{values[i]}" if i == j else f"{values[i]}-{values[j]}")
        i = j + 1
    return ", ".join(out)


def _shares_text(shares, n=4):
    top = sorted(shares.items(), key=lambda kv: -kv[1])[:n]
    return ", ".join(f"{role} {100 * s:.0f}%" for role, s in top if s >= 0.005) or "-"


def _per_c_table(d: Data, C) -> list:
    many = len(d.replicates) > 1
    head = ("| game | seeds | scores red:blue | goal difference | red wins | red role shares | red's top rules (weight) |"
            if many else "| game | seed | score red:blue | winner | red touches | blue touches | red role shares | "
                         "red's top rules (weight) |")
    lines = [f"### C = {C:g}", "", head, "|" + "---|" * (7 if many else 8)]
    for game in d.games_of(C):
        keys = [(C, r, game) for r in d.replicates if (C, r, game) in d.by]
        shares = defaultdict(float)
        for k in keys:
            for role, s in d.shares[k].items():
                shares[role] += s / len(keys)
        rules = ", ".join(f"{rule} {d.across(C, game, lambda k, r=rule: d.team_weight(k, r))[0]:.0f}"
                          for rule in d.top_rules(C, 3, game))
        if many:
            scores = ", ".join(f"{d.by[k]['score_red']}:{d.by[k]['score_blue']}" for k in keys)
            gd = fmt(*d.across(C, game, lambda k: goal_diff(d, k)))
            wins = sum(d.by[k]["winner"] == "red" for k in keys)
            lines.append(f"| {game} | {', '.join(str(d.by[k]['seed']) for k in keys)} | {scores} | {gd} | "
                         f"{wins}/{len(keys)} | {_shares_text(shares)} | {rules} |")
        else:
            g = d.by[keys[0]]
            lines.append(f"| {game} | {g['seed']} | {g['score_red']}:{g['score_blue']} | {g['winner']} | "
                         f"{d.touches[keys[0]]['red']} | {d.touches[keys[0]]['blue']} | {_shares_text(shares)} | "
                         f"{rules} |")
    return lines + [""]


RUNNING = """## Running it

```
./quadsoccer experiment deploy/experiments/paper.yaml [--jobs J] [--games N] [--replicates R] [--results-dir DIR]
./quadsoccer experiment --report logs/experiments/paper/results.db --out docs/experiments.md
```

- Each value of C (and each replicate) is a **series**: games played one after another, the
  red robots' learned weights saved at the end of each game and loaded at the start of the
  next (fresh weights at game 1). Series are independent: up to `jobs` of them run at once,
  each as its own match on its own DDS domain (`domain_first` + k), with one progress line
  (games done, the game each series is playing and for how long, elapsed time, estimate).
- Replicate r of every C plays the seeds `first_seed + (r-1)*games` onwards, so the replicates
  of one C have disjoint seeds and the C values are compared on the same seeds.
- **Resume**: Ctrl-C or a kill stops the running games (exit 130); the same command again
  starts each series at its first unfinished game, from the weights its last finished game
  ended with (kept per game in `series/<id>/weights-after-gameN/`). A results folder made by
  another experiment file (other B, epsilon, games, match, teams or seeds) is refused.
- **Results**, under `logs/experiments/<name>/` (or `out`, `--results-dir`): `results.db`
  (SQLite; tables `games`: series, C, B, epsilon, replicate, game, seed, score, winner,
  match time, wall time, launcher exit code, hash trail digest, recording; `robots`: touches,
  goals, falls per robot; `roles`: seconds and share of play time per robot and role;
  `weights`: per robot and rule name the weight at the game's start and end), `results.csv`
  (one row per game and robot, with role shares and end weights as columns) and per series
  its match file and per game the recording (`gameN.db`), the launcher's output and its
  `--summary` JSON, from which the results are read.
- **More machines**: `./quadsoccer experiment FILE --emit-jobs jobs.txt` writes one command per
  series to `jobs.txt` (`parallel --jobs 2 < jobs.txt` on one machine, `parallel --sshlogin
  host1,host2 < jobs.txt` over several, which need the tree and its build at the same path and
  a shared results folder) and `jobs.txt.slurm` (`sbatch jobs.txt.slurm`: a job array, task i
  runs line i+1). Each job writes its own folder under `<out>/jobs/`;
  `./quadsoccer experiment --merge <out>/jobs/* --into DIR [--out REPORT.md]` folds them into
  one results file (refusing a game found twice) and writes the report.
- Exit codes: 0 every game played, 1 a game failed twice (its series stops there; the
  line names the game's output), 2 bad input (one line naming the file and line, the key and
  what is wrong), 130 interrupted.

The experiment file's keys:

| key | type | unit | default | range | meaning |
|---|---|---|---|---|---|
""".splitlines()


def _same_course(d: Data) -> list:
    """Games on the same seed and replicate whose whole course (hash trail) is the same at two C."""
    if len(d.Cs) < 2:
        return []
    lines = ["## How much C changed the games", "",
             "Games of two series on the same seed start from the same weights (500) and the same world; they "
             "part only once a touch has rewarded a rule by a different C enough to change a selection. A game "
             "with the same hash trail digest at two values of C was the same match tick for tick.", "",
             "| C | C | games on the same seeds | identical (same hash trail) | first game that differs |",
             "|---|---|---:|---:|---|"]
    for i, a in enumerate(d.Cs):
        for b in d.Cs[i + 1:]:
            pairs = [(d.by[(a, r, g)], d.by[(b, r, g)]) for (c, r, g) in sorted(d.by) if c == a and (b, r, g) in d.by]
            same = [x["digest"] is not None and x["digest"] == y["digest"] for x, y in pairs]
            first = next((x["game"] for (x, _), s in zip(pairs, same) if not s), None)
            lines.append(f"| {a:g} | {b:g} | {len(pairs)} | {sum(same)} | {first if first else '-'} |")
    if json.loads(d.description.get("selection", "null")) != "proportional":
        lines += ["", "Under the highest-weight selection a different C changes a selection only near a threshold "
                  "that few comparisons reach; `selection: proportional` in the experiment file makes every draw "
                  "depend on C (docs/strategy.md, \"Selection policy\")."]
    return lines + [""]


def write(results: str, out: str, img_dir: str) -> None:
    try:
        from . import plots
    except ImportError as e:
        raise schema.ExperimentError(f"the plots need matplotlib ({e}): apt-get install python3-matplotlib") from None
    d = Data(results)
    if not d.games:
        raise schema.ExperimentError(f"{results}: holds no finished game")
    os.makedirs(img_dir, exist_ok=True)
    images = plots.draw(d, img_dir)
    rel = os.path.relpath(img_dir, os.path.dirname(os.path.abspath(out)))
    lines = ["# Learning experiments", "",
             f"Generated by `./quadsoccer experiment --report {results} --out {out}` from that results file; do not "
             "edit by hand (the same command rewrites it). Red plays the learning rules, blue the fixed four-point model. With one replicate "
             "per C every figure is one game; with several, the mean over replicates ± the half width of its 95 % "
             "interval (Student t).", ""]
    lines += _what_was_run(d)
    lines += ["## Game by game", "",
              "Role shares: the share of red's play time in each role (mean of red's robots). Top rules: red's rules "
              "of highest weight at the end of the game (mean of red's robots); every weight starts at 500.", ""]
    for C in d.Cs:
        lines += _per_c_table(d, C)
    lines += _same_course(d)
    lines += ["## Plots", ""]
    for title, name in images:
        lines += [f"![{title}]({rel}/{name})", ""]
    lines += outcomes.section(d)
    lines += RUNNING
    lines += ["| " + " | ".join(f"`{c}`" if i == 0 else c for i, c in enumerate(row)) + " |" for row in schema.key_rows()]
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
