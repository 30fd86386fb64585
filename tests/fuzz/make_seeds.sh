#!/usr/bin/env bash
# Writes the seed corpus of the fuzz targets into tests/fuzz/corpus/ (kept in the repository; run
# once, then scripts/fuzz.sh grows it and scripts/fuzz.sh --merge keeps it minimal):
#   tests/fuzz/make_seeds.sh [DEM]   (DEM: the dem executable, default build/bin/dem)
# Run files and packings are tiny (a few beads: 7 to 170 KB, mostly HDF5's own layout), so that a
# mutation hits the layout, not the bulk.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
dem=$(realpath "${1:-$root/build/bin/dem}")
corpus=$root/tests/fuzz/corpus
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$corpus"/{scenario,range,run_file,packing}

# Scenario: the demos and the embedded default, then texts followed by --set overrides (NUL
# separated, as the target splits them).
for f in "$root"/data/demos/*.toml; do cp "$f" "$corpus/scenario/$(basename "$f" .toml)"; done
"$dem" show >"$corpus/scenario/default_resolved"
printf 'preset = "paper"\n[particles]\ncount = 10\n\0silo.radius=4\0motion.wall=floor\0time.force_dt=true' \
  >"$corpus/scenario/with_sets"
printf '\0particles.count=300\0initial.packing=run.h5\0output.interval=0.5\0seed=7' \
  >"$corpus/scenario/only_sets"

# Ranges and lists, as compare's --mu and --d take them.
i=0
for r in 0.2..1.0 0.2..1.0:0.1 0.2,0.5 0.4 1..2:0.5 '0.25, 0.5 ,1e-1' 3..3; do
  printf '%s' "$r" >"$corpus/range/seed$((i++))"
done

# Run files: a finished run with a moving wall, and the checkpoint of a stopped one. A soft
# contact (k_n = 2000, dt = 1e-3) keeps the runs to a few thousand steps.
tiny=(--set particles.count=6 --set silo.radius=1.5 --set contact.k_n=2000 --set time.dt=1e-3
      --set pour.volume_fraction=0.1 --set settle.max_time=0.3 --set settle.check_interval=0.1
      --set output.interval=0.2 --set output.slab_thickness=2)
cd "$work"
CI=true "$dem" run "${tiny[@]}" --set motion.wall=cylinder --set motion.duration=0.2 \
  --out finished.h5 >/dev/null
CI=true "$dem" run "${tiny[@]}" --set settle.max_time=1 --set output.checkpoint_interval=0.1 \
  --stop-at 0.15 --out stopped.h5 >/dev/null || true
cp finished.h5 "$corpus/run_file/finished.h5"
cp stopped.h5.checkpoint "$corpus/run_file/checkpoint.h5"

# Packings: a run file's final state, and bare H5MD packings (the last frame of
# /particles/grains, as bench/lammps/packing_tool.py writes them), with and without mass and
# velocities.
cp finished.h5 "$corpus/packing/run_file.h5"
# (Debian's python3: h5py is its package.)
/usr/bin/python3 - "$corpus/packing" <<'PY'
import sys, h5py, numpy as np
out = sys.argv[1]
rng = np.random.default_rng(1)
x = np.stack([rng.uniform(-1, 1, 5), rng.uniform(-1, 1, 5), np.arange(5) + 0.5], axis=1)
for name, extra in (("bare.h5", False), ("bare_full.h5", True)):
    with h5py.File(f"{out}/{name}", "w") as f:
        g = f.create_group("particles/grains")
        frames = np.stack([x, x + 0.01]) if extra else x[None]
        g["position/value"] = frames
        g["radius"] = np.full(5, 0.5)
        if extra:
            g["velocity/value"] = np.zeros_like(frames)
            g["angular_velocity/value"] = np.zeros_like(frames)
            g["mass"] = np.ones(5)
PY
du -sh "$corpus"/*
