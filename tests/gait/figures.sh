#!/usr/bin/env bash
# The walking figures of docs/walking.md: every command prints one JSON object.
# Usage: tests/gait/figures.sh [BUILD_DIR]   (about 10 minutes on one core)
set -u
B=${1:-build}/bin/quadsoccer-gait-test
run() { echo "\$ quadsoccer gait-test $*"; "$B" "$@"; echo; }
run --gait forward --runs 10 --seconds 60
for v in 0.08 0.10 0.12 0.14; do run --gait forward --speed $v --runs 10 --seconds 60; done
run --gait backward --runs 10 --seconds 60
for r in 0.15 0.3 0.6; do run --gait turn-left --radius $r --runs 3 --seconds 60; run --gait turn-right --radius $r --runs 3 --seconds 60; done
run --gait rotate-cw --runs 3 --seconds 60
run --gait rotate-ccw --runs 3 --seconds 60
for g in orbit-ccw orbit-cw; do for p in 0.15 0.2 0.3; do run --gait $g --pivot $p --runs 10 --seconds 60; done; done
for p in 0.2 0.4; do run --gait orbit-ccw --pivot 0.2 --push $p --runs 10 --seconds 60; done
run --gait orbit-cw --pivot 0.2 --transitions --runs 10 --seconds 60
for g in forward turn-left rotate-ccw; do run --gait $g --transitions --runs 3 --seconds 60; done
for p in 0.05 0.10 0.15 0.30 0.50; do run --gait forward --push $p --runs 10 --seconds 60; run --gait forward --push $p --no-sway --runs 10 --seconds 60; done
run --gait turn-left --radius 0.3 --transitions --seconds 600
run --standup left --runs 20
run --standup right --runs 20
