#!/usr/bin/env python3
"""Play figures from a match recording (docs/recording.md): per robot the ball touches,
role shares, time with the ball in view, localisation error; per game the goals.

    services/robot/strategy/tools/match_report.py LOG.db [--trace DIR] [--events] [--kicks]

With --kicks, every kick from the ground truth: where the ball lay, how fast it left, where
its line met the goal line the kicker attacks, where it stopped, the first other robot it
came near, and whether a goal followed; then per team how many went at the mouth, how many
of those a robot stopped, how many went in (the default field's 2.8 m and 0.6 m mouth, or
--field-length and --goal-width).

Reads schema 4 recordings (compressed blocks, through the `zstd` tool) and older ones.
Decodes the XCDR1 samples of qs_ground_truth, qs_robot_status, qs_vision_report and
qs_referee_event (idl/*.idl; every type is @final, little endian). With --trace DIR it
also reads the robots' decision traces (QS_STRATEGY_TRACE=DIR, docs/strategy.md) and
compares each robot's ball estimate with the ground truth.
"""
import argparse
import math
import os
import sqlite3
import struct
import subprocess
import sys
from collections import defaultdict

ROLES = ["none", "go_to_ball", "kicker", "defender", "intercept", "search", "withdraw",
         "interceptor", "goalie"]
EVENTS = ["goal", "touch", "fallen", "reset", "lost", "joined", "ball_reset", "kickoff",
          "halftime", "end", "rejected"]
TEAMS = ["red", "blue"]


class Cdr:
    """XCDR1 reader: primitives aligned to their size from the start of the payload."""

    def __init__(self, blob):
        self.b = blob
        self.o = 4  # encapsulation header

    def _get(self, fmt, size):
        rel = self.o - 4
        if rel % size:
            self.o += size - rel % size
        v = struct.unpack_from("<" + fmt, self.b, self.o)[0]
        self.o += size
        return v

    def u8(self): return self._get("B", 1)
    def bool(self): return self._get("B", 1) != 0
    def u16(self): return self._get("H", 2)
    def i16(self): return self._get("h", 2)
    def u32(self): return self._get("I", 4)
    def i32(self): return self._get("i", 4)
    def u64(self): return self._get("Q", 8)
    def f32(self): return self._get("f", 4)
    def f64(self): return self._get("d", 8)

    def robot(self):
        team = self.i32()
        return "%s/%d" % (TEAMS[team], self.u8())

    def string(self):
        n = self.u32()
        s = self.b[self.o:self.o + n - 1].decode("utf-8", "replace")
        self.o += n
        return s


def body_truth(c):
    pos = (c.f64(), c.f64(), c.f64())
    q = (c.f64(), c.f64(), c.f64(), c.f64())
    for _ in range(6):
        c.f64()
    w, x, y, z = q
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return pos, yaw


def ground_truth(blob):
    c = Cdr(blob)
    tick = c.u32()
    t = c.f64()
    c.u64()  # world_hash
    ball, _ = body_truth(c)
    robots = {}
    for _ in range(c.u32()):
        name = c.robot()
        pos, yaw = body_truth(c)
        fallen = c.bool()
        c.bool()
        robots[name] = (pos[0], pos[1], yaw, fallen)
    return tick, t, ball, robots


def robot_status(blob):
    c = Cdr(blob)
    s = {"robot": c.robot(), "tick": c.u32(), "role": c.i32(), "rule": c.i16()}
    s["weights"] = [c.f32() for _ in range(c.u32())]
    s["gait"] = c.i32()
    c.f32()
    s["fallen"] = c.bool()
    s["falls"] = c.u32()
    s["touches"] = c.u32()
    s["pose"] = (c.f64(), c.f64(), c.f64())
    s["sigma"] = c.f32()
    s["role_seconds"] = [c.f32() for _ in range(c.u32())]
    s["goals"] = c.u32()
    return s


def vision_report(blob):
    c = Cdr(blob)
    robot = c.robot()
    c.u32()
    capture_ns = c.u64()
    c.u32()
    c.u32()
    labels = []
    for _ in range(c.u32()):
        label = c.i32()
        c.u8()
        c.f32(); c.f32(); c.f32(); c.u32()
        c.u16(); c.u16(); c.u16(); c.u16()
        c.bool()
        labels.append(label)
    return robot, capture_ns, labels


def referee_event(blob):
    c = Cdr(blob)
    c.u64()
    kind = c.i32()
    tick = c.u32()
    t = c.f64()
    team = TEAMS[c.i32()]
    has_robot = c.bool()
    robot = c.robot()
    detail = c.string()
    return EVENTS[kind] if kind < len(EVENTS) else str(kind), tick, t, team, robot if has_robot else None, detail


GAIT_KICK = 7  # qs_msg_GaitMode (idl/perception.idl)
STRIKE_SPEED = 0.2  # m/s: a kick that sent the ball off at least this fast struck it
NEAR_ROBOT = 0.15  # m, ball centre to a robot's trunk centre: the ball came near that robot
BALL_RADIUS = 0.04  # m
TELEPORT_SPEED = 3.0  # m/s: faster than any kick; the referee put the ball somewhere else


def kick_outcomes(truth, kicks, goal_ticks, half_length=1.4, goal_width=0.6):
    """One dict per kick. truth: tick -> (t, (x, y, z) ball, {robot: (x, y, yaw, fallen)});
    kicks: [(tick, robot)] of kick starts; goal_ticks: ticks of goals. The ball's speed comes
    from the truth's positions over 0.05 s (of ticks: the match clock stands still in a pause);
    its line is taken at its fastest within 3 s, a jump faster than TELEPORT_SPEED (the
    referee placing the ball) ends what the kick did."""
    ticks = sorted(truth)
    if len(ticks) < 2:
        return []
    # the tick's length: the match clock stands still in the pauses, the ticks go on
    steps = sorted((truth[b][0] - truth[a][0]) / (b - a) for a, b in zip(ticks, ticks[1:])
                   if truth[b][0] > truth[a][0])
    dt_tick = steps[len(steps) // 2] if steps else 0.01
    lag = max(1, round(0.05 / dt_tick))
    index = {k: i for i, k in enumerate(ticks)}
    out = []
    for tick, robot in kicks:
        i0 = index.get(tick)
        if i0 is None:
            continue
        attack = 1.0 if robot.startswith("red") else -1.0
        ball0 = truth[tick][1]

        def velocity(i):
            ta, tb = ticks[max(i - lag, 0)], ticks[i]
            a, b = truth[ta], truth[tb]
            dt = (tb - ta) * dt_tick
            return ((b[1][0] - a[1][0]) / dt, (b[1][1] - a[1][1]) / dt) if dt > 0 else (0.0, 0.0)

        best, best_i = 0.0, i0
        i = i0
        while i < len(ticks) and (ticks[i] - tick) * dt_tick <= 3.0:
            v = math.hypot(*velocity(i))
            if v > TELEPORT_SPEED:
                break  # dropped back or reset: what the kick did ends here
            if v > best:
                best, best_i = v, i
            i += 1
        k = {"t": truth[tick][0], "robot": robot, "ball": ball0[:2], "speed": best,
             "goal_distance": math.hypot(attack * half_length - ball0[0], ball0[1]),
             "cross": None, "end": ball0[:2], "met": None, "goal": False}
        out.append(k)
        if best < STRIKE_SPEED:
            continue
        vx, vy = velocity(best_i)
        bx, by = truth[ticks[best_i]][1][:2]
        if vx * attack > 1e-6:
            k["cross"] = by + (attack * half_length - bx) / vx * vy
        i = best_i
        while i + 1 < len(ticks) and (ticks[i] - ticks[best_i]) * dt_tick < 10.0:
            i += 1
            ball, robots = truth[ticks[i]][1], truth[ticks[i]][2]
            if k["met"] is None:
                for name, (x, y, _, _) in sorted(robots.items()):
                    if name != robot and math.hypot(x - ball[0], y - ball[1]) < NEAR_ROBOT:
                        k["met"] = (name, ball[0], ball[1])
                        break
            v = math.hypot(*velocity(i))
            if v > TELEPORT_SPEED:
                i -= 1
                break
            if v < 0.02:
                break
        k["end"] = truth[ticks[i]][1][:2]
        k["goal"] = any(tick < g <= ticks[i] + round(2.0 / dt_tick) for g in goal_ticks)
        k["on_target"] = k["cross"] is not None and abs(k["cross"]) <= 0.5 * goal_width - BALL_RADIUS
    return out


def kick_report(outcomes):
    lines = ["kicks (ground truth): t s, robot, ball at, to the goal m, speed m/s, meets the goal line at y, "
             "stopped at, the first other robot it came within %.2f m of" % NEAR_ROBOT]
    for k in outcomes:
        line = "  %6.1f %-7s (%5.2f, %5.2f) %4.2f m  %4.2f m/s" % (k["t"], k["robot"], k["ball"][0], k["ball"][1],
                                                            k["goal_distance"], k["speed"])
        if k["speed"] < STRIKE_SPEED:
            lines.append(line + "  did not strike the ball")
            continue
        line += "  y %s  stopped (%5.2f, %5.2f)" % ("%5.2f" % k["cross"] if k["cross"] is not None else "  -  ",
                                                    k["end"][0], k["end"][1])
        if k["met"]:
            line += "  met %s at (%.2f, %.2f)" % k["met"]
        lines.append(line + ("  GOAL" if k["goal"] else ""))
    for team in TEAMS:
        mine = [k for k in outcomes if k["robot"].startswith(team)]
        struck = [k for k in mine if k["speed"] >= STRIKE_SPEED]
        on = [k for k in struck if k.get("on_target")]
        lines.append("%s: %d kicks, %d struck the ball, %d at the mouth (%d of them met a robot first, %d goals), "
                     "%d wide, %d away from the goal; %d goals after a kick" %
                     (team, len(mine), len(struck), len(on), sum(1 for k in on if k["met"]),
                      sum(1 for k in on if k["goal"]), sum(1 for k in struck if k["cross"] is not None and not k.get("on_target")),
                      sum(1 for k in struck if k["cross"] is None), sum(1 for k in struck if k["goal"])))
    return lines


def varints(buf, pos, n):
    out = []
    for _ in range(n):
        v = shift = 0
        while True:
            b = buf[pos]
            pos += 1
            v |= (b & 0x7F) << shift
            shift += 7
            if not b & 0x80:
                break
        out.append(v)
    return out, pos


def predicted_samples(body, n, size):
    """Codec 5: per 32-bit word its predictor's order, then the zigzagged residuals as byte
    planes, then the bytes after the last word as planes of deltas from the sample before."""
    words, out = size // 4, bytearray(n * size)
    planes = body[words:]
    for k in range(words):
        order, x = body[k], []
        for i in range(n):
            z = sum(planes[(4 * k + b) * n + i] << (8 * b) for b in range(4))
            r = (z >> 1) ^ (-(z & 1) & 0xFFFFFFFF)
            p = 0 if order == 0 or i == 0 else x[i - 1] if order == 1 or i == 1 else 2 * x[i - 1] - x[i - 2]
            x.append((r + p) & 0xFFFFFFFF)
            out[i * size + 4 * k:i * size + 4 * k + 4] = x[i].to_bytes(4, "little")
    for j in range(4 * words, size):
        for i in range(n):
            out[i * size + j] = (planes[j * n + i] + (out[(i - 1) * size + j] if i else 0)) & 0xFF
    return bytes(out)


def block_samples(codec, count, seqs, data):
    """(seq, cdr) of a schema 4 block (common/recording/sample_block.hpp), via the zstd tool."""
    raw = subprocess.run(["zstd", "-d", "-q", "-c"], input=data, capture_output=True, check=True).stdout
    zz, _ = varints(seqs, 0, count)
    seq, prev = [], 0
    for v in zz:
        prev += (v >> 1) ^ -(v & 1)
        seq.append(prev)
    sizes, pos = varints(raw, 0, count)
    _, pos = varints(raw, pos, 2 * count)  # source and reception stamps
    body = raw[pos:]
    if codec == 2 and count:  # columns: byte j of every sample, then byte j + 1
        n, size = count, sizes[0]
        body = bytes(body[j * n + i] for i in range(n) for j in range(size))
    if codec == 5 and count:
        body = predicted_samples(body, count, sizes[0])
    if codec == 4:
        raise SystemExit("match_report.py: camera frame blocks (codec 4) are not read here")
    out, at = [], 0
    for k, size in enumerate(sizes):
        cdr = bytearray(body[at:at + size])
        if codec == 3:  # pixels: each byte minus the one 2 (even) or 4 (odd) before it
            for j in range(size):
                d = 4 if j & 1 else 2
                if j >= d:
                    cdr[j] = (cdr[j] + cdr[j - d]) & 0xFF
        out.append((seq[k], bytes(cdr)))
        at += size
    return out


def rows(db, topic):
    """The samples of a topic in recording order, as (cdr,) rows: schema 4 blocks or older rows."""
    if not db.execute("SELECT 1 FROM sqlite_master WHERE name = 'sample_blocks'").fetchone():
        return db.execute("SELECT cdr FROM samples WHERE topic = ? ORDER BY id", (topic,))
    ids = "SELECT id FROM streams WHERE topic = ?"
    out = []
    for codec, count, seqs, data in db.execute(
            "SELECT codec, count, seqs, data FROM sample_blocks WHERE stream IN (%s)" % ids, (topic,)):
        out.extend(block_samples(codec, count, seqs, data))
    out.extend(db.execute("SELECT seq, cdr FROM sample_tail WHERE stream IN (%s)" % ids, (topic,)))
    out.sort(key=lambda r: r[0])
    return [(cdr,) for _, cdr in out]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("--trace", help="directory of the robots' decision traces")
    ap.add_argument("--events", action="store_true", help="print the goal and ball-reset events")
    ap.add_argument("--kicks", action="store_true", help="every kick: where it went and what stopped it")
    ap.add_argument("--field-length", type=float, default=2.8, help="m, goal line to goal line (--kicks)")
    ap.add_argument("--goal-width", type=float, default=0.6, help="m, the mouth between the posts (--kicks)")
    a = ap.parse_args()
    db = sqlite3.connect(a.log)

    truth = {}  # tick -> (t, ball, robots)
    for (blob,) in rows(db, "qs_ground_truth"):
        tick, t, ball, robots = ground_truth(blob)
        truth[tick] = (t, ball, robots)
    ticks = sorted(truth)

    # events
    touches = defaultdict(int)
    goals = {"red": 0, "blue": 0}
    ball_resets = 0
    events = []
    goal_ticks = []
    seen_seq = set()
    for (blob,) in rows(db, "qs_referee_event"):
        ev = referee_event(blob)
        key = (ev[0], ev[1], ev[4])
        if key in seen_seq:
            continue  # transient-local duplicates
        seen_seq.add(key)
        kind, tick, t, team, robot, detail = ev
        if kind == "touch" and robot:
            touches[robot] += 1
        elif kind == "goal":
            goals[team] += 1
            goal_ticks.append(tick)
            events.append("  %6.1f s goal %s (%s) %s" % (t, team, robot, detail))
        elif kind == "ball_reset":
            ball_resets += 1
            events.append("  %6.1f s ball reset %s" % (t, detail))

    # statuses: role shares from the last status, localisation error against the truth
    last_status = {}
    loc_err = defaultdict(list)
    kicks = []
    for (blob,) in rows(db, "qs_robot_status"):
        s = robot_status(blob)
        before = last_status.get(s["robot"])
        if s["gait"] == GAIT_KICK and (before is None or before["gait"] != GAIT_KICK):
            kicks.append((s["tick"], s["robot"]))
        last_status[s["robot"]] = s
        tr = truth.get(s["tick"])
        if tr and s["robot"] in tr[2] and s["sigma"] >= 0:
            x, y, yaw, fallen = tr[2][s["robot"]]
            loc_err[s["robot"]].append(math.hypot(s["pose"][0] - x, s["pose"][1] - y))

    # vision: fraction of frames with the ball in view
    frames = defaultdict(int)
    ball_frames = defaultdict(int)
    for (blob,) in rows(db, "qs_vision_report"):
        robot, _, labels = vision_report(blob)
        frames[robot] += 1
        if 0 in labels:
            ball_frames[robot] += 1

    # truth: ball in each half, ball near walls, robots near walls
    half = length = None
    if ticks:
        in_blue_half = sum(1 for k in ticks if truth[k][1][0] > 0)
        print("ball in blue's half %.0f%% of %d truth samples" % (100.0 * in_blue_half / len(ticks), len(ticks)))

    print("goals red %d : %d blue, ball resets %d" % (goals["red"], goals["blue"], ball_resets))
    if a.events:
        print("\n".join(events))
    names = sorted(set(last_status) | set(frames), key=lambda n: (n.split("/")[0] != "red", n))
    for n in names:
        s = last_status.get(n)
        line = "  %-7s touches %3d" % (n, touches[n])
        if n in frames:
            line += "  ball in view %3.0f%% of %d frames" % (100.0 * ball_frames[n] / max(frames[n], 1), frames[n])
        if loc_err[n]:
            e = sorted(loc_err[n])
            line += "  loc err m p50 %.2f p90 %.2f" % (e[len(e) // 2], e[int(0.9 * len(e))])
        if s:
            tot = sum(s["role_seconds"]) or 1
            shares = ["%s %.0f%%" % (ROLES[i], 100 * v / tot) for i, v in enumerate(s["role_seconds"])
                      if i < len(ROLES) and v > 0 and i > 0]
            line += "  roles " + " ".join(shares)
        print(line)

    if a.kicks:
        print("\n".join(kick_report(kick_outcomes(truth, kicks, goal_ticks, 0.5 * a.field_length, a.goal_width))))
    if a.trace:
        trace_report(a.trace, truth)


def trace_report(directory, truth):
    """Each trace line: tick t role rule ball_known ball_seen certainty bx by (body) px py pth sigma ..."""
    for f in sorted(os.listdir(directory)):
        if not f.endswith(".trace"):
            continue
        name = f[:-6].replace("_", "/")
        n = known = seen = 0
        errs = []
        for line in open(os.path.join(directory, f)):
            p = line.split()
            if len(p) < 12 or p[0] == "#":
                continue
            tick = int(p[0])
            tr = truth.get(tick)
            if not tr:
                continue
            n += 1
            k, sn, cert = int(p[4]), int(p[5]), float(p[6])
            known += k and cert >= 0.2
            seen += sn
            if k and name in tr[2]:
                x, y, yaw, _ = tr[2][name]
                bx, by = float(p[7]), float(p[8])
                # the robot's body-frame ball through the true pose vs the true ball
                fx = x + math.cos(yaw) * bx - math.sin(yaw) * by
                fy = y + math.sin(yaw) * bx + math.cos(yaw) * by
                errs.append(math.hypot(fx - tr[1][0], fy - tr[1][1]))
        if n:
            errs.sort()
            e = (" ball err m p50 %.2f p90 %.2f" % (errs[len(errs) // 2], errs[int(0.9 * len(errs))])) if errs else ""
            print("  %-7s trace: ball seen %3.0f%%, seen or certain %3.0f%%%s" %
                  (name, 100.0 * seen / n, 100.0 * known / n, e))


if __name__ == "__main__":
    sys.exit(main())
