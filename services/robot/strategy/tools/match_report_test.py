#!/usr/bin/env python3
"""Unit tests of match_report.py's kick analysis (--kicks) on made-up ground truth: a ball
rolled at the mouth that goes in, one stopped by a robot on its line, one wide, one the kick
missed, and a blue kick toward the other goal."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import match_report  # noqa: E402

TICK = 0.01  # s
DECEL = 0.196  # m/s^2: the carpet's rolling resistance (docs/physics.md)


def rolled(start, direction, speed, robots, stop_at_x=None, seconds=8.0, kick_at=0.5):
    """tick -> (t, ball, robots): the ball still until kick_at, then rolling off along
    direction at speed and slowing on the carpet, stopped dead at x = stop_at_x if given."""
    ux, uy = direction
    n = math.hypot(ux, uy)
    ux, uy = ux / n, uy / n
    truth = {}
    for tick in range(int(seconds / TICK)):
        t = tick * TICK
        s = 0.0
        if t > kick_at:
            r = min(t - kick_at, speed / DECEL)
            s = speed * r - 0.5 * DECEL * r * r
        x, y = start[0] + s * ux, start[1] + s * uy
        if stop_at_x is not None and (x - stop_at_x) * ux > 0:
            x, y = stop_at_x, start[1] + (stop_at_x - start[0]) * uy / ux
        truth[tick] = (t, (x, y, 0.04), robots)
    return truth


class KickOutcomes(unittest.TestCase):
    def test_a_ball_rolled_into_the_mouth_is_at_the_mouth_and_a_goal(self):
        truth = rolled((0.5, 0.0), (1, 0.05), 1.0, {"red/2": (0.35, 0.0, 0.0, False)})
        goal_tick = next(k for k, v in sorted(truth.items()) if v[1][0] >= 1.4)
        (k,) = match_report.kick_outcomes(truth, [(50, "red/2")], [goal_tick])
        self.assertAlmostEqual(k["speed"], 1.0, delta=0.03)
        self.assertAlmostEqual(k["cross"], 0.045, delta=0.005)
        self.assertTrue(k["on_target"])
        self.assertTrue(k["goal"])
        self.assertIsNone(k["met"])
        self.assertAlmostEqual(k["goal_distance"], 0.9)

    def test_a_robot_on_the_line_stops_it(self):
        robots = {"red/2": (0.35, 0.0, 0.0, False), "blue/1": (1.0, 0.0, math.pi, False)}
        truth = rolled((0.5, 0.0), (1, 0.0), 1.0, robots, stop_at_x=0.88)
        (k,) = match_report.kick_outcomes(truth, [(50, "red/2")], [])
        self.assertTrue(k["on_target"])
        self.assertFalse(k["goal"])
        self.assertEqual(k["met"][0], "blue/1")
        self.assertAlmostEqual(k["end"][0], 0.88, delta=0.01)
        lines = match_report.kick_report([k])
        self.assertIn("red: 1 kicks, 1 struck the ball, 1 at the mouth (1 of them met a robot first, 0 goals)", lines[-2])

    def test_wide_missed_and_blue_toward_the_other_goal(self):
        wide = rolled((0.5, 0.0), (1, 0.6), 1.0, {})
        (k,) = match_report.kick_outcomes(wide, [(50, "red/3")], [])
        self.assertAlmostEqual(k["cross"], 0.54, delta=0.01)
        self.assertFalse(k["on_target"])
        missed = rolled((0.5, 0.0), (1, 0), 0.0, {})
        (k,) = match_report.kick_outcomes(missed, [(50, "red/3")], [])
        self.assertLess(k["speed"], match_report.STRIKE_SPEED)
        self.assertIn("did not strike the ball", match_report.kick_report([k])[1])
        blue = rolled((-0.2, 0.1), (-1, 0), 1.0, {})
        (k,) = match_report.kick_outcomes(blue, [(50, "blue/2")], [])
        self.assertAlmostEqual(k["cross"], 0.1, delta=0.005)  # blue attacks the goal at x = -1.4
        self.assertTrue(k["on_target"])
        # the referee drops the ball back while it rolls: the jump is not the kick's speed
        dropped = rolled((0.5, 0.0), (1, 0.6), 0.5, {})
        for tick in dropped:
            if tick >= 80:
                dropped[tick] = (dropped[tick][0], (0.0, 0.0, 0.04), {})
        (k,) = match_report.kick_outcomes(dropped, [(50, "red/3")], [])
        self.assertAlmostEqual(k["speed"], 0.5, delta=0.03)
        self.assertNotEqual(k["end"], (0.0, 0.0))
        backward = rolled((-0.2, 0.1), (1, 0), 1.0, {})
        (k,) = match_report.kick_outcomes(backward, [(50, "blue/2")], [])
        self.assertIsNone(k["cross"])
        self.assertIn("1 away from the goal", match_report.kick_report([k])[-1])


if __name__ == "__main__":
    unittest.main()
