#!/usr/bin/env bash
# The paper's measurement series on compare's default small silo (R = 3 d, landry preset), 5 seeds
# (SEEDS=3 for a quicker pass):
#   1. mu_w series after wall motion (shared packing per seed, the paper's protocol), with the
#      time series of M_app and the Coulomb shares through the motion (scripts/motion_series.py)
#   2. mu_w series before wall motion (each case poured with its own mu_w), and at the end of the
#      wall motion (no relaxation: the Coulomb shares while the wall still slides)
#   3. bead-size series at fixed R = 3 (R/d = 10 .. 3), similarity units, mu_w = 0.5, after motion,
#      and the same before motion (from the shared packings: no extra runs)
#   4. batch filling M_app(M_fill), 50 beads per batch, seeds 1..3, with `dem analyze`
# Everything lands in OUT (default results/series); cases are cached in OUT/cases, so a re-run
# only computes what is missing. Usage: scripts/paper-series.sh [OUT] [--only mu|d|batch]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${SILOSCOPE_BIN:-$here/build/bin}
out=${1:-results/series}
only=${3:-all}
[[ ${2:-} == --only ]] || only=all
mkdir -p "$out"
cache=$out/cases
seeds=${SEEDS:-5}  # the paper uses 5 packings per case
log() { printf '\n## %s (%s)\n' "$1" "$(date -u +%H:%M:%S)"; }

if [[ $only == all || $only == mu ]]; then
  log "mu_w series after wall motion"
  "$bin/compare" --mu 0.2..1.0 --seeds $seeds --results "$out/mu_after" --cache "$cache"
  log "mu_w series before wall motion"
  "$bin/compare" --mu 0.2..1.0 --seeds $seeds --before-motion --results "$out/mu_before" --cache "$cache"
  /usr/bin/python3 "$here/scripts/motion_series.py" "$out/mu_after" | tee "$out/mu_after/motion_series.txt"
  log "mu_w series at the end of the wall motion (before the stop)"
  "$bin/compare" --mu 0.2..1.0 --seeds $seeds --dem-set motion.relax_time=0 --results "$out/mu_motion" \
    --cache "$cache"
fi

if [[ $only == all || $only == d ]]; then
  # R = 3 at d = 1; d = 0.3 .. 1 gives R/d = 10, 7.5, 5, 4, 3. 400 beads at d = 1 fill about 13 d,
  # more than four radii: the column saturates at every size.
  dlist=0.3,0.4,0.6,0.75,1
  log "bead-size series after wall motion"
  "$bin/compare" --mu 0.5 --d $dlist --radius 3 --count 400 --seeds $seeds \
    --results "$out/d_after" --cache "$cache"
  log "bead-size series before wall motion"
  "$bin/compare" --mu 0.5 --d $dlist --radius 3 --count 400 --seeds $seeds --before-motion \
    --results "$out/d_before" --cache "$cache"
fi

if [[ $only == all || $only == batch ]]; then
  log "batch filling, 50 beads per batch"
  mkdir -p "$out/batch"
  for seed in $(seq 1 $seeds); do
    f=$out/batch/seed$seed.h5
    while (( $(jobs -rp | wc -l) >= $(nproc) )); do wait -n; done
    [[ -f $f ]] || "$bin/dem" run "$here/data/series/batch_filling.toml" --set seed=$seed \
      --threads 1 -o "$f" > "$out/batch/seed$seed.log" 2>&1 &
  done
  wait
  for seed in $(seq 1 $seeds); do
    "$bin/dem" analyze "$out/batch/seed$seed.h5" > "$out/batch/seed$seed.analyze.txt"
  done
  # Over the seeds: the batch-filling curve and the final profile's M_app(M_fill), mean +- error.
  "$bin/dem" analyze "$out"/batch/seed*.h5 | tee "$out/batch/curve.txt"
fi
