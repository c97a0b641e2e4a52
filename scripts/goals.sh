#!/usr/bin/env bash
# Do goals happen? N default matches with fresh weights each (every game starts from the
# rule file's initial weights: its own empty weights directory), headless, and per game the
# score, the scorers (credited goals per robot) and the own goals, from each match's
# --summary JSON; then the totals: games with a goal, goals in all, goals per team.
#
#   scripts/goals.sh [--games N] [--first-seed S] [--duration S] [--learning-c C]
#                    [--jobs J] [--domain D] [--out DIR] [match options...]
#
# Defaults: 10 games, seeds 1..10, 120 s, C 120, 1 job, domains from 190 (game g uses D + g),
# DIR logs/goals. Runs inside a loopback-only network namespace when it can.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
games=10 first=1 duration=120 c=120 jobs=1 domain=190 out=""
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --games) games=$2; shift 2 ;;
    --first-seed) first=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --learning-c) c=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n 2,11p "$0"; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
for v in games jobs; do
  [[ "${!v}" =~ ^[1-9][0-9]*$ ]] || { echo "goals: --$v must be a positive integer, not '${!v}'" >&2; exit 2; }
done
for v in first domain; do
  [[ "${!v}" =~ ^[0-9]+$ ]] || { echo "goals: --${v/first/first-seed} must be a non-negative integer, not '${!v}'" >&2; exit 2; }
done
out=${out:-$root/logs/goals}
mkdir -p "$out"
launch=${QS_BUILD_DIR:-$root/build}/bin/quadsoccer-launch
[ -x "$launch" ] || { echo "goals: $launch not built (run ./quadsoccer build)" >&2; exit 1; }

in_netns() {
  if [ "${QS_IN_NETNS:-}" != 1 ] && unshare -n true 2>/dev/null; then
    QS_IN_NETNS=1 unshare -n bash -c 'ip link set lo up && exec "$@"' netns "$@"
  else
    "$@"
  fi
}

game() {  # game index (1-based)
  local g=$1 seed=$((first + $1 - 1))
  rm -rf "$out/weights_$g" && mkdir -p "$out/weights_$g"
  in_netns "$launch" --seed "$seed" --duration "$duration" --learning-c "$c" \
    --weights-dir "$out/weights_$g" --domain $((domain + g)) --no-log \
    --summary "$out/game$g.json" "${args[@]}" > "$out/game$g.txt" 2>&1 ||
    echo "goals: game $g (seed $seed) exited $?; see $out/game$g.txt" >&2
}

cd "$root"
for ((g = 1; g <= games; g++)); do
  game "$g" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
done
wait
python3 - "$out" "$games" "$first" <<'PY'
import json, sys
out, games, first = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
print("| game | seed | red : blue | scorers | own goals |")
print("|---|---|---|---|---|")
total = {"red": 0, "blue": 0}
with_goal = 0
for g in range(1, games + 1):
    try:
        s = json.load(open(f"{out}/game{g}.json"))
    except (OSError, ValueError):
        print(f"| {g} | {first + g - 1} | (no summary) | | |")
        continue
    score = s.get("score", {"red": 0, "blue": 0})
    scorers = ", ".join(f"{r['robot']} {r['goals']}" for r in s["robots"] if r.get("goals"))
    own = ", ".join(f"{r['robot']} {r['own_goals']}" for r in s["robots"] if r.get("own_goals"))
    total["red"] += score["red"]
    total["blue"] += score["blue"]
    with_goal += (score["red"] + score["blue"]) > 0
    print(f"| {g} | {first + g - 1} | {score['red']} : {score['blue']} | {scorers or '-'} | {own or '-'} |")
print(f"\ngames with a goal: {with_goal} of {games}; goals: {total['red'] + total['blue']} "
      f"(red {total['red']}, blue {total['blue']})")
PY
