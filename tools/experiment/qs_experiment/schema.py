"""The experiment file (deploy/experiments/*.yaml): one declarative table of keys, in the
style of the match file's schema (common/config/schema.hpp): each key's type, unit, default,
range and a one-line doc. The table drives loading (unknown keys, duplicates and bad values
refused as "file:line: key 'games' = '0': must lie in [1, 1000]"), the defaults and the key
reference in the generated report. Reads the one file it is given; costs microseconds."""

import os
from dataclasses import dataclass, field
from typing import Any, Optional

import yaml

MAX_FILE_BYTES = 1 << 20
MAX_SEED = 9_000_000_000_000_000
MAX_DOMAIN = 230


class ExperimentError(Exception):
    """A bad experiment file or flag: one line, exit code 2."""


SELECTIONS = ("highest", "proportional")  # the rule files' selection policies (docs/strategy.md)


@dataclass
class Key:
    name: str
    kind: str  # integer | number | text | numbers | integer_or_match | flag
    unit: str
    default: Any
    lo: float = 0
    hi: float = 0
    doc: str = ""

    def range_text(self) -> str:
        if self.kind == "choice":
            return ", ".join(SELECTIONS)
        if self.kind in ("integer", "number", "numbers", "integer_or_match"):
            return f"[{self.lo:g}, {self.hi:g}]"
        if self.kind == "flag":
            return "true, false"
        return ""


KEYS = [
    Key("name", "text", "", "experiment", doc="the experiment's name (report title, default folder)"),
    Key("match", "text", "", "deploy/matches/default.yaml",
        doc="the match file every game plays (its learning section is replaced by C, B, epsilon below)"),
    Key("C", "numbers", "", [150.0, 120.0, 90.0], 0, 1e6,
        doc="one series per value: weight the selected rule gains on a ball touch"),
    Key("B", "number", "", 3000.0, 0, 1e7, doc="weight gained on a goal, every series"),
    Key("epsilon", "number", "", 0.003, 0, 0.999,
        doc="decay per 200 ms cycle of the rules that did not fire, every series"),
    Key("games", "integer", "", 10, 1, 1000,
        doc="games per series, played in order; the learned weights carry from each to the next"),
    Key("replicates", "integer", "", 1, 1, 100,
        doc="independent series per C, each on its own seeds (fresh weights at its first game)"),
    Key("first_seed", "integer", "", 1, 0, MAX_SEED,
        doc="seed of game 1 of replicate 1; replicate r plays seeds first_seed + (r-1)*games + 0..games-1"),
    Key("duration", "number", "s", None, 1, 86400, doc="simulated length of each game; absent: the match's"),
    Key("red", "integer_or_match", "", None, 0, 8, doc="red robots (numbered 1..N); absent: the match's"),
    Key("blue", "integer_or_match", "", None, 0, 8, doc="blue robots (numbered 1..N); absent: the match's"),
    Key("domain_first", "integer", "", 100, 0, MAX_DOMAIN,
        doc="DDS domain of the first series; series k plays on domain_first + k"),
    Key("jobs", "integer", "", 2, 1, 64, doc="series played at once (--jobs overrides)"),
    Key("selection", "choice", "", None, doc="the learning team's rule selection, highest or proportional "
        "(a draw in proportion to weight); absent: the rule file's"),
    Key("keep_recordings", "flag", "", True, doc="keep each game's SQLite recording (else the game is played unrecorded)"),
    Key("out", "text", "", "", doc="folder of the results, weights and game outputs; \"\": logs/experiments/<name>"),
]
KEY_BY_NAME = {k.name: k for k in KEYS}


@dataclass
class Experiment:
    file: str = ""
    name: str = "experiment"
    match: str = "deploy/matches/default.yaml"
    C: list = field(default_factory=lambda: [150.0, 120.0, 90.0])
    B: float = 3000.0
    epsilon: float = 0.003
    games: int = 10
    replicates: int = 1
    first_seed: int = 1
    duration: Optional[float] = None
    red: Optional[int] = None
    blue: Optional[int] = None
    domain_first: int = 100
    jobs: int = 2
    keep_recordings: bool = True
    selection: Optional[str] = None
    out: str = ""

    def out_dir(self) -> str:
        return self.out or os.path.join("logs", "experiments", self.name)

    def series_count(self) -> int:
        return len(self.C) * self.replicates


def _where(path: str, node) -> str:
    return f"{path}:{node.start_mark.line + 1}"


def _scalar_text(node) -> str:
    return node.value if isinstance(node, yaml.ScalarNode) else "(a " + node.id + ")"


def _fail(path, node, key, what):
    raise ExperimentError(f"{_where(path, node)}: key '{key}' = '{_scalar_text(node)}': {what}")


def _number(path, node, key, lo, hi, integer):
    if not isinstance(node, yaml.ScalarNode):
        _fail(path, node, key, "must be a number")
    text = node.value.strip()
    try:
        if integer:
            if not text.lstrip("-").isdigit():
                raise ValueError
            v = int(text)
        else:
            v = float(text)
            if v != v:
                raise ValueError
    except ValueError:
        _fail(path, node, key, "must be a whole number" if integer else "must be a number")
    if not lo <= v <= hi:
        _fail(path, node, key, f"must lie in [{lo:g}, {hi:g}]")
    return v


def _value(path, node, k: Key):
    if k.kind in ("integer", "integer_or_match"):
        return _number(path, node, k.name, k.lo, k.hi, True)
    if k.kind == "number":
        return _number(path, node, k.name, k.lo, k.hi, False)
    if k.kind == "choice":
        if not isinstance(node, yaml.ScalarNode) or node.value not in SELECTIONS:
            _fail(path, node, k.name, "must be " + " or ".join(SELECTIONS))
        return node.value
    if k.kind == "flag":
        if not isinstance(node, yaml.ScalarNode) or node.value not in ("true", "false"):
            _fail(path, node, k.name, "must be true or false")
        return node.value == "true"
    if k.kind == "numbers":
        if not isinstance(node, yaml.SequenceNode) or not node.value:
            _fail(path, node, k.name, "must be a non-empty list of numbers, e.g. [150, 120, 90]")
        values = [_number(path, item, k.name, k.lo, k.hi, False) for item in node.value]
        if len(set(values)) != len(values):
            _fail(path, node, k.name, "repeats a value")
        return values
    if not isinstance(node, yaml.ScalarNode):
        _fail(path, node, k.name, "must be text")
    return node.value


# The tree this tool lies in: the source tree, or share/quadsoccer when installed.
DATA_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def data_path(path: str) -> str:
    """The file a path names, as the programs find it: as given when absolute or present in the
    working folder, else in the data folder ($QUADSOCCER_DATA_DIR, else DATA_ROOT) when there."""
    if not path or os.path.isabs(path) or os.path.exists(path):
        return path
    candidate = os.path.join(os.environ.get("QUADSOCCER_DATA_DIR") or DATA_ROOT, path)
    return candidate if os.path.exists(candidate) else path


def read_text(path: str) -> str:
    """The file's text, refusing what cannot be an experiment file (one line each)."""
    if os.path.isdir(path):
        raise ExperimentError(f"{path}: is a directory, not an experiment file")
    try:
        size = os.path.getsize(path)
        if size > MAX_FILE_BYTES:
            raise ExperimentError(f"{path}: {size} bytes is too large for an experiment file (at most {MAX_FILE_BYTES})")
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise ExperimentError(f"{path}: cannot be read ({e.strerror})") from None
    if b"\0" in data:
        raise ExperimentError(f"{path}: binary data, not an experiment file")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ExperimentError(f"{path}: not UTF-8 text") from None


def load(path: str) -> Experiment:
    """Loads and checks an experiment file; raises ExperimentError naming file:line."""
    path = data_path(path)
    text = read_text(path)
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = mark.line + 1 if mark else 1
        raise ExperimentError(f"{path}:{line}: malformed YAML: {getattr(e, 'problem', e)}") from None
    if root is None:
        raise ExperimentError(f"{path}: file is empty")
    if not isinstance(root, yaml.MappingNode):
        raise ExperimentError(f"{_where(path, root)}: expected a map of keys at the top level")
    exp = Experiment(file=path)
    seen = {}
    for key_node, value_node in root.value:
        key = key_node.value
        if key in seen:
            raise ExperimentError(f"{_where(path, key_node)}: duplicate key '{key}' (first at line {seen[key]})")
        seen[key] = key_node.start_mark.line + 1
        k = KEY_BY_NAME.get(key)
        if k is None:
            raise ExperimentError(f"{_where(path, key_node)}: unknown key '{key}' (known: {', '.join(KEY_BY_NAME)})")
        setattr(exp, key, _value(path, value_node, k))
    check(exp, path)
    return exp


def check(exp: Experiment, where: str) -> None:
    """What spans keys: the domains the series need, the match file."""
    last = exp.domain_first + exp.series_count() - 1
    if last > MAX_DOMAIN:
        raise ExperimentError(
            f"{where}: {exp.series_count()} series from domain_first {exp.domain_first} need domains up to {last}, "
            f"beyond {MAX_DOMAIN}")
    if not os.path.isfile(data_path(exp.match)):
        raise ExperimentError(f"{where}: key 'match' = '{exp.match}': no such file")


def key_rows():
    """(key, type, unit, default, range, doc) per key, for the report."""
    def shown(v):
        if v is None:
            return "the match's"
        if isinstance(v, list):
            return "[" + ", ".join(f"{x:g}" for x in v) + "]"
        if isinstance(v, bool):
            return "true" if v else "false"
        return f'"{v}"' if isinstance(v, str) else f"{v:g}"
    return [(k.name, k.kind.replace("integer_or_match", "integer").replace("choice", "text"), k.unit,
             "the rule file's" if k.kind == "choice" and k.default is None else shown(k.default),
             k.range_text(), k.doc)
            for k in KEYS]
