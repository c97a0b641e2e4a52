"""Job lists for batch engines: one command per independent series (a series' games must run
in order, series do not depend on each other). Writes OUT (a GNU parallel job list, one
shell command a line, that also runs over `parallel --sshlogin`) and OUT.slurm (a Slurm
job-array script whose task i runs line i+1 of OUT). Each command plays one series into
its own folder under <out>/jobs/, for `experiment --merge`; every host needs the source tree
and its build at the same paths (and the results folder on a shared file system, or fetched
back). Costs nothing measurable."""

import os
import shlex

from .run import plan
from .schema import Experiment


def job_dirs(exp: Experiment) -> str:
    return os.path.abspath(os.path.join(exp.out_dir(), "jobs"))


def emit(exp: Experiment, root: str, out: str) -> list:
    """Writes the job list and the Slurm script; returns the commands."""
    base = job_dirs(exp)
    # installed: the front command in bin/ (QS_FRONT_COMMAND), which never builds
    front = os.environ.get("QS_FRONT_COMMAND")
    exe = shlex.quote(front or os.path.join(root, "quadsoccer"))
    build = shlex.quote(os.path.abspath(os.environ.get("QS_BUILD_DIR") or os.path.join(root, "build")))
    env = "" if front else f"QS_BUILD_DIR={build} QS_NO_BUILD=1 "
    commands = []
    for s in plan(exp):
        commands.append(f"cd {shlex.quote(os.getcwd())} && {env}{exe} experiment "
                        f"{shlex.quote(os.path.abspath(exp.file))} --series {s.id} --games {exp.games} "
                        f"--replicates {exp.replicates} --jobs 1 --results-dir {shlex.quote(os.path.join(base, s.id))}")
    with open(out, "w") as f:
        f.write("".join(c + "\n" for c in commands))
    with open(out + ".slurm", "w") as f:
        f.write(_slurm(exp, os.path.abspath(out), len(commands)))
    return commands


def _slurm(exp: Experiment, jobs_file: str, n: int) -> str:
    return f"""#!/bin/bash
# Slurm job array: one task per independent series of the experiment {exp.name}
# ({n} series). Submit with: sbatch {jobs_file}.slurm
#SBATCH --job-name=qs-{exp.name}
#SBATCH --array=0-{n - 1}
#SBATCH --cpus-per-task=2
#SBATCH --output={os.path.dirname(jobs_file) or '.'}/slurm-%A_%a.out
set -euo pipefail
line=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" {shlex.quote(jobs_file)})
exec bash -c "$line"
"""
