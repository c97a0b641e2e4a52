#!/bin/bash
# Three "hosts" on one machine, for the three-host test (three_hosts_test.cpp): run inside
# `unshare -mnpf --kill-child --mount-proc`, so that the outer namespace holds only loopback
# and everything started here dies with it. Builds a bridge and three network namespaces
# a, b, c joined to it by veth links (198.18.0.2-4/24 on their eth0, nothing else), then
# starts each host's processes with the run.sh that `deploy plan` wrote into PLAN/<host>/.
#
#   three_hosts.sh PLAN [CUT_HOST CUT_S]
#
# With CUT_HOST: 2 s after kick-off, that host's link goes down for CUT_S s, then up again.
# When a's simulator exits, b and c are stopped (SIGTERM) as the launcher would stop them.
# Prints one "hosts: ..." line per step; each host's output stays in PLAN/<host>/.
set -euo pipefail
plan=$1 cut_host=${2:-} cut_s=${3:-3}
say() { echo "hosts: $*"; }

ip link set lo up
mount --make-rprivate /
mkdir -p /run/netns && mount -t tmpfs tmpfs /run/netns
ip link add br0 type bridge && ip link set br0 up
for h in a b c; do
  ip netns add $h
  ip link add v$h type veth peer name eth0 netns $h
  ip link set v$h master br0 && ip link set v$h up
done
n=1
for h in a b c; do
  n=$((n + 1))
  ip -n $h addr add 198.18.0.$n/24 dev eth0
  ip -n $h link set eth0 up && ip -n $h link set lo up
done
say "namespaces a b c on br0: $(ip -n a -br addr show eth0 | awk '{print $3}') $(ip -n b -br addr show eth0 | awk '{print $3}') $(ip -n c -br addr show eth0 | awk '{print $3}')"

set +e
declare -A pid
for h in c b a; do
  ip netns exec $h "$plan/$h/run.sh" >"$plan/$h/run.out" 2>&1 &
  pid[$h]=$!
done
say "started c b a"

# waits up to $2 s (tenths) for $1 to appear in a's simulator log
wait_sim_log() {
  for _ in $(seq $(($2 * 10))); do
    grep -q "$1" "$plan/a/sim.log" 2>/dev/null && return 0
    kill -0 "${pid[a]}" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }
count() { grep -c "$1" "$plan/a/sim.log" 2>/dev/null || true; }
# the cut: the link down for cut_s s, watching a's log for the first robot declared lost;
# then up, watching until every robot lost meanwhile has joined again (up to 20 s)
cut() {
  local joined_before lost_after="" t_cut t_plug
  joined_before=$(count "robot joined")
  ip link set "v$cut_host" down
  t_cut=$(now)
  say "cut $cut_host"
  while awk -v a="$t_cut" -v b="$(now)" -v s="$cut_s" 'BEGIN { exit !(b - a < s) }'; do
    [ -z "$lost_after" ] && [ "$(count "robot lost")" -gt 0 ] && lost_after=$(since "$t_cut")
    sleep 0.05
  done
  ip link set "v$cut_host" up
  t_plug=$(now)
  say "plugged $cut_host after $(since "$t_cut") s; first robot lost ${lost_after:-never} s after the cut"
  for _ in $(seq 400); do
    [ "$(count "robot lost")" -gt 0 ] &&
      [ "$(count "robot joined")" -ge $((joined_before + $(count "robot lost"))) ] && break
    sleep 0.05
  done
  say "every lost robot joined again $(since "$t_plug") s after the plug ($(count "robot lost") lost, $(($(count "robot joined") - joined_before)) joined)"
}
if [ -n "$cut_host" ]; then
  if wait_sim_log "kick-off" 60; then
    sleep 2
    cut
  else
    say "no kick-off within 60 s"
  fi
fi

wait "${pid[a]}"
say "host a exited $?"
# as the launcher does at the end: the robots and the monitor are stopped (SIGTERM to each
# host's run.sh, which stops its processes); the monitor finishes its recording
sleep 1
for h in b c; do kill -TERM "${pid[$h]}" 2>/dev/null; done
for h in b c; do
  for _ in $(seq 200); do kill -0 "${pid[$h]}" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "${pid[$h]}" 2>/dev/null; then
    say "host $h still running 20 s after SIGTERM: killed"
    kill -KILL "${pid[$h]}"
  fi
  wait "${pid[$h]}"
  say "host $h exited $?"
done
