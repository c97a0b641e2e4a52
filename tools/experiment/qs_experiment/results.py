"""The results file of an experiment (SQLite, one file): one row per game, its robots, their
role seconds and their learned weights by rule name (at the game's start and end), and
the experiment's description. Written one game at a time, each in one transaction, so an
interrupted experiment keeps exactly its finished games. Also the CSV export (one row per
game and robot) and the merge of several results files. Costs a few ms per game."""

import csv
import json
import sqlite3
from dataclasses import dataclass

SCHEMA = """
CREATE TABLE IF NOT EXISTS experiment (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS games (
  series TEXT NOT NULL, C REAL NOT NULL, B REAL NOT NULL, epsilon REAL NOT NULL,
  replicate INTEGER NOT NULL, game INTEGER NOT NULL, seed INTEGER NOT NULL,
  score_red INTEGER NOT NULL, score_blue INTEGER NOT NULL, winner TEXT NOT NULL,
  match_time_s REAL, wall_s REAL NOT NULL, exit_code INTEGER NOT NULL, degraded TEXT NOT NULL,
  digest TEXT, recording TEXT, finished_at TEXT NOT NULL,
  PRIMARY KEY (series, game));
CREATE TABLE IF NOT EXISTS robots (
  series TEXT NOT NULL, game INTEGER NOT NULL, robot TEXT NOT NULL, team TEXT NOT NULL,
  touches INTEGER NOT NULL, goals INTEGER NOT NULL, falls INTEGER NOT NULL, lost TEXT NOT NULL,
  PRIMARY KEY (series, game, robot));
CREATE TABLE IF NOT EXISTS roles (
  series TEXT NOT NULL, game INTEGER NOT NULL, robot TEXT NOT NULL, role TEXT NOT NULL,
  seconds REAL NOT NULL, share REAL NOT NULL,
  PRIMARY KEY (series, game, robot, role));
CREATE TABLE IF NOT EXISTS weights (
  series TEXT NOT NULL, game INTEGER NOT NULL, robot TEXT NOT NULL, rule TEXT NOT NULL,
  weight_start REAL NOT NULL, weight_end REAL NOT NULL,
  PRIMARY KEY (series, game, robot, rule));
"""
TABLES = ("games", "robots", "roles", "weights")


@dataclass
class GameRow:
    series: str
    C: float
    B: float
    epsilon: float
    replicate: int
    game: int
    seed: int
    summary: dict  # the launcher's --summary JSON
    wall_s: float
    start_weights: dict  # robot -> {rule: weight}
    end_weights: dict
    recording: str
    finished_at: str


def winner(red: int, blue: int) -> str:
    return "red" if red > blue else "blue" if blue > red else "draw"


class Results:
    def __init__(self, path: str):
        self.path = path
        self.db = sqlite3.connect(path, timeout=30, check_same_thread=False)
        self.db.executescript(SCHEMA)

    def close(self):
        self.db.close()

    def describe(self, pairs: dict) -> None:
        """Stores the experiment's description; a stored one must match (same experiment)."""
        stored = dict(self.db.execute("SELECT key, value FROM experiment"))
        for k, v in pairs.items():
            if k in stored and stored[k] != v:
                raise ValueError(f"{self.path} holds results of another experiment ({k} {stored[k]}, not {v}); "
                                 "use another out folder or delete it")
        with self.db:
            self.db.executemany("INSERT OR IGNORE INTO experiment VALUES (?, ?)", list(pairs.items()))

    def description(self) -> dict:
        return dict(self.db.execute("SELECT key, value FROM experiment"))

    def games_done(self, series: str) -> int:
        """Finished games of a series: games 1..n (the rows are written in order)."""
        rows = [g for (g,) in self.db.execute("SELECT game FROM games WHERE series = ? ORDER BY game", (series,))]
        n = 0
        while n < len(rows) and rows[n] == n + 1:
            n += 1
        return n

    def add_game(self, g: GameRow) -> None:
        s = g.summary
        score = s.get("score", {})
        red, blue = int(score.get("red", 0)), int(score.get("blue", 0))
        with self.db:
            self.db.execute(
                "INSERT INTO games VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                (g.series, g.C, g.B, g.epsilon, g.replicate, g.game, g.seed, red, blue, winner(red, blue),
                 s.get("match_time_s"), g.wall_s, int(s.get("exit_code", -1)), "; ".join(s.get("degraded", [])),
                 s.get("hash_trail_digest"), g.recording, g.finished_at))
            for r in s.get("robots", []):
                self._add_robot(g, r)
            for robot in sorted(set(g.start_weights) | set(g.end_weights)):
                start, end = g.start_weights.get(robot, {}), g.end_weights.get(robot, {})
                for rule in sorted(set(start) | set(end)):
                    self.db.execute("INSERT INTO weights VALUES (?,?,?,?,?,?)",
                                    (g.series, g.game, robot, rule, start.get(rule, float("nan")),
                                     end.get(rule, float("nan"))))

    def _add_robot(self, g: GameRow, r: dict) -> None:
        name = r["robot"]
        self.db.execute("INSERT INTO robots VALUES (?,?,?,?,?,?,?,?)",
                        (g.series, g.game, name, name.split("/")[0], int(r.get("touches", 0)),
                         int(r.get("goals", 0)), int(r.get("falls", 0)), r.get("lost", "")))
        roles = r.get("role_seconds", {})
        total = sum(roles.values()) or 1.0
        for role, seconds in sorted(roles.items()):
            self.db.execute("INSERT INTO roles VALUES (?,?,?,?,?,?)",
                            (g.series, g.game, name, role, seconds, seconds / total))

    def merge_from(self, other_path: str) -> int:
        """Copies every game of another results file in; returns how many. A game already
        here (same series and game) is refused: the files must hold disjoint series."""
        src = sqlite3.connect(other_path)
        try:
            theirs = dict(src.execute("SELECT key, value FROM experiment"))
            self.describe({k: v for k, v in theirs.items() if k != "series"})
            n = 0
            with self.db:
                for table in TABLES:
                    cols = [c[1] for c in src.execute(f"PRAGMA table_info({table})")]
                    marks = ",".join("?" * len(cols))
                    for row in src.execute(f"SELECT * FROM {table}"):
                        self.db.execute(f"INSERT INTO {table} VALUES ({marks})", row)
                        n += table == "games"
            return n
        except sqlite3.IntegrityError:
            raise ValueError(f"{other_path} holds a game that is already merged (the same series twice?)") from None
        finally:
            src.close()

    def write_csv(self, path: str) -> None:
        """One row per game and robot: game facts, the robot's counts, role shares, end weights."""
        roles = [r for (r,) in self.db.execute("SELECT DISTINCT role FROM roles ORDER BY role")]
        rules = [r for (r,) in self.db.execute("SELECT DISTINCT rule FROM weights ORDER BY rule")]
        head = ["series", "C", "B", "epsilon", "replicate", "game", "seed", "score_red", "score_blue", "winner",
                "wall_s", "exit_code", "robot", "touches", "goals", "falls"]
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(head + [f"share_{r}" for r in roles] + [f"weight_{r}" for r in rules])
            q = ("SELECT g.series, g.C, g.B, g.epsilon, g.replicate, g.game, g.seed, g.score_red, g.score_blue, "
                 "g.winner, g.wall_s, g.exit_code, r.robot, r.touches, r.goals, r.falls FROM games g JOIN robots r "
                 "ON g.series = r.series AND g.game = r.game ORDER BY g.C DESC, g.replicate, g.game, r.robot")
            for row in self.db.execute(q).fetchall():
                key = (row[0], row[5], row[12])
                share = dict(self.db.execute("SELECT role, share FROM roles WHERE series=? AND game=? AND robot=?", key))
                weight = dict(self.db.execute(
                    "SELECT rule, weight_end FROM weights WHERE series=? AND game=? AND robot=?", key))
                w.writerow(list(row) + [f"{share.get(r, 0):.4f}" for r in roles] +
                           [f"{weight[r]:.6g}" if r in weight else "" for r in rules])


def describe_pairs(exp) -> dict:
    """The facts that make two results files the same experiment."""
    return {"name": exp.name, "B": f"{exp.B:g}", "epsilon": f"{exp.epsilon:g}", "games": str(exp.games),
            "match": exp.match, "duration": json.dumps(exp.duration), "red": json.dumps(exp.red),
            "blue": json.dumps(exp.blue), "first_seed": str(exp.first_seed),
            "selection": json.dumps(exp.selection)}
