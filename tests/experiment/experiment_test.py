#!/usr/bin/env python3
"""Tests of `quadsoccer experiment` on tiny real experiments (1 v 1, games of 3 s, real
launcher, simulator and robot processes): the weights carry from game to game, an
experiment killed during a game resumes at that game, the results rows and CSV, the report
with its plots, the job list run through GNU parallel (also by its --sshlogin path, host
":" = this machine) and merged, and bad input. Each test takes DDS domains of its own
(the lock files test_domain() uses), works in a temporary folder and stops what it
started. Run: experiment_test.py [TestClass.test_name] (CTest runs one test per entry)."""

import csv
import fcntl
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest

SOURCE = os.environ.get("QS_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("QS_BUILD_DIR") or os.path.join(SOURCE, "build")
TOOL = os.path.join(SOURCE, "tools", "experiment", "experiment.py")
_held = []


def reserve_domains(n):
    """n consecutive free DDS domain ids (held until the process exits)."""
    for first in range(10 + os.getpid() % 150, 10 + os.getpid() % 150 + 200):
        ids = [10 + (first - 10 + i) % 220 for i in range(n)]
        if ids != list(range(ids[0], ids[0] + n)):
            continue
        fds = []
        for d in ids:
            fd = os.open(f"/tmp/quadsoccer-domain-{d}.lock", os.O_CREAT | os.O_RDWR, 0o666)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                fds.append(fd)
            except OSError:
                os.close(fd)
                break
        if len(fds) == n:
            _held.extend(fds)
            return ids[0]
        for fd in fds:
            os.close(fd)
    raise RuntimeError("no free DDS domain ids")


def tiny(folder, name="tiny", C="[150, 90]", games=2, duration=3, extra=""):
    path = os.path.join(folder, f"{name}.yaml")
    with open(path, "w") as f:
        f.write(f"name: {name}\nmatch: {SOURCE}/deploy/matches/default.yaml\nC: {C}\nB: 3000\nepsilon: 0.003\n"
                f"games: {games}\nfirst_seed: 3\nduration: {duration}\nred: 1\nblue: 1\njobs: 2\n"
                f"keep_recordings: false\ndomain_first: {reserve_domains(2)}\nout: {folder}/out\n{extra}")
    return path


def run(*args, timeout=120, cwd=SOURCE):
    env = dict(os.environ, QS_BUILD_DIR=BUILD)
    return subprocess.run([sys.executable, TOOL, *args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


def rows(db, query, *params):
    c = sqlite3.connect(db)
    try:
        return c.execute(query, params).fetchall()
    finally:
        c.close()


def weights(db, series, game, column):
    return {(robot, rule): w for robot, rule, w in
            rows(db, f"SELECT robot, rule, {column} FROM weights WHERE series=? AND game=?", series, game)}


class Base(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="qs-experiment-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)


class ExperimentRun(Base):
    def test_series_carry_weights_and_the_report_has_tables_and_plots(self):
        exp = tiny(self.dir)
        r = run(exp)
        self.assertEqual(r.returncode, 0, r.stderr)
        db = os.path.join(self.dir, "out", "results.db")
        games = rows(db, "SELECT series, C, game, seed, exit_code, wall_s FROM games ORDER BY series, game")
        self.assertEqual([(s, c, g, seed) for s, c, g, seed, _, _ in games],
                         [("C150-r1", 150.0, 1, 3), ("C150-r1", 150.0, 2, 4), ("C90-r1", 90.0, 1, 3),
                          ("C90-r1", 90.0, 2, 4)])
        self.assertTrue(all(code in (0, 1) and wall > 0 for *_, code, wall in games))
        for series in ("C150-r1", "C90-r1"):
            start1, end1 = weights(db, series, 1, "weight_start"), weights(db, series, 1, "weight_end")
            self.assertEqual(set(start1.values()), {500.0})  # fresh: the rules' initial weight
            self.assertGreater(len(end1), 10)
            self.assertEqual(weights(db, series, 2, "weight_start"), end1)  # game 2 starts where game 1 ended
            self.assertNotEqual(set(end1.values()), {500.0})  # it learned (decay at least)
        # the robot loaded game 1's file: its saved count of matches learned went on to 2
        with open(os.path.join(self.dir, "out", "series", "C90-r1", "weights-after-game2", "red_1.yaml")) as f:
            self.assertIn("matches: 2", f.read())
        robots = rows(db, "SELECT robot, touches, goals FROM robots WHERE series='C90-r1' AND game=1 ORDER BY robot")
        self.assertEqual([r[0] for r in robots], ["blue/1", "red/1"])
        shares = rows(db, "SELECT SUM(share) FROM roles WHERE series='C90-r1' AND game=1 AND robot='red/1'")
        self.assertAlmostEqual(shares[0][0], 1.0, places=3)
        with open(os.path.join(self.dir, "out", "results.csv")) as f:
            table = list(csv.DictReader(f))
        self.assertEqual(len(table), 8)  # 4 games x 2 robots
        self.assertIn("weight_closest_free_kicker", table[0])
        # again: nothing left to play
        again = run(exp)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertIn("4/4 games", again.stderr)
        self.assertEqual(len(rows(db, "SELECT * FROM games")), 4)
        # the report
        md = os.path.join(self.dir, "docs", "experiments.md")
        rep = run("--report", db, "--out", md)
        self.assertEqual(rep.returncode, 0, rep.stderr)
        text = open(md).read()
        for needle in ("### C = 150", "### C = 90", "| 2 | 4 |", "## The paper's outcomes side by side",
                       "clear red domination", "img/experiment_goal_difference.png"):
            self.assertIn(needle, text)
        for png in ("goal_difference", "role_shares", "rule_weights"):
            with open(os.path.join(self.dir, "docs", "img", f"experiment_{png}.png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


class ExperimentResume(Base):
    def test_a_killed_experiment_resumes_at_its_first_unfinished_game(self):
        exp = tiny(self.dir, C="[120]", games=2)
        db = os.path.join(self.dir, "out", "results.db")
        env = dict(os.environ, QS_BUILD_DIR=BUILD)
        p = subprocess.Popen([sys.executable, TOOL, exp], cwd=SOURCE, env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and p.poll() is None:
            if os.path.exists(db) and rows(db, "SELECT COUNT(*) FROM games")[0][0] >= 1:
                break
            time.sleep(0.2)
        time.sleep(1.0)  # game 2 under way
        p.kill()  # no chance to clean up: the launcher gets SIGTERM as its parent dies
        p.wait(10)
        done = rows(db, "SELECT game, finished_at FROM games")
        self.assertEqual([g for g, _ in done], [1], "killed during game 2")
        r = run(exp)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("C120-r1: resuming at game 2", r.stderr)
        after = rows(db, "SELECT game, finished_at FROM games ORDER BY game")
        self.assertEqual(after[0], done[0])  # game 1 was not played again
        self.assertEqual([g for g, _ in after], [1, 2])
        self.assertEqual(weights(db, "C120-r1", 2, "weight_start"), weights(db, "C120-r1", 1, "weight_end"))


class ExperimentJobs(Base):
    def test_replicates_run_as_jobs_under_gnu_parallel_and_merge_into_one_report(self):
        exp = tiny(self.dir, C="[120]", games=1, extra="replicates: 2\n")
        jobs = os.path.join(self.dir, "jobs.txt")
        r = run(exp, "--emit-jobs", jobs)
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = open(jobs).read().splitlines()
        self.assertEqual(len(lines), 2)
        self.assertIn("--series C120-r1", lines[0])
        self.assertIn("--series C120-r2", lines[1])
        slurm = open(jobs + ".slurm").read()
        self.assertIn("#SBATCH --array=0-1", slurm)
        env = dict(os.environ, QS_BUILD_DIR=BUILD)
        # --sshlogin ":" is this machine through parallel's remote-login path
        p = subprocess.run(["parallel", "--will-cite", "--jobs", "2", "--sshlogin", ":", "--halt", "now,fail=1"],
                           stdin=open(jobs), env=env, capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        dirs = [os.path.join(self.dir, "out", "jobs", s) for s in ("C120-r1", "C120-r2")]
        into = os.path.join(self.dir, "merged")
        md = os.path.join(self.dir, "report", "experiments.md")
        m = run("--merge", *dirs, "--into", into, "--out", md)
        self.assertEqual(m.returncode, 0, m.stderr)
        merged = rows(os.path.join(into, "results.db"), "SELECT series, replicate, game, seed FROM games ORDER BY series")
        self.assertEqual(merged, [("C120-r1", 1, 1, 3), ("C120-r2", 2, 1, 4)])  # disjoint seeds
        text = open(md).read()
        self.assertIn("2 replicate(s) per C", text)
        self.assertRegex(text, r"\| 1 \| 3, 4 \| \d+:\d+, \d+:\d+ \| -?\d+\.\d ± \d+\.\d \|")  # mean ± 95 %
        twice = run("--merge", dirs[0], dirs[0], "--into", os.path.join(self.dir, "m2"))
        self.assertEqual(twice.returncode, 2)
        self.assertIn("already merged", twice.stderr)


class ExperimentSelection(Base):
    def test_the_selection_key_plays_every_series_with_a_copy_of_the_rules_that_sets_it(self):
        exp = tiny(self.dir, C="[150]", games=1, extra="selection: proportional\n")
        r = run(exp)
        self.assertEqual(r.returncode, 0, r.stderr)
        series = os.path.join(self.dir, "out", "series", "C150-r1")
        with open(os.path.join(series, "match.yaml")) as f:
            match = f.read()
        rules = os.path.join(series, "rules-red.yaml")
        self.assertIn(f"rules: {rules}", match)
        with open(rules) as f:
            text = f.read()
        self.assertIn("selection: proportional", text)
        self.assertIn("closest_free_kicker", text)  # the rules themselves, copied
        db = os.path.join(self.dir, "out", "results.db")
        self.assertEqual(rows(db, "SELECT value FROM experiment WHERE key='selection'"), [('"proportional"',)])
        md = os.path.join(self.dir, "report.md")
        self.assertEqual(run("--report", db, "--out", md).returncode, 0)
        self.assertIn("rule selection proportional", open(md).read())


class ExperimentBadInput(Base):
    def check_refused(self, text, *needles, args=()):
        path = os.path.join(self.dir, "bad.yaml")
        with open(path, "w") as f:
            f.write(text)
        r = run(path, *args, timeout=20)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        for n in needles:
            self.assertIn(n, r.stderr)

    def test_bad_files_keys_values_and_flags_are_one_line_and_exit_2(self):
        self.check_refused("games: 0\n", "bad.yaml:1: key 'games' = '0': must lie in [1, 1000]")
        self.check_refused("name: x\ngamez: 3\n", "bad.yaml:2: unknown key 'gamez'")
        self.check_refused("C: [1]\nC: [2]\n", "bad.yaml:2: duplicate key 'C' (first at line 1)")
        self.check_refused("C: [150, x]\n", "bad.yaml:1: key 'C' = 'x': must be a number")
        self.check_refused("epsilon: 2\n", "key 'epsilon' = '2': must lie in [0, 0.999]")
        self.check_refused("match: nowhere.yaml\n", "key 'match' = 'nowhere.yaml': no such file")
        self.check_refused("C: [1, 2, 3]\nreplicates: 50\ndomain_first: 100\n", "need domains up to 249")
        self.check_refused("a: [\n", "bad.yaml:2: malformed YAML")
        self.check_refused("selection: best\n", "key 'selection' = 'best': must be highest or proportional")
        self.check_refused("games: 2\n", "--jobs 0: must lie in [1, 64]", args=("--jobs", "0"))
        self.check_refused("games: 2\n", "unrecognized arguments: --bogus", args=("--bogus",))
        self.check_refused("games: 2\n", "is not a series", args=("--series", "C7-r1"))
        for args, needle in (([self.dir], "is a directory"), (["--report", "/nonexistent.db"], "no such results file"),
                             (["/nonexistent.yaml"], "cannot be read")):
            r = run(*args, timeout=20)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertIn(needle, r.stderr)


if __name__ == "__main__":
    unittest.main()
