#!/usr/bin/env bash
# Makes silo_seed{1,2}.profile, the LAMMPS `fix ave/chunk` fixtures of compare's --profile
# tests: the benchmark's LAMMPS run (bench/lammps/run_silo.in: N = 20000, R = 10 d, `landry`)
# from each settled packing of data/packings/, walls at rest, 2000 steps, the per-bead
# sigma_zz volume (v_szz, compressive > 0, floor contacts included) summed in slabs of 1 d
# (`norm none`) and averaged over the last 1000 steps. Needs Debian's lammps and python3-h5py.
#   bash tests/data/lammps/make_profiles.sh      (from the repository root; ~1 min per seed)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for seed in 1 2; do
  /usr/bin/python3 "$root/bench/lammps/packing_tool.py" to-data \
    "$root/data/packings/landry_N20000_R10_seed$seed.h5" "$work/seed$seed.data" >/dev/null
  (cd "$work" && lmp -in "$root/bench/lammps/run_silo.in" -var lmpdir "$root/bench/lammps" \
    -var data "seed$seed.data" -var NSTEPS 2000 -var NAVG 1000 -var VW 0.0 -var out "seed$seed" \
    -log none -screen none)
  cp "$work/seed$seed.profile" "$root/tests/data/lammps/silo_seed$seed.profile"
done
