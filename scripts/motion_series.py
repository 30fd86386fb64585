#!/usr/bin/python3
"""Time series through the wall motion of a compare sweep (docs/physics.md, Protocols).

For every point of a compare results directory (its summary.h5 names the run files of the seeds),
prints, sample by sample from the last sample before the wall starts (t = 0) through the motion
and the relaxation after the stop: M_app/M_fill (the floor stress over the weight per area) and
the shares of cylinder and particle-particle contacts at the Coulomb limit, as mean and standard
error over the seeds. Samples are matched by their order after the motion starts.

Usage: motion_series.py RESULTS_DIR [--mu 0.6]
"""
import argparse
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from seed_stats import mean_se  # noqa: E402

STAGES = {1: "settle", 2: "motion", 3: "relax"}


def run_series(path):
    with h5py.File(path, "r") as f:
        o = f["observables"]
        stage = o["stage/value"][()].astype(int)
        t = o["stage/time"][()]
        ratio = o["apparent_mass/value"][()] / o["filling_mass/value"][()]
        wall = o["coulomb_share_wall/value"][()]
        pair = o["coulomb_share_pair/value"][()]
    moving = np.flatnonzero(stage == 2)
    if moving.size == 0:
        sys.exit(f"{path}: no motion stage")
    start = moving[0] - 1  # the last sample before the wall moves
    keep = slice(start, None)
    return t[keep] - t[start], stage[keep], ratio[keep], wall[keep], pair[keep]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--mu", type=float, help="only this mu_w")
    args = ap.parse_args()
    with h5py.File(f"{args.results}/summary.h5", "r") as s:
        points = [(s["points"][k].attrs["mu_w"], s["points"][k].attrs["d"],
                   [x.decode() if isinstance(x, bytes) else x for x in s["points"][k].attrs["sources"]])
                  for k in sorted(s["points"])]
    for mu, d, sources in points:
        if args.mu is not None and abs(mu - args.mu) > 1e-9:
            continue
        runs = [run_series(p) for p in sources]
        n = min(len(r[0]) for r in runs)
        t = np.mean([r[0][:n] for r in runs], axis=0)
        cols = [mean_se([r[k][:n] for r in runs]) for k in (2, 3, 4)]
        print(f"mu_w = {mu:g}, d = {d:g}: {len(runs)} seeds, t from the last sample before the wall moves")
        print("   t/tau  stage    M_app/M_fill      Coulomb wall      Coulomb pair")
        for i in range(n):
            print(f"  {t[i]:6.2f}  {STAGES.get(runs[0][1][i], '?'):7s}"
                  + "".join(f"  {m[i]:.3f} +- {e[i]:.3f}" for m, e in cols))
        print()


if __name__ == "__main__":
    main()
