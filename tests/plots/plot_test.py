#!/usr/bin/python3
"""scripts/qs_plot.py on small data files of each kind: the PNG is made, is a real PNG of a
figure's size and holds more than one colour; bad data is one line on stderr and exit 2."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

SOURCE = os.environ.get("QS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "qs_plot.py")


def plot(kind, data, out):
    return subprocess.run([sys.executable, SCRIPT, kind, data, out], capture_output=True,
                          text=True, timeout=120)


class PlotTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def assert_figure(self, png, min_w, min_h):
        self.assertTrue(os.path.exists(png))
        self.assertGreater(os.path.getsize(png), 10000)  # axes, ticks, text: not a blank
        img = mpimg.imread(png)
        self.assertGreaterEqual(img.shape[1], min_w)
        self.assertGreaterEqual(img.shape[0], min_h)
        colours = np.unique((img[:, :, :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
        self.assertGreater(len(colours), 20)

    def test_gait_stability(self):
        data = self.path("gait.csv")
        with open(data, "w") as f:
            f.write("gait,sway_mm,phase,margin_mm,margin_no_sway_mm\n")
            for g, a in (("forward", 6.0), ("backward", 6.0)):
                for k in range(40):
                    p = k / 40
                    f.write(f"\"{g}\",{a},{p:.4f},{10 + 5 * np.sin(6.28 * p):.3f},"
                            f"{-2 + 8 * np.cos(6.28 * p):.3f}\n")
        out = self.path("gait.png")
        r = plot("gait-stability", data, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_figure(out, 1000, 250)

    def test_calibration_tables(self):
        data = self.path("tables.csv")
        with open(data, "w") as f:
            f.write("table,feature_name,kind,feature,distance_m\n")
            for t in ("ball", "goal"):
                for k in range(1, 60):
                    f.write(f"{t},area px,sample,{k * 20},{3.0 / (k ** 0.5):.4f}\n")
                for k in (1, 10, 30, 59):
                    f.write(f"{t},area px,fitted,{k * 20},{3.0 / (k ** 0.5):.4f}\n")
        out = self.path("tables.png")
        r = plot("calibration-tables", data, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_figure(out, 800, 300)

    def test_calibration_frame_has_a_legend(self):
        for name, colour in (("a.png", (1, 0.5, 0)), ("b.png", (0, 0, 1))):
            img = np.zeros((144, 176, 3))
            img[40:80, 50:100] = colour
            mpimg.imsave(self.path(name), img)
        data = self.path("frame.json")
        with open(data, "w") as f:
            json.dump({"title": "frame 1", "width_px": 176, "height_px": 144,
                       "panels": [{"title": "camera", "image": "a.png"},
                                  {"title": "wanted", "image": "b.png"}],
                       "classes": [{"name": "orange", "colour": "#ff8000"},
                                   {"name": "no class", "colour": "#000000"}]}, f)
        out = self.path("frame.png")
        r = plot("calibration-frame", data, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_figure(out, 800, 300)
        # the legend's swatch of the orange class is drawn below the panels
        img = (mpimg.imread(out)[:, :, :3] * 255).astype(int)
        lower = img[int(img.shape[0] * 0.8):]
        orange = np.all(np.abs(lower - [255, 128, 0]) < 8, axis=2)
        self.assertGreater(orange.sum(), 20)

    def test_bad_data_is_one_line_and_exit_2(self):
        bad = self.path("bad.csv")
        with open(bad, "w") as f:
            f.write("gait,phase\nforward,0.5\n")
        for kind, data in (("gait-stability", bad), ("calibration-tables", self.path("none.csv")),
                           ("calibration-frame", bad), ("no-such-kind", bad)):
            r = plot(kind, data, self.path("x.png"))
            self.assertEqual(r.returncode, 2, kind)
            self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
            self.assertTrue(r.stderr.startswith("qs_plot.py: "), r.stderr)
            self.assertFalse(os.path.exists(self.path("x.png")))


if __name__ == "__main__":
    unittest.main()
