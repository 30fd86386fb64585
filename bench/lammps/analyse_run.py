#!/usr/bin/python3
"""Apparent mass and sigma_zz(z) from the final dump of bench/lammps/run_silo.in.

The dump holds per bead: position, v_szz (its zz stress times volume, compressive > 0:
-S_zz of compute stress/atom plus the floor-contact term), and the floor's force on it.
  apparent mass  M_app = sum of the floor's vertical force / g        (g = 1)
  sigma_zz(z)    slabs of thickness DZ from z = 0, divided by the slab volume pi R^2 DZ;
                 'volume' shares each bead's stress among the slabs by the fraction of its
                 volume inside each (docs/physics.md's estimator), 'centre' puts it all in the
                 slab of its centre (what LAMMPS's chunk/atom bin/1d does)
Writes a CSV (z_lo,z_hi,sigma_zz_volume,sigma_zz_centre,phi_volume,n_centres) and prints
one summary line.

Usage: analyse_run.py run.final.dump [--csv out.csv] [--R 10] [--dz 1]
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from packing_tool import read_dump  # noqa: E402


def sphere_cdf(u):
    """Fraction of a unit sphere's volume below height u (in radii, clipped to [-1, 1])."""
    u = np.clip(u, -1.0, 1.0)
    return (2.0 + 3.0 * u - u ** 3) / 4.0


def profile(z, a, value, R, dz, zmax):
    nb = int(math.ceil(zmax / dz))
    edges = np.arange(nb + 1) * dz
    vol = math.pi * R * R * dz
    frac = sphere_cdf((edges[None, 1:] - z[:, None]) / a[:, None]) - \
        sphere_cdf((edges[None, :-1] - z[:, None]) / a[:, None])
    s_vol = (value[:, None] * frac).sum(axis=0) / vol
    k = np.clip((z // dz).astype(int), 0, nb - 1)
    s_cen = np.bincount(k, weights=value, minlength=nb) / vol
    phi = ((4.0 / 3.0 * math.pi * a ** 3)[:, None] * frac).sum(axis=0) / vol
    ncen = np.bincount(k, minlength=nb)
    return edges, s_vol, s_cen, phi, ncen


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump")
    ap.add_argument("--csv")
    ap.add_argument("--R", type=float, default=10.0)
    ap.add_argument("--dz", type=float, default=1.0)
    args = ap.parse_args()
    step, c = read_dump(args.dump)
    z = c["z"]
    a = c["radius"]
    mapp = c["f_floor[4]"].sum()
    edges, s_vol, s_cen, phi, ncen = profile(z, a, c["v_szz"], args.R, args.dz, (z + a).max())
    top = (z + a).max()
    if args.csv:
        with open(args.csv, "w") as fh:
            fh.write("z_lo,z_hi,sigma_zz_volume,sigma_zz_centre,phi_volume,n_centres\n")
            for k in range(len(s_vol)):
                fh.write("%.6g,%.6g,%.8g,%.8g,%.6g,%d\n"
                         % (edges[k], edges[k + 1], s_vol[k], s_cen[k], phi[k], ncen[k]))
    # check: the zz stress summed over the column = sum of (weight * height) terms; the total
    # integral of sigma_zz dV equals sum_i m g z_i-ish only for a wall-free column, so just print
    print("step=%d N=%d M_app=%.6g M_fill=%d M_app/M_fill=%.4f top=%.3f sigma_zz(z=1..2)=%.4g "
          "sigma_zz_max=%.4g" % (step, len(z), mapp, len(z), mapp / len(z), top, s_vol[1], s_vol.max()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
