#!/usr/bin/env bash
# quadsoccer: the front command of an installed quadsoccer (`cmake --install`, the Debian
# package), installed as bin/quadsoccer. It builds nothing: it runs the installed programs
# next to it, which read their data (deploy/) from ../share/quadsoccer.
#
#   quadsoccer match [options]     play a match (quadsoccer match --help), e.g.
#                                  quadsoccer match --red 1 --blue 1 --duration 5 --log /tmp/m.db
#   quadsoccer view LOG [--port P] | view --domain D    the web viewer
#   quadsoccer sim|robot|monitor|replay|vision|calibrate|gait-test|config-doc ... [args]
#   quadsoccer experiment FILE [--jobs J] | --report RESULTS.db   learning series
#   quadsoccer deploy plan FILE [--out DIR]   one match across several hosts
#   quadsoccer bench match|dds|physics|vision|vision-accuracy|render|viewer|recording [args]
#   quadsoccer secure init [DIR] [--encrypt] [--red N] [--blue N] [--days D]
#   quadsoccer data                the folder of the installed data (deploy/ is in it)
# Paths such as deploy/matches/default.yaml are looked up in the working folder first, then
# in the data folder ($QUADSOCCER_DATA_DIR overrides it).
set -euo pipefail

bin=$(cd "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")" && pwd)
data=${QUADSOCCER_DATA_DIR:-$(cd "$bin/../share/quadsoccer" 2>/dev/null && pwd || true)}

say() { echo "quadsoccer: $*" >&2; }

in_loopback_netns() {
  if unshare -n true 2>/dev/null; then
    unshare -n bash -c 'ip link set lo up && exec "$@"' netns "$@"
  else
    "$@"
  fi
}

tool() {
  local exe=$bin/$1
  shift
  [ -x "$exe" ] || { say "$exe is not installed"; exit 1; }
  exec "$exe" "$@"
}

need_data() { [ -n "$data" ] && [ -d "$data/deploy" ] || { say "no data folder ($bin/../share/quadsoccer)"; exit 1; }; }

bench() {
  local b=${1:-}
  [ -n "$b" ] || { say "usage: quadsoccer bench match|dds|physics|vision|vision-accuracy|render|viewer|recording [args]"; exit 2; }
  shift
  case "$b" in
    match) in_loopback_netns "$bin/match_bench" "$@" ;;
    dds) in_loopback_netns "$bin/dds_latency_bench" "$@" ;;
    physics) tool physics_bench "$@" ;;
    vision) tool vision_bench "$@" ;;
    vision-accuracy) tool vision_accuracy "$@" ;;
    render) tool render_bench "$@" ;;
    viewer) tool viewer_bench "$@" ;;
    recording) tool recording_bench "$@" ;;
    *) say "unknown benchmark '$b' (match, dds, physics, vision, vision-accuracy, render, viewer, recording)"; exit 2 ;;
  esac
}

cmd=${1:-help}
[ $# -gt 0 ] && shift
case "$cmd" in
  match) tool quadsoccer-launch "$@" ;;
  sim|robot|monitor|replay|view|vision|calibrate|gait-test|deploy|config-doc) tool "quadsoccer-$cmd" "$@" ;;
  experiment)
    need_data
    export QS_BIN_DIR=$bin QS_FRONT_COMMAND=$bin/quadsoccer
    in_loopback_netns /usr/bin/python3 "$data/tools/experiment/experiment.py" "$@"
    ;;
  bench) bench "$@" ;;
  secure)
    [ "${1:-}" = init ] || { say "usage: quadsoccer secure init [DIR] [--encrypt] [--red N] [--blue N] [--days D]"; exit 2; }
    shift
    need_data
    exec "$data/scripts/secure_init.sh" "$@"
    ;;
  data) need_data; echo "$data" ;;
  help|-h|--help) sed -n '6,16p' "$0" | sed 's/^# \{0,1\}//' ;;
  *) say "unknown command '$cmd' (match, view, sim, robot, monitor, replay, vision, calibrate, gait-test, config-doc, experiment, deploy, bench, secure, data)"; exit 2 ;;
esac
