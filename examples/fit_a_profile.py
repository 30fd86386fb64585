#!/usr/bin/python3
"""Fits Janssen (free screening length l) to a stress profile from a CSV file and plots it.

    PYTHONPATH=build/python python3 examples/fit_a_profile.py examples/janssen_profile.csv --png fit.png

The CSV has a header line with `h` (depth below the free surface, d), `sigma_zz` (m g/d^2) and
optionally `sigma_zz_se` (its standard error); comment lines `# radius = R` and `# rho = RHO`
give the silo radius (d) and the bulk density (m/d^3) unless --radius and --rho do.
"""
import argparse
import sys

import numpy as np

import siloscope


def read_profile(path):
    meta, header, rows = {}, None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                if "=" in line:
                    key, value = line[1:].split("=", 1)
                    meta[key.strip()] = value.strip()
                continue
            if header is None:
                header = [c.strip() for c in line.split(",")]
                continue
            rows.append([float(v) for v in line.split(",")])
    data = np.array(rows)
    columns = {name: data[:, k] for k, name in enumerate(header)}
    for needed in ("h", "sigma_zz"):
        if needed not in columns:
            sys.exit(f"{path}: no '{needed}' column (header: {', '.join(header)})")
    return columns, meta


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("csv")
    parser.add_argument("--radius", type=float, help="silo radius R, d")
    parser.add_argument("--rho", type=float, help="bulk density, m/d^3")
    parser.add_argument("--h-min", type=float, default=2.0, help="fit window: from this depth, d")
    parser.add_argument("--png", help="write the figure here instead of showing it")
    args = parser.parse_args()

    columns, meta = read_profile(args.csv)
    radius = args.radius if args.radius is not None else float(meta["radius"])
    rho = args.rho if args.rho is not None else float(meta["rho"])
    h, sigma = columns["h"], columns["sigma_zz"]
    se = columns.get("sigma_zz_se")

    result = siloscope.fit_model(h, sigma, sigma_se=se, model="janssen", h_min=args.h_min,
                           radius=radius, rho=rho, l=radius / 2)
    l = result["parameters"]["l"]
    print(f"Janssen fit to {args.csv}: l = {l['value']:.4g} +- {l['uncertainty']:.2g} d, "
          f"chi2/dof = {result['chi2_per_dof']:.3g} ({result['weights']} weights), "
          f"RMS relative deviation {100 * result['rms_relative_deviation']:.2g}% over "
          f"{result['points']} points")

    import matplotlib
    if args.png:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fine = np.linspace(0.0, h.max(), 200)
    model = siloscope.janssen(fine, radius=radius, rho=rho, l=l["value"])
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.4),
                                      gridspec_kw={"height_ratios": [3, 1]})
    top.errorbar(h, sigma, yerr=se, fmt="o", ms=3, label="profile (error bars: standard error)")
    top.plot(fine, model, label=f"Janssen, l = {l['value']:.3g} d")
    top.plot(fine, rho * fine, ":", label="hydrostatic, rho g h")
    top.axvline(args.h_min, color="grey", lw=0.5, label=f"fit window from h = {args.h_min:g} d")
    top.set_ylim(0, 1.2 * sigma.max())
    top.set_ylabel("sigma_zz (m g / d^2)")
    top.legend(loc="lower right")
    residual = (result["prediction"] - sigma[h >= args.h_min]) / sigma[h >= args.h_min]
    bottom.plot(result["h"], 100 * residual, "o", ms=3)
    bottom.axhline(0.0, color="grey", lw=0.5)
    bottom.set_xlabel("depth h below the free surface (d)")
    bottom.set_ylabel("(model - data)/data (%)")
    fig.tight_layout()
    if args.png:
        fig.savefig(args.png, dpi=120)
    else:
        plt.show()


if __name__ == "__main__":
    main()
