#!/usr/bin/env bash
# A series of seeded games in which the red team's learned rule weights carry from one game
# to the next (the paper's learning series, docs/paper.md), with one recording per game and a
# table at the end: score, red and blue touches, red's role shares, localisation error and
# wall time per game.
#
#   scripts/series.sh [--games N] [--first-seed S] [--learning-c C] [--out DIR] [match options...]
#
# Defaults: 5 games, seeds 1..5, C 120, DIR logs/series-C<C>. The weights start fresh in
# DIR/weights (delete nothing else). Match options (e.g. --duration 60) go to every game.
# Runs inside a loopback-only network namespace when it can (as ./quadsoccer test does).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
games=5 first=1 c=120 out=""
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --games) games=$2; shift 2 ;;
    --first-seed) first=$2; shift 2 ;;
    --learning-c) c=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n 2,11p "$0"; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
[[ "$games" =~ ^[1-9][0-9]*$ ]] || { echo "series: --games must be a positive integer, not '$games'" >&2; exit 2; }
[[ "$first" =~ ^[0-9]+$ ]] || { echo "series: --first-seed must be a non-negative integer, not '$first'" >&2; exit 2; }
out=${out:-$root/logs/series-C$c}
mkdir -p "$out"
rm -rf "$out/weights"
launch=${QS_BUILD_DIR:-$root/build}/bin/quadsoccer-launch
[ -x "$launch" ] || { echo "series: $launch not built (run ./quadsoccer build)" >&2; exit 1; }

run() {
  if [ "${QS_IN_NETNS:-}" != 1 ] && unshare -n true 2>/dev/null; then
    QS_IN_NETNS=1 unshare -n bash -c 'ip link set lo up && exec "$@"' netns "$@"
  else
    "$@"
  fi
}

cd "$root"
summary="$out/summary.txt"
: > "$summary"
for ((g = 0; g < games; g++)); do
  seed=$((first + g))
  t0=$(date +%s.%N)
  run "$launch" --seed "$seed" --learning-c "$c" --weights-dir "$out/weights" --log "$out/game$((g + 1)).db" \
    "${args[@]}" > "$out/game$((g + 1)).txt" 2>&1 || { echo "series: game $((g + 1)) failed, see $out/game$((g + 1)).txt" >&2; exit 1; }
  t1=$(date +%s.%N)
  {
    echo "game $((g + 1)) seed $seed wall $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s"
    grep -E '^final:|^  (red|blue)/' "$out/game$((g + 1)).txt"
  } | tee -a "$summary"
done
echo "series: $games games, C $c; recordings, outputs and summary in $out"
