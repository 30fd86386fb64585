#!/usr/bin/python3
"""Apparent mass against the settling threshold, over seeds of one packing.

    scripts/settle_curve.py RUN.h5 [RUN.h5 ...] [--thresholds 1e-2,1e-3,1e-4,1e-5] [--json FILE]

Each run file is one seed of a poured packing (a run with a settle stage). For each threshold,
M_app / M_fill is read at the first sample of the settle stage whose mean kinetic energy per
bead is below it, i.e. where a run with that settle.ke_threshold would have stopped (to within
one output interval). The table gives its mean and standard error over the seeds and the mean
change per seed against the final state of the settle; a threshold is good enough when that
change is below the seeds' scatter (the standard error of M_app / M_fill at the end).
"""
import argparse
import json
import math
import sys

import h5py
import numpy as np

from run_samples import stage_samples


def settle_series(path):
    with h5py.File(path, "r") as f:
        o = f["observables"]
        idx = stage_samples(f, "settle", path)
        ke = o["kinetic_energy_per_bead/value"][()][idx]
        ratio = o["apparent_mass/value"][()][idx] / o["filling_mass/value"][()][idx]
        return ke, ratio


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--thresholds", default="1e-2,1e-3,1e-4,1e-5")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    thresholds = [float(x) for x in a.thresholds.split(",")]
    series = [settle_series(p) for p in a.runs]
    final = np.array([r[-1] for _, r in series])
    se_final = final.std(ddof=1) / math.sqrt(len(final)) if len(final) > 1 else float("nan")
    rows = []
    for th in thresholds:
        at = []
        for ke, r in series:
            below = np.flatnonzero(ke < th)
            at.append(r[below[0]] if below.size else float("nan"))
        at = np.array(at)
        ok = np.isfinite(at)
        change = np.abs(at[ok] - final[ok])
        rows.append({"threshold": th, "seeds": int(ok.sum()), "mean": float(np.mean(at[ok])) if ok.any() else None,
                     "se": float(at[ok].std(ddof=1) / math.sqrt(ok.sum())) if ok.sum() > 1 else None,
                     "mean_abs_change": float(change.mean()) if ok.any() else None,
                     "max_abs_change": float(change.max()) if ok.any() else None})
    print("%d seeds; M_app/M_fill at the end of the settle: %.4f ± %.4f (mean ± standard error)\n"
          % (len(series), final.mean(), se_final))
    print("| settle.ke_threshold (m g d) | seeds reaching it | M_app/M_fill there | mean / largest change against the end of the settle |")
    print("|---:|---:|---|---|")
    for r in rows:
        if r["mean"] is None:
            print("| %g | 0 | | |" % r["threshold"])
            continue
        print("| %g | %d | %.4f ± %.4f | %.4f / %.4f |" % (r["threshold"], r["seeds"], r["mean"],
                                                          r["se"] or 0.0, r["mean_abs_change"], r["max_abs_change"]))
    good = [r["threshold"] for r in rows if r["mean"] is not None and r["seeds"] == len(series)
            and r["max_abs_change"] < se_final]
    print()
    print("largest threshold whose change is below the seeds' scatter (%.4f) for every seed: %s"
          % (se_final, "%g m g d" % max(good) if good else "none of those given"))
    if a.json:
        json.dump({"runs": a.runs, "final_mean": float(final.mean()), "final_se": se_final, "rows": rows},
                  open(a.json, "w"), indent=1)


if __name__ == "__main__":
    sys.exit(main())
