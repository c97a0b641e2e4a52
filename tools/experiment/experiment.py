#!/usr/bin/env python3
"""quadsoccer experiment: the paper's learning series as an experiment anyone can rerun.

  ./quadsoccer experiment FILE [--jobs J] [--games N] [--replicates R] [--results-dir DIR] [--series ID...]
      play the experiment (resumes at the first unfinished game of each series)
  ./quadsoccer experiment FILE --emit-jobs OUT    one command per series: OUT (GNU parallel), OUT.slurm
  ./quadsoccer experiment --merge DIR... --into DIR [--out REPORT.md]   fold job results into one file
  ./quadsoccer experiment --report RESULTS.db [--out docs/experiments.md] [--img-dir DIR]
  ./quadsoccer experiment --keys                  the experiment file's keys

Exit codes: 0 done, 1 a game failed (its series stopped there), 2 bad input, 130 interrupted.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from qs_experiment import schema  # noqa: E402
from qs_experiment.schema import ExperimentError  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise ExperimentError(f"{message} (see --help)")


def parse(argv):
    p = Parser(prog="quadsoccer experiment", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", nargs="?", help="experiment file (deploy/experiments/NAME.yaml)")
    p.add_argument("--jobs", type=int, help="series played at once (default: the file's jobs)")
    p.add_argument("--games", type=int, help="games per series (overrides the file)")
    p.add_argument("--replicates", type=int, help="independent series per C (overrides the file)")
    p.add_argument("--results-dir", help="folder of the results (overrides the file's out)")
    p.add_argument("--series", nargs="+", metavar="ID", help="play only these series (e.g. C120-r1)")
    p.add_argument("--emit-jobs", metavar="OUT", help="write the job list OUT and OUT.slurm, play nothing")
    p.add_argument("--report", metavar="RESULTS", help="write the report of a results file")
    p.add_argument("--merge", nargs="+", metavar="DIR", help="results folders (or files) to fold into one")
    p.add_argument("--into", metavar="DIR", help="with --merge: the folder of the merged results")
    p.add_argument("--out", metavar="FILE", help="the report (default docs/experiments.md)")
    p.add_argument("--img-dir", metavar="DIR", help="the report's plots (default: img/ next to the report)")
    p.add_argument("--keys", action="store_true", help="list the experiment file's keys")
    return p.parse_args(argv)


def overridden(a) -> schema.Experiment:
    exp = schema.load(a.file)
    for flag, key in (("games", "games"), ("replicates", "replicates"), ("jobs", "jobs")):
        v = getattr(a, flag)
        if v is not None:
            k = schema.KEY_BY_NAME[key]
            if not k.lo <= v <= k.hi:
                raise ExperimentError(f"--{flag} {v}: must lie in [{k.lo:g}, {k.hi:g}]")
            setattr(exp, key, v)
    if a.results_dir:
        exp.out = a.results_dir
    schema.check(exp, a.file)
    return exp


def launcher() -> str:
    # QS_BIN_DIR: the programs' folder when installed (the installed front command sets it)
    build = os.environ.get("QS_BUILD_DIR") or os.path.join(ROOT, "build")
    exe = os.path.join(os.environ.get("QS_BIN_DIR") or os.path.join(build, "bin"), "quadsoccer-launch")
    if not os.access(exe, os.X_OK):
        raise ExperimentError(f"{exe}: not built (run ./quadsoccer build)")
    return exe


def report(results: str, out: str, img_dir: str) -> int:
    from qs_experiment import report as rep
    if not os.path.isfile(results):
        raise ExperimentError(f"--report {results}: no such results file")
    out = out or os.path.join("docs", "experiments.md")
    rep.write(results, out, img_dir or os.path.join(os.path.dirname(out) or ".", "img"))
    print(f"experiment: report {out}", file=sys.stderr)
    return 0


def merge(a) -> int:
    from qs_experiment.results import Results
    if not a.into:
        raise ExperimentError("--merge needs --into DIR (the folder of the merged results)")
    files = [os.path.join(d, "results.db") if os.path.isdir(d) else d for d in a.merge]
    for f in files:
        if not os.path.isfile(f):
            raise ExperimentError(f"--merge: {f}: no such results file")
    os.makedirs(a.into, exist_ok=True)
    target = os.path.join(a.into, "results.db")
    if os.path.exists(target):
        raise ExperimentError(f"--into {a.into}: already holds results.db (merge into a new folder)")
    merged = Results(target)
    try:
        n = sum(merged.merge_from(f) for f in files)
    except ValueError as e:
        merged.close()
        os.remove(target)
        raise ExperimentError(str(e)) from None
    merged.write_csv(os.path.join(a.into, "results.csv"))
    merged.close()
    print(f"experiment: {n} games from {len(files)} results files in {target}", file=sys.stderr)
    return report(target, a.out, a.img_dir) if a.out else 0


def main(argv) -> int:
    a = parse(argv)
    if a.keys:
        for row in schema.key_rows():
            print(" | ".join(row))
        return 0
    if a.report:
        return report(a.report, a.out, a.img_dir)
    if a.merge:
        return merge(a)
    if not a.file:
        raise ExperimentError("an experiment file is needed (e.g. deploy/experiments/paper.yaml)")
    exp = overridden(a)
    if a.emit_jobs:
        from qs_experiment import jobs
        commands = jobs.emit(exp, ROOT, a.emit_jobs)
        print(f"experiment: {len(commands)} jobs in {a.emit_jobs} (parallel --jobs J < {a.emit_jobs}) and "
              f"{a.emit_jobs}.slurm (sbatch); then: experiment --merge {jobs.job_dirs(exp)}/* --into DIR",
              file=sys.stderr)
        return 0
    from qs_experiment.run import Runner
    return Runner(exp, launcher(), exp.jobs, a.series).run()


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except ExperimentError as e:
        print(f"quadsoccer experiment: {e}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        sys.exit(130)
