#!/usr/bin/env bash
# What the live viewer costs a match: plays the same seeded lockstep match PAIRS times,
# alternately without and with `--view` plus a client that reads the state stream and polls
# the selected robot's camera 5 times a second (the page's rates), and prints each run's wall
# time, the stream's update rate and the median ratio of the pairs.
#
# usage: scripts/viewer_cost.sh [PAIRS] [SECONDS] [DOMAIN]   (defaults 5, 20, 229)
# Runs inside a private loopback-only network namespace; every process it starts is bounded
# by the match's own duration (and a timeout).
set -euo pipefail
pairs=${1:-5}
seconds=${2:-20}
domain=${3:-229}
here=$(cd "$(dirname "$0")/.." && pwd)
launch="${QS_BUILD_DIR:-$here/build}/bin/quadsoccer-launch"
[[ -x "$launch" ]] || { echo "viewer_cost: $launch not built (./quadsoccer build)" >&2; exit 2; }

if [[ "${QS_IN_NETNS:-}" != 1 ]]; then
  exec unshare -n env QS_IN_NETNS=1 bash -c 'ip link set lo up && exec "$0" "$@"' "$0" "$@"
fi

port=18431
tmp=$(mktemp -d)
trap '[[ -n "${QS_KEEP:-}" ]] || rm -rf "$tmp"' EXIT

run_plain() {
  /usr/bin/time -f %e -o "$tmp/t" timeout $((seconds * 10 + 60)) "$launch" --seed 7 \
    --duration "$seconds" --domain "$domain" --no-log --weights-dir '' >"$tmp/out" 2>&1
  cat "$tmp/t"
}

# the client, as light as a browser tab: one process, one SSE stream (a time stamp per state
# received) and a camera request every 200 ms on a kept-alive connection, until the viewer goes
client() {
  python3 - "$port" "$tmp/stream" <<'PY'
import http.client, sys, threading, time
port, out = int(sys.argv[1]), sys.argv[2]
for _ in range(600):  # the viewer comes up with the match; give up after 30 s
    try:
        http.client.HTTPConnection("127.0.0.1", port, timeout=2).request("GET", "/api/info")
        break
    except OSError:
        time.sleep(0.05)
else:
    sys.exit(0)
def stream():
    try:
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
        c.request("GET", "/api/stream")
        r = c.getresponse()
        with open(out, "w") as f:
            while True:
                line = r.fp.readline()
                if not line:
                    return
                if line.startswith(b"data:"):
                    f.write(f"{time.time():.6f}\n")
    except OSError:
        return
threading.Thread(target=stream, daemon=True).start()
cam = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
while True:
    try:
        cam.request("GET", "/api/camera?robot=red/1")
        cam.getresponse().read()
    except (OSError, http.client.HTTPException):
        break
    time.sleep(0.2)
PY
}

run_view() {
  rm -f "$tmp/stream"
  client &
  local c=$!
  /usr/bin/time -f %e -o "$tmp/t" timeout $((seconds * 10 + 60)) "$launch" --seed 7 \
    --duration "$seconds" --domain "$domain" --no-log --weights-dir '' --view --port "$port" \
    >"$tmp/out" 2>&1
  wait "$c" 2>/dev/null || true
  cat "$tmp/t"
}

# the simulator's own wall time of the played ticks (without start-up and shutdown)
sim_wall() { grep -o 'simulated in [0-9.]* s wall' "$tmp/out" | grep -o '[0-9.]*' | tail -1; }

printf '%-5s %-9s %-9s %-7s %-13s %-13s %s\n' pair plain_s view_s ratio plain_sim_s view_sim_s \
  stream_updates_per_s
ratios=()
for ((i = 1; i <= pairs; i++)); do
  a=$(run_plain)
  sa=$(sim_wall)
  b=$(run_view)
  sb=$(sim_wall)
  # states per second between the first and the last state received
  rate=$(awk 'NR == 1 { f = $1 } { l = $1 } END { printf "%.1f", (NR > 1 ? (NR - 1) / (l - f) : 0) }' \
    "$tmp/stream" 2>/dev/null || true)
  r=$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", b / a }')
  ratios+=("$r")
  printf '%-5s %-9s %-9s %-7s %-13s %-13s %s\n' "$i" "$a" "$b" "$r" "$sa" "$sb" "$rate"
done
printf '%s\n' "${ratios[@]}" | sort -n | awk '{ v[NR] = $1 } END {
  m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
  printf "median wall-time ratio with/without the viewer: %.3f (%+.1f %%)\n", m, (m - 1) * 100 }'
