#!/usr/bin/python3
"""M_app(M_fill) of a batch-filled column over seeds, both ways (docs/physics.md, Protocols).

  batches:  (M_fill, M_app) recorded after each settled batch, /observables/batch_filling
  profile:  the final column's own curve, M_fill(h) = mass above depth h and
            M_app(h) = pi R^2 sigma_zz(h) / g, as `dem analyze` prints it

Prints mean and standard error over the run files (one per seed) of each. The profile curve is
taken from `dem analyze` (one implementation of it, in dem) at the depths all seeds share.

Usage: batch_curve.py [--dem build/bin/dem] RUN.h5 RUN.h5 ...
"""
import argparse
import os
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from seed_stats import mean_se  # noqa: E402


def profile_curve(dem, path):
    out = subprocess.run([dem, "analyze", path], check=True, capture_output=True, text=True).stdout
    curve, inside = {}, False
    for line in out.splitlines():
        if line.startswith("apparent mass read off"):
            inside = True
            continue
        if inside:
            w = line.split()
            if len(w) != 3:
                break
            curve[float(w[0])] = (float(w[1]), float(w[2]))
    return curve


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--dem", default=os.path.join(here, "build", "bin", "dem"))
    args = ap.parse_args()
    fill, app = [], []
    for p in args.runs:
        with h5py.File(p, "r") as f:
            if "observables/batch_filling" not in f:
                sys.exit(f"{p}: no /observables/batch_filling (run with pour.settle_batches = true)")
            fill.append(f["observables/batch_filling/filling_mass"][()])
            app.append(f["observables/batch_filling/apparent_mass"][()])
    if len({len(x) for x in fill}) != 1:
        sys.exit("the runs have different numbers of batches")
    mf, _ = mean_se(fill)
    ma, sa = mean_se(app)
    ratio_m, ratio_se = mean_se([a / f for a, f in zip(app, fill)])
    print(f"batch filling, {len(args.runs)} seeds (mean +- standard error), masses in bead masses m")
    print("  M_fill    M_app            M_app/M_fill")
    for f_, a_, s_, r_, rs_ in zip(mf, ma, sa, ratio_m, ratio_se):
        print(f"  {f_:6.0f}  {a_:7.1f} +- {s_:5.1f}   {r_:.3f} +- {rs_:.3f}")
    curves = [profile_curve(args.dem, p) for p in args.runs]
    depths = sorted(set.intersection(*[set(c) for c in curves]))
    print(f"\nfrom the final profile (dem analyze), depths all {len(args.runs)} seeds share")
    print("  depth/d  M_fill(h)          M_app(h)         M_app/M_fill")
    for h in depths:
        fm, fs = mean_se([[c[h][0]] for c in curves])
        am, as_ = mean_se([[c[h][1]] for c in curves])
        rm, rs = mean_se([[c[h][1] / c[h][0]] for c in curves])
        print(f"  {h:6.1f}  {fm[0]:7.1f} +- {fs[0]:5.1f}  {am[0]:7.1f} +- {as_[0]:5.1f}   {rm[0]:.3f} +- {rs[0]:.3f}")


if __name__ == "__main__":
    main()
