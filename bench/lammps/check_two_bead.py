#!/usr/bin/python3
"""Check that LAMMPS, given Siloscope's coefficients after the conversion below, applies
the force law of docs/physics.md.

Three contacts are set up in bench/lammps/two_bead.in at a prescribed overlap and relative
normal + tangential (+ rolling) velocity: bead-bead, bead-floor (zplane) and bead-cylinder
(zcylinder, wall sliding along z).  LAMMPS runs with no integrator, so positions and velocities
stay fixed and after K steps the tangential spring is K*dt*v_t (or Coulomb-capped).  The
script evaluates docs/physics.md's formula by hand (plain numpy, independent of LAMMPS's source)
and compares force and torque on every bead.

Conversion (LAMMPS multiplies by sqrt(delta*R_eff), Siloscope by sqrt(delta/d)):
    c = sqrt(delta/d) / sqrt(delta*R_eff) = 1/sqrt(d*R_eff), applied to k_n, k_t, gamma_n, gamma_t
    pair      R_eff = a_i a_j/(a_i+a_j) = d/4           -> c = 2/d           (2 for d = 1)
    zplane    R_eff = a                                 -> c = sqrt(2)/d     (1.41421)
    zcylinder R_eff = a*(2R)/(2R - a)  (LAMMPS uses rwall = -2R for the inside of the cylinder)
                                                        -> c = sqrt((2R-a)/(2R a d))  (1.39642 for R=10, d=1)
mu and mu_w are not converted.  Exit status 0 iff every case agrees to REL_TOL.

Usage: bench/lammps/check_two_bead.py [--lmp lmp] [--keep DIR] [--cyl-reff {lammps,bead,true}]
  --cyl-reff bead/true deliberately uses a wrong cylinder conversion (R_eff = a, or the
  geometric a R/(R-a)) to show that the test can tell them apart.
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REL_TOL = 1e-9

PRESETS = {
    # k_n, k_t, gamma_n, gamma_t, mu, mu_w, dt  (docs/physics.md table; mu_w = mu = 0.5 for the bench)
    "landry": dict(kn=2e5, kt=2.0 / 7.0 * 2e5, gn=50.0, gt=0.0, mu=0.5, muw=0.5, dt=1e-4),
    "paper": dict(kn=4e5, kt=2.0 / 7.0 * 4e5, gn=100.0, gt=100.0, mu=0.5, muw=0.5, dt=1e-4),
}

D = 1.0                      # bead diameter
A = 0.5 * D                  # bead radius
RHO = 6.0 / math.pi          # grain density so that m = 1 for d = 1
MASS = RHO * math.pi / 6.0 * D ** 3
RCYL = 10.0                  # silo radius
VWALL = 1e-3                 # axial cylinder speed (shear z VWALL)


def conversion(d, a, rcyl, cyl_reff="lammps"):
    reff_pair = a * a / (a + a)
    reff_floor = a
    if cyl_reff == "lammps":
        reff_cyl = a * (2 * rcyl) / (2 * rcyl - a)
    elif cyl_reff == "bead":
        reff_cyl = a
    else:  # geometric concave contact 1/R_eff = 1/a - 1/R
        reff_cyl = a * rcyl / (rcyl - a)
    f = lambda reff: 1.0 / math.sqrt(d * reff)
    return f(reff_pair), f(reff_floor), f(reff_cyl)


# ---------------------------------------------------------------- geometry of the test
def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


DELTA_P, DELTA_F, DELTA_C = 0.01, 0.005, 0.008
N_PAIR = unit([0.6, -0.3, 0.74])              # from bead 2 to bead 1
X1 = np.array([0.0, 0.0, 20.0])
X2 = X1 - (D - DELTA_P) * N_PAIR
X3 = np.array([3.0, 2.0, A - DELTA_F])         # on the floor z = 0
PHI = math.radians(30.0)
RHO4 = RCYL - A + DELTA_C                      # distance of bead 4 from the axis
X4 = np.array([RHO4 * math.cos(PHI), RHO4 * math.sin(PHI), 30.0])
V = {1: [0.31, -0.22, -0.15], 2: [-0.12, 0.07, 0.21], 3: [0.17, -0.09, -0.25],
     4: [0.23, -0.11, -0.04]}
W = {1: [0.9, -0.4, 0.3], 2: [-0.5, 0.8, -0.2], 3: [0.6, 0.35, -0.7], 4: [-0.3, 0.45, 0.8]}
X = {1: X1, 2: X2, 3: X3, 4: X4}


def write_data(path):
    with open(path, "w") as fh:
        fh.write("Siloscope two-bead test (bench/lammps/check_two_bead.py)\n\n4 atoms\n1 atom types\n\n")
        fh.write("-10.5 10.5 xlo xhi\n-10.5 10.5 ylo yhi\n-1.0 40.0 zlo zhi\n\nAtoms # sphere\n\n")
        for i in range(1, 5):
            fh.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n" % ((i, D, RHO) + tuple(X[i])))
        fh.write("\nVelocities\n\n")
        for i in range(1, 5):
            fh.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % ((i,) + tuple(V[i]) + tuple(W[i])))


# ---------------------------------------------------------------- docs/physics.md, by hand
def silo_contact(n, delta, vrel_centres, w_sum_term, meff, kn, kt, gn, gt, mu, dt, nsteps):
    """Force on bead i from docs/physics.md after nsteps history increments (fixed geometry).
    vrel_centres = v_i - v_j (or - v_wall); w_sum_term = a_i w_i + a_j w_j (a_i w_i for walls)."""
    vij = vrel_centres - np.cross(w_sum_term, n)
    vn = np.dot(vij, n) * n
    vt = vij - vn
    h = math.sqrt(delta / D)
    fn = h * (kn * delta * n - meff * gn * vn)
    ds = np.zeros(3)
    ft = np.zeros(3)
    # setup (LAMMPS "run" set-up or "run 0") has no history increment; then nsteps steps
    for _ in range(max(nsteps, 0) + 1):
        ft = h * (-kt * ds - meff * gt * vt)
        cap = mu * np.linalg.norm(fn)
        if np.linalg.norm(ft) > cap:
            ft = ft * cap / np.linalg.norm(ft)
            ds = -ft / (h * kt)           # spring alone gives the capped force
        ds = ds - np.dot(ds, n) * n + vt * dt   # next step: project into tangent plane, accumulate
    return fn, ft


def expected(p, nsteps):
    F = {i: np.zeros(3) for i in X}
    T = {i: np.zeros(3) for i in X}
    kw = dict(kn=p["kn"], kt=p["kt"], gn=p["gn"], gt=p["gt"], dt=p["dt"], nsteps=nsteps)
    # pair 1-2
    r12 = X[1] - X[2]
    n = r12 / np.linalg.norm(r12)
    delta = D - np.linalg.norm(r12)
    fn, ft = silo_contact(n, delta, np.subtract(V[1], V[2]), A * np.add(W[1], W[2]),
                          MASS * MASS / (2 * MASS), mu=p["mu"], **kw)
    F[1] += fn + ft
    F[2] -= fn + ft
    T[1] += np.cross(-A * n, ft)
    T[2] += np.cross(A * n, -ft)   # contact point seen from bead 2 is +a n; force on 2 is -ft
    # floor z = 0 under bead 3
    n = np.array([0.0, 0.0, 1.0])
    delta = A - X[3][2]
    fn, ft = silo_contact(n, delta, np.asarray(V[3]), A * np.asarray(W[3]), MASS, mu=p["muw"], **kw)
    F[3] += fn + ft
    T[3] += np.cross(-A * n, ft)
    # cylinder (inside of radius RCYL) next to bead 4, wall moving +z at VWALL
    rho = math.hypot(X[4][0], X[4][1])
    n = -np.array([X[4][0], X[4][1], 0.0]) / rho    # from the wall towards the bead centre
    delta = A - (RCYL - rho)
    fn, ft = silo_contact(n, delta, np.asarray(V[4]) - np.array([0, 0, VWALL]), A * np.asarray(W[4]),
                          MASS, mu=p["muw"], **kw)
    F[4] += fn + ft
    T[4] += np.cross(-A * n, ft)
    return F, T


# ---------------------------------------------------------------- LAMMPS side
def run_lammps(lmp, p, nsteps, workdir, cyl_reff):
    cp, cf, cc = conversion(D, A, RCYL, cyl_reff)
    data = os.path.join(workdir, "two_bead.data")
    out = os.path.join(workdir, "two_bead_%d.dump" % nsteps)
    write_data(data)
    damp = 1 if p["gt"] > 0 else 0
    var = dict(data=data, out=out, dt=p["dt"], nsteps=nsteps,
               kn=cp * p["kn"], kt=cp * p["kt"], gn=cp * p["gn"], gt=cp * p["gt"], dampt=damp, mu=p["mu"],
               knf=cf * p["kn"], ktf=cf * p["kt"], gnf=cf * p["gn"], gtf=cf * p["gt"], dampf=damp,
               muw=p["muw"], knc=cc * p["kn"], ktc=cc * p["kt"], gnc=cc * p["gn"], gtc=cc * p["gt"],
               dampc=damp, R=RCYL, vw=VWALL)
    cmd = [lmp, "-in", os.path.join(HERE, "two_bead.in"), "-log", os.path.join(workdir, "log.lammps"),
           "-screen", "none"]
    for k, v in var.items():
        cmd += ["-var", k, "%.17g" % v if isinstance(v, float) else str(v)]
    subprocess.run(cmd, check=True, cwd=workdir)
    F, T = {}, {}
    with open(out) as fh:
        lines = fh.readlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    for l in lines[start:]:
        c = l.split()
        i = int(c[0])
        F[i] = np.array([float(x) for x in c[10:13]])
        T[i] = np.array([float(x) for x in c[13:16]])
    return F, T


def check_contact_file(lmp, workdir):
    """The coefficients that contact_landry.in (used by the benchmark) hands to LAMMPS must be
    the `landry` preset times the factors verified here."""
    inp = os.path.join(workdir, "coeffs.in")
    with open(inp, "w") as fh:
        fh.write("variable lmpdir string %s\ninclude ${lmpdir}/contact_landry.in\n" % HERE)
        for v in ("knp", "ktp", "gnp", "knf", "ktf", "gnf", "knc", "ktc", "gnc", "mu", "muw", "dt"):
            fh.write('print "COEF %s $(v_%s:%%.17g)"\n' % (v, v))
    out = subprocess.run([lmp, "-in", inp, "-log", "none", "-echo", "none"], check=True,
                         capture_output=True, text=True, cwd=workdir).stdout
    got = {l.split()[1]: float(l.split()[2]) for l in out.splitlines() if l.startswith("COEF ")}
    p = PRESETS["landry"]
    cp, cf, cc = conversion(D, A, RCYL)
    want = dict(knp=cp * p["kn"], ktp=cp * p["kt"], gnp=cp * p["gn"], knf=cf * p["kn"],
                ktf=cf * p["kt"], gnf=cf * p["gn"], knc=cc * p["kn"], ktc=cc * p["kt"],
                gnc=cc * p["gn"], mu=p["mu"], muw=p["muw"], dt=p["dt"])
    bad = [k for k in want if abs(got[k] - want[k]) > 1e-12 * abs(want[k])]
    print("contact_landry.in: %s" % ("coefficients as verified" if not bad else "MISMATCH in %s" % bad))
    return not bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lmp", default=os.environ.get("LMP", "lmp"))
    ap.add_argument("--keep", help="keep LAMMPS files in this directory")
    ap.add_argument("--cyl-reff", choices=["lammps", "bead", "true"], default="lammps")
    args = ap.parse_args()
    workdir = args.keep or tempfile.mkdtemp(prefix="two_bead_")
    os.makedirs(workdir, exist_ok=True)
    cp, cf, cc = conversion(D, A, RCYL, args.cyl_reff)
    print("conversion factors (k_n, k_t, gamma_n, gamma_t): pair %.6f  zplane %.6f  zcylinder %.6f"
          % (cp, cf, cc))
    file_ok = args.cyl_reff != "lammps" or check_contact_file(args.lmp, workdir)
    npass, nfail = (1, 0) if file_ok else (0, 1)
    names = {1: "pair  bead 1", 2: "pair  bead 2", 3: "floor bead 3", 4: "cyl.  bead 4"}
    worst = 0.0
    for pname, p in PRESETS.items():
        for nsteps in (0, 50, 3000):
            Fl, Tl = run_lammps(args.lmp, p, nsteps, workdir, args.cyl_reff)
            Fe, Te = expected(p, nsteps)
            print("\npreset %s, %d steps of tangential history%s" % (
                pname, nsteps, "  (Coulomb-capped)" if nsteps == 3000 else ""))
            print("  %-13s %-44s %-44s %s" % ("contact", "F LAMMPS", "F docs/physics.md", "rel.err F / T"))
            for i in sorted(Fe):
                ef = np.linalg.norm(Fl[i] - Fe[i]) / max(np.linalg.norm(Fe[i]), 1e-300)
                et = np.linalg.norm(Tl[i] - Te[i]) / max(np.linalg.norm(Te[i]), 1e-12)
                if np.linalg.norm(Te[i]) < 1e-12:
                    et = np.linalg.norm(Tl[i] - Te[i])
                ok = ef < REL_TOL and et < REL_TOL
                worst = max(worst, ef, et)
                npass += ok
                nfail += not ok
                print("  %-13s [%13.6e %13.6e %13.6e] [%13.6e %13.6e %13.6e] %.1e / %.1e %s" % (
                    names[i], *Fl[i], *Fe[i], ef, et, "ok" if ok else "MISMATCH"))
    print("\nworst relative error %.2e (tolerance %.0e)" % (worst, REL_TOL))
    print("%d passed, %d failed" % (npass, nfail))
    return 0 if nfail == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
