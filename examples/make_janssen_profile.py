#!/usr/bin/python3
"""Writes janssen_profile.csv: a Janssen profile (R = 10 d, rho = 1.15 m/d^3, l = 6 d) in slabs of
1 d, with 2% seeded Gaussian noise and its standard error, as a known answer for fit_a_profile.py."""
import numpy as np

rng = np.random.default_rng(20261217)
radius, rho, l = 10.0, 1.15, 6.0
h = np.arange(0.5, 40.0, 1.0)
sigma = rho * l * (1.0 - np.exp(-h / l))
se = 0.02 * sigma
noisy = sigma + rng.normal(0.0, 1.0, h.size) * se
with open("janssen_profile.csv", "w") as f:
    f.write(f"# radius = {radius}\n# rho = {rho}\n# made by make_janssen_profile.py: Janssen with l = {l} d, 2% noise\n")
    f.write("h,sigma_zz,sigma_zz_se\n")
    for row in zip(h, noisy, se):
        f.write("%.6g,%.6g,%.6g\n" % row)
