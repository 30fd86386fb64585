#!/usr/bin/python3
"""Packings for the Siloscope <-> LAMMPS benchmark.

Subcommands
  insert     random non-overlapping (sequential) insertion of N beads in a tall cylinder at a
             given volume fraction, zero velocities -> LAMMPS data file (atom_style sphere), or
             an HDF5 packing if the output name ends in .h5
  stack      K copies of an HDF5 packing on top of each other (a taller column, same silo),
             optionally with fresh random velocities and zero spin
  to-data    HDF5 packing (layout below) -> LAMMPS data file (atom_style sphere)
  to-h5      LAMMPS text dump (custom: id x y z vx vy vz omegax omegay omegaz radius, any
             column order, any extra columns) -> HDF5 packing
  stats      print N, height, volume fraction, kinetic energy per bead of an HDF5 packing

HDF5 layout (H5MD-like, gzip-compressed):
  /particles/grains/position/value          float64 [1, N, 3]   (+ step int64 [1], time float64 [1])
  /particles/grains/velocity/value          float64 [1, N, 3]   (+ step, time)
  /particles/grains/angular_velocity/value  float64 [1, N, 3]   (+ step, time)
  /particles/grains/radius                  float64 [N]
  /particles/grains/id                      int64   [N]
  /parameters  (group; attributes silo_radius, preset, and provenance notes)
Units: d = 1, m = 1 (grain density 6/pi), g = 1, tau = sqrt(d/g).
"""
import argparse
import math
import sys

import numpy as np

DENSITY = 6.0 / math.pi   # m = 1 for d = 1


# ------------------------------------------------------------------ HDF5
def write_h5(path, ids, x, v, w, radius, step=0, time=0.0, attrs=None):
    import h5py
    order = np.argsort(ids)
    ids, x, v, w, radius = ids[order], x[order], v[order], w[order], radius[order]
    n = len(ids)
    # gzip 9 takes ~20 s on 2e6 beads for a few per cent; big packings get level 1
    kw = dict(compression="gzip", compression_opts=9 if n <= 200000 else 1, shuffle=True)
    with h5py.File(path, "w") as f:
        g = f.create_group("particles/grains")
        for name, arr in (("position", x), ("velocity", v), ("angular_velocity", w)):
            sub = g.create_group(name)
            sub.create_dataset("value", data=arr.reshape(1, n, 3).astype(np.float64),
                               chunks=(1, n, 3), **kw)
            sub.create_dataset("step", data=np.array([step], dtype=np.int64))
            sub.create_dataset("time", data=np.array([time], dtype=np.float64))
        g.create_dataset("radius", data=radius.astype(np.float64), **kw)
        g.create_dataset("id", data=ids.astype(np.int64), **kw)
        p = f.create_group("parameters")
        for k, val in (attrs or {}).items():
            p.attrs[k] = val


def read_h5(path):
    import h5py
    with h5py.File(path, "r") as f:
        g = f["particles/grains"]
        x = g["position/value"][-1]
        v = g["velocity/value"][-1]
        w = g["angular_velocity/value"][-1]
        radius = g["radius"][:]
        ids = g["id"][:]
        step = int(g["position/step"][-1])
        time = float(g["position/time"][-1])
        attrs = dict(f["parameters"].attrs) if "parameters" in f else {}
    return ids, x, v, w, radius, step, time, attrs


# ------------------------------------------------------------------ LAMMPS data / dump
def write_data(path, ids, x, v, w, radius, silo_radius, zhi, title="Siloscope packing"):
    box = silo_radius + 0.5
    with open(path, "w") as fh:
        fh.write("%s\n\n%d atoms\n1 atom types\n\n" % (title, len(ids)))
        fh.write("%.10g %.10g xlo xhi\n%.10g %.10g ylo yhi\n%.10g %.10g zlo zhi\n\n"
                 % (-box, box, -box, box, 0.0, zhi))
        fh.write("Atoms # sphere\n\n")
        for i in range(len(ids)):
            fh.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n"
                     % (ids[i], 2 * radius[i], DENSITY, x[i, 0], x[i, 1], x[i, 2]))
        fh.write("\nVelocities\n\n")
        for i in range(len(ids)):
            fh.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n"
                     % (ids[i], v[i, 0], v[i, 1], v[i, 2], w[i, 0], w[i, 1], w[i, 2]))


def read_dump(path):
    """Last snapshot of a LAMMPS text dump; returns (step, dict column -> array)."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    s = starts[-1]
    step = int(lines[s + 1])
    n = int(lines[s + 3])
    hdr_i = next(i for i in range(s, len(lines)) if lines[i].startswith("ITEM: ATOMS"))
    cols = lines[hdr_i].split()[2:]
    data = np.loadtxt(lines[hdr_i + 1:hdr_i + 1 + n], ndmin=2)
    return step, {c: data[:, k] for k, c in enumerate(cols)}


# ------------------------------------------------------------------ random insertion
def insert(n, radius, silo_radius, phi, seed, zmin=0.0, clearance=0.0, max_tries=2000):
    """Random sequential addition, non-overlapping, in the cylinder r <= R - a, z in
    [zmin + a, zmin + a + H] with H chosen for volume fraction phi of that region.

    Try i draws three uniforms u (rng.random(), in that order) and places a candidate at
    r = (R - a) sqrt(u0), theta = 2 pi u1, z = zmin + a + H u2; it is kept if it lies at least
    2a + clearance from every bead kept before it. The tries are made in blocks (a k-d tree of
    the beads kept so far, then the overlaps inside the block in order), which gives exactly
    the bead-by-bead result in O(N log N)."""
    from scipy.spatial import cKDTree
    rng = np.random.default_rng(seed)
    rin = silo_radius - radius
    area = math.pi * rin * rin
    height = n * (4.0 / 3.0) * math.pi * radius ** 3 / phi / area
    dmin = 2 * radius + clearance
    dmin2 = dmin * dmin
    reach = dmin * (1.0 + 1e-9)   # the tree finds candidates, the exact test below decides
    kept = []
    k = 0
    tries = 0
    tree = None
    while k < n:
        block = min(max(4096, 2 * (n - k)), 1 << 19)
        block = min(block, max_tries * n - tries)
        if block <= 0:
            raise RuntimeError("insertion failed: phi too high")
        tries += block
        u = rng.random((block, 3))   # the same stream as 3 scalar draws per try
        rr = rin * np.sqrt(u[:, 0])
        th = 2 * math.pi * u[:, 1]
        # math.cos/sin, not numpy's SIMD ones, so that every platform places the same beads
        p = np.column_stack([rr * np.fromiter(map(math.cos, th), float, block),
                             rr * np.fromiter(map(math.sin, th), float, block),
                             zmin + radius + height * u[:, 2]])
        ok = np.ones(block, dtype=bool)
        if tree is not None:
            _, j = tree.query(p, k=1, distance_upper_bound=reach)
            near = j < tree.n
            q = tree.data[j[near]] - p[near]
            ok[np.flatnonzero(near)[(q[:, 0] * q[:, 0] + q[:, 1] * q[:, 1] + q[:, 2] * q[:, 2]) < dmin2]] = False
            # a nearest neighbour just outside dmin hides no closer one: the tree's distance is
            # exact to rounding, and reach exceeds dmin by far more
        s = np.flatnonzero(ok)
        pairs = cKDTree(p[s]).query_pairs(reach, output_type="ndarray")
        if len(pairs):
            q = p[s[pairs[:, 0]]] - p[s[pairs[:, 1]]]
            pairs = pairs[(q[:, 0] * q[:, 0] + q[:, 1] * q[:, 1] + q[:, 2] * q[:, 2]) < dmin2]
        if len(pairs):
            lo, hi = pairs.min(axis=1), pairs.max(axis=1)
            order = np.argsort(hi, kind="stable")
            keep = np.ones(len(s), dtype=bool)
            for a_, b_ in zip(lo[order].tolist(), hi[order].tolist()):
                if keep[a_]:        # a_ < b_: a_'s fate is already settled
                    keep[b_] = False
            s = s[keep]
        s = s[:n - k]
        kept.append(p[s])
        k += len(s)
        pos = np.concatenate(kept)
        tree = cKDTree(pos) if k < n else None
    return pos, height


def stack(ids, x, v, w, radius, copies, gap=0.05):
    """copies of a packing on top of each other: copy j shifted up by j (z_top + a + gap), z_top
    being the highest bead centre (so the copies do not overlap), ids renumbered 1..copies*N."""
    shift = x[:, 2].max() + radius.max() + gap
    n = len(ids)
    order = np.argsort(ids, kind="stable")
    x, v, w, radius = x[order], v[order], w[order], radius[order]
    X = np.concatenate([x + np.array([0.0, 0.0, j * shift]) for j in range(copies)])
    return (np.arange(1, copies * n + 1, dtype=np.int64), X, np.tile(v, (copies, 1)),
            np.tile(w, (copies, 1)), np.tile(radius, copies), shift)


def random_velocities(radius, ke, seed):
    """Gaussian velocities (default_rng(seed).standard_normal((N, 3))), scaled so that the
    translational kinetic energy per bead is exactly ke (m g d)."""
    m = DENSITY * 4.0 / 3.0 * math.pi * radius ** 3
    v = np.random.default_rng(seed).standard_normal((len(radius), 3))
    return v * math.sqrt(ke / np.mean(0.5 * m * np.sum(v * v, axis=1)))


def stats(ids, x, v, w, radius, silo_radius):
    m = DENSITY * 4.0 / 3.0 * math.pi * radius ** 3
    inertia = 0.4 * m * radius ** 2
    ke_t = 0.5 * np.sum(m * np.sum(v * v, axis=1))
    ke_r = 0.5 * np.sum(inertia * np.sum(w * w, axis=1))
    z = x[:, 2]
    # volume fraction of the bulk: slab between z = 5 d and 5 d below the top bead
    top = z.max() + radius.max()
    lo, hi = 5.0, top - 5.0
    sel = (z > lo) & (z < hi)
    phi_bulk = np.sum(4.0 / 3.0 * math.pi * radius[sel] ** 3) / (math.pi * silo_radius ** 2 * (hi - lo))
    phi_mean = np.sum(4.0 / 3.0 * math.pi * radius ** 3) / (math.pi * silo_radius ** 2 * top)
    return dict(N=len(ids), z_top=top, z_mean=z.mean(), phi_bulk=phi_bulk, phi_mean=phi_mean,
                ke_trans_per_bead=ke_t / len(ids), ke_rot_per_bead=ke_r / len(ids),
                ke_per_bead=(ke_t + ke_r) / len(ids), vmax=np.sqrt(np.sum(v * v, axis=1)).max())


# ------------------------------------------------------------------ CLI
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sp = ap.add_subparsers(dest="cmd", required=True)
    a = sp.add_parser("insert")
    a.add_argument("out")
    a.add_argument("--n", type=int, default=20000)
    a.add_argument("--silo-radius", type=float, default=10.0)
    a.add_argument("--diameter", type=float, default=1.0)
    a.add_argument("--phi", type=float, default=0.13)
    a.add_argument("--seed", type=int, default=1)
    a.add_argument("--preset", default="landry", help="/parameters attribute of an .h5 output")
    s = sp.add_parser("stack", help="copies of a packing on top of each other")
    s.add_argument("h5")
    s.add_argument("out")
    s.add_argument("--copies", type=int, required=True)
    s.add_argument("--ke", type=float, default=None,
                   help="replace velocities by Gaussian ones with this translational KE per bead (m g d), spin 0")
    s.add_argument("--seed", type=int, default=1, help="seed of --ke's velocities (numpy default_rng)")
    b = sp.add_parser("to-data")
    b.add_argument("h5")
    b.add_argument("out")
    b.add_argument("--zhi", type=float, default=None, help="box top (default: top bead + 1 d; run_silo.in shrink-wraps the top)")
    c = sp.add_parser("to-h5")
    c.add_argument("dump")
    c.add_argument("out")
    c.add_argument("--silo-radius", type=float, default=10.0)
    c.add_argument("--preset", default="landry")
    c.add_argument("--dt", type=float, default=1e-4)
    c.add_argument("--attr", action="append", default=[], metavar="KEY=VALUE",
                   help="extra /parameters attribute (string)")
    d = sp.add_parser("stats")
    d.add_argument("h5")
    e = sp.add_parser("lowest", help="the n lowest beads of a packing (a shorter column, same silo)")
    e.add_argument("h5")
    e.add_argument("out")
    e.add_argument("--n", type=int, required=True)
    args = ap.parse_args(argv)

    if args.cmd == "insert":
        a = 0.5 * args.diameter
        pos, height = insert(args.n, a, args.silo_radius, args.phi, args.seed)
        ids = np.arange(1, args.n + 1)
        z0 = np.zeros((args.n, 3))
        title = "random insertion N=%d phi=%g seed=%d" % (args.n, args.phi, args.seed)
        if args.out.endswith(".h5"):
            write_h5(args.out, ids, pos, z0, z0, np.full(args.n, a),
                     attrs={"silo_radius": float(args.silo_radius), "preset": args.preset,
                            "made_by": "packing_tool.py insert --n %d --silo-radius %.17g --phi %g --seed %d"
                            % (args.n, args.silo_radius, args.phi, args.seed)})
        else:
            write_data(args.out, ids, pos, z0, z0, np.full(args.n, a), args.silo_radius,
                       zhi=pos[:, 2].max() + 2 * args.diameter, title=title)
        print("inserted %d beads, region height %.3f (z %.3f .. %.3f)"
              % (args.n, height, pos[:, 2].min(), pos[:, 2].max()))
    elif args.cmd == "to-data":
        ids, x, v, w, radius, step, time, attrs = read_h5(args.h5)
        R = float(attrs.get("silo_radius", 10.0))
        zhi = args.zhi if args.zhi is not None else x[:, 2].max() + radius.max() + 1.0
        write_data(args.out, ids, x, v, w, radius, R, zhi,
                   title="from %s (step %d time %g)" % (args.h5, step, time))
    elif args.cmd == "to-h5":
        step, col = read_dump(args.dump)
        ids = col["id"].astype(np.int64)
        x = np.stack([col["x"], col["y"], col["z"]], axis=1)
        v = np.stack([col["vx"], col["vy"], col["vz"]], axis=1)
        w = np.stack([col["omegax"], col["omegay"], col["omegaz"]], axis=1)
        radius = col["radius"] if "radius" in col else np.full(len(ids), 0.5)
        attrs = {"silo_radius": float(args.silo_radius), "preset": args.preset}
        for kv in args.attr:
            k, _, val = kv.partition("=")
            attrs[k] = val
        write_h5(args.out, ids, x, v, w, radius, step=step, time=step * args.dt, attrs=attrs)
        s = stats(ids, x, v, w, radius, args.silo_radius)
        print(" ".join("%s=%.6g" % kv for kv in s.items()))
    elif args.cmd == "stack":
        if args.copies < 1:
            raise SystemExit("stack: --copies must be at least 1")
        if args.copies == 1 and args.ke is None:
            import shutil
            shutil.copyfile(args.h5, args.out)   # the packing itself, byte for byte
            return 0
        ids, x, v, w, radius, step, time, attrs = read_h5(args.h5)
        ids, x, v, w, radius, shift = stack(ids, x, v, w, radius, args.copies)
        how = "packing_tool.py stack --copies %d from %s (shift %.17g d)" % (
            args.copies, args.h5.rsplit("/", 1)[-1], shift)
        if args.ke is not None:
            v = random_velocities(radius, args.ke, args.seed)
            w = np.zeros_like(w)
            how += "; Gaussian velocities, translational KE %g m g d per bead, seed %d, spin 0" % (
                args.ke, args.seed)
        attrs["made_by"] = how
        write_h5(args.out, ids, x, v, w, radius, step=0, time=0.0, attrs=attrs)
        print("stacked %d copies: N = %d, z_top %.4f" % (args.copies, len(ids), x[:, 2].max()))
    elif args.cmd == "lowest":
        ids, x, v, w, radius, step, time, attrs = read_h5(args.h5)
        if not 0 < args.n <= len(ids):
            raise SystemExit("lowest: --n must be in 1..%d" % len(ids))
        keep = np.sort(np.argsort(x[:, 2], kind="stable")[:args.n])
        attrs["made_by"] = "packing_tool.py lowest --n %d from %s" % (args.n, args.h5)
        write_h5(args.out, np.arange(1, args.n + 1, dtype=np.int64), x[keep], v[keep], w[keep], radius[keep],
                 step=step, time=time, attrs=attrs)
    elif args.cmd == "stats":
        ids, x, v, w, radius, step, time, attrs = read_h5(args.h5)
        s = stats(ids, x, v, w, radius, float(attrs.get("silo_radius", 10.0)))
        print("step=%d time=%g" % (step, time))
        for k, val in s.items():
            print("%-18s %.6g" % (k, val))
        for k, val in attrs.items():
            print("attr %-13s %s" % (k, val))
    return 0


if __name__ == "__main__":
    sys.exit(main())
