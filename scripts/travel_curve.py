#!/usr/bin/python3
"""Apparent mass and Coulomb shares against the wall's travel, over seeds of one case.

    scripts/travel_curve.py RUN.h5 [RUN.h5 ...] [--every 0.005] [--json FILE]

Each run file is one seed of a case whose wall moves (motion.wall = cylinder or floor). For each
sample of the motion stage the travel is the integral of the wall speed since the motion began;
the table gives, at travel steps of --every (in d), the mean and standard error over the seeds of
M_app / M_fill and of the shares of wall and pair contacts at the Coulomb limit, then where each
levels off: the smallest travel from which the mean stays within one standard error (at the end
of the motion) of its final value.
"""
import argparse
import json
import math
import sys

import h5py
import numpy as np

from run_samples import stage_names, stage_samples

QUANTITIES = ("apparent_mass", "coulomb_share_wall", "coulomb_share_pair")


def motion_series(path):
    with h5py.File(path, "r") as f:
        o = f["observables"]
        names = stage_names(f)
        speed = np.abs(o["wall_velocity/value"][()])
        moving_idx = stage_samples(f, "motion", path)
        # The motion begins where the stage before it ended (/parameters/protocol@stage_end_steps),
        # which need not be a sample time; the wall moves at a constant speed through the stage.
        ends = f["parameters/protocol"].attrs["stage_end_steps"]
        motion = names.index("motion")
        step, t = o["stage/step"][()], o["stage/time"][()]
        dt = (t[-1] - t[0]) / (step[-1] - step[0])
        t0 = (ends[motion - 1] if motion > 0 else 0) * dt
        idx = moving_idx
        # (the sample at the stage's very end may record the wall already stopped)
        travel = np.concatenate([[0.0], speed[idx].max() * (t[idx] - t0)])
        before = max(idx[0] - 1, 0)  # the state the motion starts from: the last sample before it
        idx = np.concatenate([[before], idx])
        fill = o["filling_mass/value"][()][idx] if "filling_mass" in o else None
        out = {"travel": travel}
        for q in QUANTITIES:
            v = o[q + "/value"][()][idx].astype(float)
            out[q] = v / fill if q == "apparent_mass" and fill is not None else v
        return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--every", type=float, default=0.005, help="travel step of the table, d")
    ap.add_argument("--json", help="also write the table as JSON")
    a = ap.parse_args(argv)
    series = [motion_series(p) for p in a.runs]
    end = min(s["travel"][-1] for s in series)
    grid = np.arange(math.floor(end / a.every + 1e-6) + 1) * a.every
    table = {}
    for q in QUANTITIES:
        values = np.array([np.interp(grid, s["travel"], s[q]) for s in series])
        mean = values.mean(axis=0)
        se = values.std(axis=0, ddof=1) / math.sqrt(len(series)) if len(series) > 1 else np.zeros_like(mean)
        within = np.abs(mean - mean[-1]) <= max(se[-1], 1e-12)
        # the first grid travel from which every later value stays within the band
        level = next(i for i in range(len(grid)) if within[i:].all())
        # only the last point within the band: still moving at the end, no level found
        table[q] = {"mean": mean.tolist(), "se": se.tolist(),
                    "levels_off_at": float(grid[level]) if level < len(grid) - 1 else None}
    names = {"apparent_mass": "M_app/M_fill", "coulomb_share_wall": "Coulomb wall",
             "coulomb_share_pair": "Coulomb pair"}
    print("%d seeds; travel of the wall in d (mean ± standard error over seeds)\n" % len(series))
    print("| travel (d) | " + " | ".join(names[q] for q in QUANTITIES) + " |")
    print("|---:|" + "---|" * len(QUANTITIES))
    for i, x in enumerate(grid):
        print("| %.4f | " % x + " | ".join("%.4f ± %.4f" % (table[q]["mean"][i], table[q]["se"][i])
                                          for q in QUANTITIES) + " |")
    print()
    for q in QUANTITIES:
        x = table[q]["levels_off_at"]
        print("%s levels off (within one standard error of its final value) from a travel of %.3f d"
              % (names[q], x) if x is not None else
              "%s has not levelled off by the end of the motion (%.3f d)" % (names[q], grid[-1]))
    if a.json:
        json.dump({"runs": a.runs, "travel": grid.tolist(), "quantities": table}, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    sys.exit(main())
