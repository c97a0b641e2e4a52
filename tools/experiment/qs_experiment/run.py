"""Plays an experiment: its series (one per C and replicate) as separate matches on separate
DDS domains, up to `jobs` at once, the games of a series one after another with the learned
weights carried over. Each game is one `quadsoccer-launch` run (--config the series' match
file, --seed, --domain, --weights-dir, --summary); its result is read from the launcher's
summary JSON and the weights files the robots saved. Reads the match file; writes, under
the experiment's folder: results.db and results.csv, and per series its match file, the
weights after every game (the state the next game starts from, so a resumed series starts
its first unfinished game from exactly the weights the last finished game ended with), each
game's recording, output and summary. Costs one match per game; nothing else measurable."""

import ctypes
import fcntl
import datetime
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import yaml

from .results import GameRow, Results, describe_pairs
from .schema import Experiment, ExperimentError, data_path

INTERRUPTED = 130
LOCK_WAIT_S = 60


@dataclass
class Series:
    id: str  # e.g. "C120-r1"
    C: float
    replicate: int  # 1-based
    domain: int
    seeds: list

    def seed(self, game: int) -> int:
        return self.seeds[game - 1]


def plan(exp: Experiment) -> list:
    """The series in order: replicate 1 of every C, then replicate 2, ...; replicate r plays
    seeds first_seed + (r-1)*games + 0..games-1 (the same seeds for every C)."""
    out = []
    for r in range(1, exp.replicates + 1):
        first = exp.first_seed + (r - 1) * exp.games
        for c in exp.C:
            out.append(Series(f"C{c:g}-r{r}", c, r, exp.domain_first + len(out), list(range(first, first + exp.games))))
    return out


def series_match(exp: Experiment, s: Series, weights_dir: str) -> dict:
    """The experiment's match file with the series' learning, length and teams."""
    with open(data_path(exp.match)) as f:
        m = yaml.safe_load(f)
    m["name"] = f"{exp.name}-{s.id}"
    m["domain"] = s.domain
    m.setdefault("learning", {}).update({"C": s.C, "B": exp.B, "epsilon": exp.epsilon, "weights_dir": weights_dir})
    if exp.duration is not None:
        m["duration"] = exp.duration
    for team in ("red", "blue"):
        n = getattr(exp, team)
        if n is not None:
            m.setdefault("teams", {}).setdefault(team, {})["numbers"] = list(range(1, n + 1))
    if exp.selection is not None:
        # each learning team's rule file, copied beside the series' match with the selection set
        for team, t in (m.get("teams") or {}).items():
            if (t or {}).get("program") != "learning" or not t.get("rules"):
                continue
            with open(data_path(t["rules"])) as f:
                rules = yaml.safe_load(f)
            rules["selection"] = exp.selection
            path = os.path.join(os.path.dirname(weights_dir), f"rules-{team}.yaml")
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(f"# {t['rules']} with selection: {exp.selection} (experiment {exp.name})\n")
                yaml.safe_dump(rules, f, sort_keys=False)
            t["rules"] = os.path.abspath(path)
    return m


def read_weights(folder: str) -> dict:
    """robot -> {rule: weight} from the weights files the robots saved (red_1.yaml, ...)."""
    out = {}
    if not os.path.isdir(folder):
        return out
    for name in sorted(os.listdir(folder)):
        if name.endswith(".yaml"):
            with open(os.path.join(folder, name)) as f:
                w = yaml.safe_load(f) or {}
            out[w.get("robot", name[:-5].replace("_", "/"))] = {k: float(v) for k, v in (w.get("weights") or {}).items()}
    return out


def fresh_weights(match: dict) -> dict:
    """robot -> {rule: initial weight}: what a learning robot without a weights file starts with."""
    out = {}
    for team, t in (match.get("teams") or {}).items():
        if (t or {}).get("program") != "learning" or not t.get("rules"):
            continue
        with open(data_path(t["rules"])) as f:
            rules = yaml.safe_load(f) or {}
        initial = float(rules.get("initial_weight", 500))
        for n in t.get("numbers", []):
            out[f"{team}/{n}"] = {r["name"]: initial for r in rules.get("rules", [])}
    return out


def _die_with_parent():
    """In the launcher's child: SIGTERM when the experiment dies, even by SIGKILL."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


class Runner:
    def __init__(self, exp: Experiment, launch: str, jobs: int, only=None, out=sys.stderr):
        self.exp, self.launch, self.jobs, self.out = exp, launch, jobs, out
        self.dir = exp.out_dir()
        self.series = [s for s in plan(exp) if not only or s.id in only]
        if only and len(self.series) != len(set(only)):
            known = ", ".join(s.id for s in plan(exp))
            raise ExperimentError(f"--series: {', '.join(sorted(set(only) - {s.id for s in self.series}))} "
                                  f"is not a series of {exp.file} (its series: {known})")
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.running = {}  # series id -> (game, start time, Popen or None)
        self.lock_fd = {}  # series id -> its lock's descriptor
        self.fresh = {}  # series id -> the weights of game 1 (the rules' initial weight)
        self.failures = []
        self.walls = []
        self.done = 0
        self.total = len(self.series) * exp.games
        self.started = time.monotonic()

    # ---- one game
    def _paths(self, s: Series, game: int):
        d = os.path.join(self.dir, "series", s.id)
        return d, os.path.join(d, "weights"), os.path.join(d, f"weights-after-game{game}")

    def _restore_weights(self, s: Series, game: int) -> None:
        d, weights, _ = self._paths(s, game)
        shutil.rmtree(weights, ignore_errors=True)
        if game == 1:
            os.makedirs(weights)
            return
        before = self._paths(s, game - 1)[2]
        if not os.path.isdir(before):
            raise ExperimentError(f"{before}: missing, cannot resume series {s.id} at game {game}")
        shutil.copytree(before, weights)

    def _launch(self, s: Series, game: int, attempt: int):
        d, weights, _ = self._paths(s, game)
        summary = os.path.join(d, f"game{game}.summary.json")
        if os.path.exists(summary):
            os.remove(summary)
        cmd = [self.launch, "--config", os.path.join(d, "match.yaml"), "--seed", str(s.seed(game)),
               "--weights-dir", weights, "--summary", summary]
        cmd += ["--log", os.path.join(d, f"game{game}.db")] if self.exp.keep_recordings else ["--no-log"]
        with open(os.path.join(d, f"game{game}.txt"), "w") as log:
            log.write(f"# attempt {attempt}: {' '.join(cmd)}\n")
            log.flush()
            p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                 start_new_session=True, preexec_fn=_die_with_parent,
                                 pass_fds=(self.lock_fd[s.id],))
            with self.lock:
                self.running[s.id] = (game, time.monotonic(), p)
            if self.stop.is_set():
                p.terminate()
            code = p.wait()
        result = None
        if os.path.exists(summary):
            with open(summary) as f:
                result = json.load(f)
        return code, result

    def _play(self, s: Series, game: int, results: Results) -> bool:
        """Plays one game (a failed start is tried once more) and records it; False to stop the series."""
        self._restore_weights(s, game)
        start_weights = read_weights(self._paths(s, game)[1]) if game > 1 else self.fresh[s.id]
        t0 = time.monotonic()
        for attempt in (1, 2):
            code, result = self._launch(s, game, attempt)
            if code in (0, 1) and result is not None:
                break
            if code == INTERRUPTED or self.stop.is_set():
                return False
            if attempt == 2 or code not in (2, 3):
                self._fail(s, game, code, result)
                return False
            self._restore_weights(s, game)
        wall = time.monotonic() - t0
        d, weights, after = self._paths(s, game)
        shutil.rmtree(after, ignore_errors=True)
        shutil.copytree(weights, after)
        db = os.path.join(d, f"game{game}.db") if self.exp.keep_recordings else ""
        results.add_game(GameRow(s.id, s.C, self.exp.B, self.exp.epsilon, s.replicate, game, s.seed(game), result,
                                 wall, start_weights, read_weights(after), db,
                                 datetime.datetime.now().isoformat(timespec="seconds")))
        with self.lock:
            self.done += 1
            self.walls.append(wall)
        self._event(f"{s.id} game {game}/{self.exp.games} seed {s.seed(game)}: "
                    f"{result.get('score', {}).get('red', 0)}:{result.get('score', {}).get('blue', 0)} "
                    f"({wall:.0f} s, exit {code})")
        return True

    def _fail(self, s, game, code, result):
        why = (result or {}).get("error") or f"exit {code}"
        d = self._paths(s, game)[0]
        with self.lock:
            self.failures.append(f"{s.id} game {game}: {why} (see {os.path.join(d, f'game{game}.txt')})")
        self._event(f"{s.id} game {game} failed: {why}; the series stops there")

    def _lock(self, s: Series) -> int:
        """The series' lock, held by this process and the launcher it runs: a second
        experiment process, or the launcher of a killed one still stopping, holds it."""
        fd = os.open(os.path.join(self._paths(s, 1)[0], ".lock"), os.O_CREAT | os.O_RDWR, 0o644)
        deadline = time.monotonic() + LOCK_WAIT_S
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return fd
            except OSError:
                if time.monotonic() > deadline or self.stop.is_set():
                    os.close(fd)
                    raise ExperimentError(f"series {s.id} is being played by another process (its lock in "
                                          f"{self._paths(s, 1)[0]} was not free within {LOCK_WAIT_S} s)")
                time.sleep(0.2)

    def _series(self, s: Series, results: Results) -> None:
        d = self._paths(s, 1)[0]
        os.makedirs(d, exist_ok=True)
        try:
            self.lock_fd[s.id] = self._lock(s)
        except ExperimentError as e:
            with self.lock:
                self.failures.append(str(e))
            return
        match = series_match(self.exp, s, self._paths(s, 1)[1])
        with open(os.path.join(d, "match.yaml"), "w") as f:
            yaml.safe_dump(match, f, sort_keys=False)
        self.fresh[s.id] = fresh_weights(match)
        first = results.games_done(s.id) + 1
        if first > 1 and first <= self.exp.games:
            self._event(f"{s.id}: resuming at game {first} (games 1-{first - 1} are in {results.path})")
        for game in range(first, self.exp.games + 1):
            if self.stop.is_set() or not self._play(s, game, results):
                break
        with self.lock:
            self.running.pop(s.id, None)
        os.close(self.lock_fd.pop(s.id))

    # ---- progress
    def _line(self) -> str:
        with self.lock:
            now = time.monotonic()
            parts = [f"{sid} game {g}/{self.exp.games} {now - t:.0f}s" for sid, (g, t, _) in sorted(self.running.items())]
            eta = ""
            if self.walls:
                left = self.total - self.done
                eta = f", eta {_clock(sum(self.walls) / len(self.walls) * left / max(1, min(self.jobs, len(self.series))))}"
            return (f"experiment {self.exp.name}: {self.done}/{self.total} games | " + " | ".join(parts) +
                    f" | elapsed {_clock(now - self.started)}{eta}")

    def _event(self, text: str) -> None:
        with self.lock:
            if self.out.isatty():
                self.out.write("\r\033[K")
            self.out.write(f"experiment: {text}\n")
            self.out.flush()

    def _progress(self) -> None:
        last = 0.0
        while not self.stop.wait(1.0):
            if self.out.isatty():
                self.out.write("\r\033[K" + self._line()[:200])
                self.out.flush()
            elif time.monotonic() - last >= 60:
                last = time.monotonic()
                self.out.write(self._line() + "\n")
                self.out.flush()

    def interrupt(self, *_):
        self.stop.set()
        with self.lock:
            for _, _, p in self.running.values():
                if p and p.poll() is None:
                    p.terminate()

    # ---- the whole experiment
    def run(self) -> int:
        os.makedirs(self.dir, exist_ok=True)
        results = Results(os.path.join(self.dir, "results.db"))
        try:
            results.describe(describe_pairs(self.exp))
        except ValueError as e:
            raise ExperimentError(str(e)) from None
        old = [signal.signal(sig, self.interrupt) for sig in (signal.SIGINT, signal.SIGTERM)]
        progress = threading.Thread(target=self._progress, daemon=True)
        progress.start()
        self.done = sum(min(results.games_done(s.id), self.exp.games) for s in self.series)
        with ThreadPoolExecutor(max_workers=self.jobs) as pool:
            for f in [pool.submit(self._series, s, results) for s in self.series]:
                while not f.done():
                    time.sleep(0.2)
                f.result()
        interrupted = self.stop.is_set()
        self.stop.set()
        progress.join()
        for sig, handler in zip((signal.SIGINT, signal.SIGTERM), old):
            signal.signal(sig, handler)
        results.write_csv(os.path.join(self.dir, "results.csv"))
        results.close()
        return self._finish(interrupted)

    def _finish(self, interrupted: bool) -> int:
        wall = _clock(time.monotonic() - self.started)
        where = os.path.join(self.dir, "results.db")
        if interrupted:
            self._event(f"interrupted after {wall}: {self.done}/{self.total} games in {where}; "
                        "the same command resumes at the first unfinished game of each series")
            return INTERRUPTED
        for f in self.failures:
            self._event(f"failed: {f}")
        self._event(f"{self.done}/{self.total} games in {wall} wall; results in {where} and results.csv")
        return 1 if self.failures else 0


def _clock(seconds: float) -> str:
    s = int(seconds)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"
