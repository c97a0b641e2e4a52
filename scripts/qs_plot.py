#!/usr/bin/python3
"""The figures the tools draw from the data they write (matplotlib, Agg backend, PNG):

  qs_plot.py gait-stability DATA.csv OUT.png      gait_stability's margin against phase
  qs_plot.py calibration-tables DATA.csv OUT.png  quadsoccer-calibrate's distance tables
  qs_plot.py calibration-frame DATA.json OUT.png  a calibration frame: camera image, the
                                                  segmentation its labels ask for and the
                                                  pipeline's, with the colour classes' legend

DATA formats (written by the tools):
  gait-stability: CSV gait,sway_mm,phase,margin_mm,margin_no_sway_mm (phase 0..1 of a cycle)
  calibration-tables: CSV table,feature_name,kind,feature,distance_m (kind sample or fitted)
  calibration-frame: JSON {"title", "width_px", "height_px", "panels": [{"title", "image"}],
                           "classes": [{"name", "colour": "#rrggbb"}]} (images beside it)

Reads the data file (and the images a frame names); writes OUT.png. Bad input: one line on
stderr naming the file, exit 2. About a second per figure, most of it importing matplotlib.
"""
import csv
import json
import math
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.patches as mpatches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

DPI = 110


class BadInput(Exception):
    pass


def read_csv(path, columns):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise BadInput(f"{path}: cannot be read ({e.strerror})")
    if not rows:
        raise BadInput(f"{path}: no rows")
    missing = [c for c in columns if c not in rows[0]]
    if missing:
        raise BadInput(f"{path}: no column {', '.join(missing)}")
    return rows


def number(path, row, key):
    try:
        return float(row[key])
    except (TypeError, ValueError):
        raise BadInput(f"{path}: {key} '{row[key]}' is not a number")


def gait_stability(data, out):
    rows = read_csv(data, ["gait", "sway_mm", "phase", "margin_mm", "margin_no_sway_mm"])
    gaits = OrderedDict()
    for r in rows:
        g = gaits.setdefault(r["gait"], {"sway": number(data, r, "sway_mm"), "p": [], "m": [], "n": []})
        g["p"].append(number(data, r, "phase"))
        g["m"].append(number(data, r, "margin_mm"))
        g["n"].append(number(data, r, "margin_no_sway_mm"))
    cols = 3
    grid = math.ceil(len(gaits) / cols)
    lo = min(min(g["m"] + g["n"]) for g in gaits.values())
    hi = max(max(g["m"] + g["n"]) for g in gaits.values())
    lo, hi = 5 * math.floor(min(lo, 0) / 5), 5 * math.ceil(hi / 5)
    fig, axes = plt.subplots(grid, cols, figsize=(12, 2.9 * grid), sharex=True, sharey=True,
                             squeeze=False)
    for ax, (name, g) in zip(axes.flat, gaits.items()):
        # a sample at phase 1 closes the cycle
        p = g["p"] + [1.0]
        ax.plot(p, g["m"] + g["m"][:1], color="tab:blue", lw=1.8, label="with sway")
        ax.plot(p, g["n"] + g["n"][:1], color="tab:red", lw=1.5, ls="--", label="without sway")
        ax.axhline(0, color="black", lw=0.8)
        ax.set_title(f"{name} (sway a = {g['sway']:.1f} mm)", fontsize=10)
        ax.set_xlim(0, 1)
        ax.set_ylim(lo, hi)
        ax.set_xticks([0, 0.25, 0.5, 0.75, 1.0], ["0", "T/4", "T/2", "3T/4", "T"])
        ax.grid(True, color="0.88")
    for ax in axes.flat[len(gaits):]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel("stability margin (mm)")
    for ax in axes[-1, :]:
        ax.set_xlabel("phase of the cycle (T = cycle period)")
    axes.flat[0].legend(loc="lower left", fontsize=8)
    fig.suptitle("Static stability margin over one gait cycle (negative: the centre of mass "
                 "leaves the support polygon)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)


def calibration_tables(data, out):
    rows = read_csv(data, ["table", "feature_name", "kind", "feature", "distance_m"])
    tables = OrderedDict()
    for r in rows:
        t = tables.setdefault(r["table"], {"feature": r["feature_name"], "sample": [], "fitted": []})
        if r["kind"] not in ("sample", "fitted"):
            raise BadInput(f"{data}: kind '{r['kind']}' is neither sample nor fitted")
        t[r["kind"]].append((number(data, r, "feature"), number(data, r, "distance_m")))
    fig, axes = plt.subplots(1, len(tables), figsize=(4.2 * len(tables), 3.6), squeeze=False)
    for ax, (name, t) in zip(axes[0], tables.items()):
        if t["sample"]:
            x, y = zip(*t["sample"])
            ax.scatter(x, y, s=4, color="tab:blue", alpha=0.45, lw=0,
                       label=f"samples ({len(t['sample'])})")
        if t["fitted"]:
            x, y = zip(*sorted(t["fitted"]))
            ax.plot(x, y, "o-", color="tab:red", ms=3.5, lw=1.6, label="fitted table")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(name)
        ax.set_xlabel(f"{t['feature']} (log)")
        ax.set_ylabel("true horizontal distance (m, log)")
        ax.grid(True, which="both", color="0.9")
        ax.legend(fontsize=8)
    fig.suptitle("Distance tables: the pipeline's feature against the true distance", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)


def calibration_frame(data, out):
    try:
        with open(data) as f:
            spec = json.load(f)
    except OSError as e:
        raise BadInput(f"{data}: cannot be read ({e.strerror})")
    except json.JSONDecodeError as e:
        raise BadInput(f"{data}: not JSON ({e.msg}, line {e.lineno})")
    for key in ("title", "width_px", "height_px", "panels", "classes"):
        if key not in spec:
            raise BadInput(f"{data}: no key '{key}'")
    here = os.path.dirname(os.path.abspath(data))
    panels = spec["panels"]
    w, h = spec["width_px"], spec["height_px"]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.4 * len(panels), 4.5), squeeze=False)
    for ax, p in zip(axes[0], panels):
        path = os.path.join(here, p["image"])
        try:
            img = mpimg.imread(path)
        except (OSError, ValueError, SyntaxError):
            raise BadInput(f"{path}: not a readable PNG")
        # the image spans the camera's pixels whatever its magnification
        ax.imshow(img, extent=(0, w, h, 0), interpolation="nearest")
        ax.set_title(p["title"], fontsize=10)
        ax.set_xlabel("image column (px)")
        ax.set_xticks(range(0, w + 1, 44))
        ax.set_yticks(range(0, h + 1, 36))
    axes[0][0].set_ylabel("image row (px)")
    handles = [mpatches.Patch(facecolor=c["colour"], edgecolor="0.4", label=c["name"])
               for c in spec["classes"]]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=9,
               title="colour classes of the segmentations", title_fontsize=9, frameon=False)
    fig.suptitle(spec["title"], fontsize=11)
    fig.tight_layout(rect=(0, 0.17, 1, 1))
    fig.savefig(out, dpi=DPI)


KINDS = {"gait-stability": gait_stability, "calibration-tables": calibration_tables,
         "calibration-frame": calibration_frame}


def main(argv):
    if len(argv) != 4 or argv[1] not in KINDS:
        print(f"qs_plot.py: usage: qs_plot.py {'|'.join(KINDS)} DATA OUT.png", file=sys.stderr)
        return 2
    try:
        KINDS[argv[1]](argv[2], argv[3])
    except BadInput as e:
        print(f"qs_plot.py: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"qs_plot.py: {argv[3]}: cannot be written ({e.strerror})", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
