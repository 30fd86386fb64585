#!/usr/bin/env bash
# How the reduced-scale Fig. 5 results move with the protocol's settings (docs/convergence.md).
#
#   scripts/convergence.sh --cache DIR [--out DIR] [--mu "0.2 0.6"] [--seeds 5] [--jobs 2]
#                          [--variants "dt wall travel settle"] [--bin build/bin]
#
# DIR is the case cache of `compare paper --figure 5 --scale reduced` (its cases must have run:
# they give each seed's shared packing and the case's settings). Every row re-runs those cases
# from the same packing and seed, with dem; the reference is the study's protocol with a wall
# travel of 0.02 d (dt 1e-4, the wall at 0.001 d/tau, the restart settled to 1e-5 m g d or
# 2 tau), and each variant changes one setting of it:
#   dt      time.dt 2e-4 tau instead of 1e-4
#   wall    the wall at 0.01 d/tau instead of 0.001, over the same travel (0.02 d)
#   travel  a wall travel of 0.05 d instead of 0.02 d, at 0.001 d/tau
#   settle  the restart settled to 1e-6 m g d per bead (up to 20 tau) instead of 1e-5 (2 tau)
# and `compare --from` scores each (variant, mu_w) over the seeds, as the study does; the
# reference also with its first 3 seeds only. A cached case with exactly a row's settings is
# used as it is. Runs are kept under OUT (default build/convergence) and a later call runs only
# the missing ones. Prints a Markdown table; OUT/convergence.md and OUT/convergence.json keep it,
# then M_app and the Coulomb shares against the travel (scripts/travel_curve.py).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY=/usr/bin/python3
CACHE=""
OUT="$ROOT/build/convergence"
MU="0.2 0.6"
SEEDS=5
JOBS=2
VARIANTS="dt wall travel settle"
BIN="$ROOT/build/bin"
while [ $# -gt 0 ]; do
  case "$1" in
    --cache) CACHE="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --mu) MU="$2"; shift 2 ;;
    --seeds) SEEDS="$2"; shift 2 ;;
    --jobs) JOBS="$2"; shift 2 ;;
    --variants) VARIANTS="$2"; shift 2 ;;
    --bin) BIN="$2"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "convergence.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$CACHE" ] || { echo "convergence.sh: --cache DIR is required (see --help)" >&2; exit 2; }
[ -x "$BIN/dem" ] && [ -x "$BIN/compare" ] || { echo "convergence.sh: no dem/compare in $BIN (build first, or --bin)" >&2; exit 1; }

REFERENCE="--set motion.duration=20"   # 0.02 d at 0.001 d/tau
variant_sets() {  # variant -> dem --set arguments on top of the case's own settings
  case "$1" in
    reference) echo "$REFERENCE" ;;
    dt) echo "$REFERENCE --set time.dt=0.0002" ;;
    wall) echo "--set motion.velocity=0.01 --set motion.duration=2" ;;
    travel) echo "--set motion.duration=50" ;;
    settle) echo "$REFERENCE --set settle.ke_threshold=1e-6 --set settle.max_time=20" ;;
    *) echo "convergence.sh: unknown variant '$1' (dt, wall, travel, settle)" >&2; return 1 ;;
  esac
}
for v in $VARIANTS; do variant_sets "$v" > /dev/null; done

# The study's cases of (mu_w, seed): their scenario's first line is compare paper's label, and
# the reduced mu_w series has R/d = 2.5 (the paper-scale one, in the same cache, has 5).
case_dirs() {  # mu seed -> the finished cache directories (any travel)
  local f found=0
  for f in $(grep -l "^# fig5 mu_w=$1 d=2 seed=$2\$" "$CACHE"/*/scenario.toml 2>/dev/null |
             xargs -r grep -l '^radius = 2.5$'); do
    [ -f "$(dirname "$f")/run.h5" ] && { dirname "$f"; found=1; }
  done
  [ "$found" = 1 ] || { echo "convergence.sh: no finished reduced Fig. 5 case mu_w=$1 seed=$2 in $CACHE (run compare paper --figure 5 --scale reduced --cache $CACHE)" >&2; return 1; }
}
duration_of() { awk '/^\[motion\]/ {m = 1} m && /^duration/ {print $3; exit}' "$1/scenario.toml"; }
velocity_of() { awk '/^\[motion\]/ {m = 1} m && /^velocity/ {print $3; exit}' "$1/scenario.toml"; }

mkdir -p "$OUT"
JOBLIST="$OUT/jobs.txt"
: > "$JOBLIST"
ALL="reference $VARIANTS"
for mu in $MU; do
  for s in $(seq 1 "$SEEDS"); do
    dirs=$(case_dirs "$mu" "$s")
    base=$(echo "$dirs" | head -1)
    for v in $ALL; do
      d="$OUT/$v/mu$mu/seed$s"
      [ -f "$d/run.h5" ] && continue
      mkdir -p "$d"
      # the study's own case where it has this row's travel at 0.001 d/tau
      for c in $dirs; do
        if { [ "$v" = reference ] && [ "$(duration_of "$c")" = 20.0 ]; } ||
           { [ "$v" = travel ] && [ "$(duration_of "$c")" = 50.0 ]; }; then
          [ "$(velocity_of "$c")" = 0.001 ] && ln -sf "$c/run.h5" "$d/run.h5" && break
        fi
      done
      [ -f "$d/run.h5" ] && continue
      echo "$d|$base/scenario.toml|$(variant_sets "$v")" >> "$JOBLIST"
    done
  done
done
n=$(wc -l < "$JOBLIST")
echo "convergence.sh: $n dem run(s) to do, $JOBS at a time, under $OUT" >&2
# dem writes its run file under a temporary name and renames it when the run is complete, so a
# run.h5 here is a finished run.
tr '\n' '\0' < "$JOBLIST" | xargs -0 -r -P "$JOBS" -I{} bash -c '
  IFS="|" read -r d toml sets <<< "{}"
  if ! CI=true "$0" run "$toml" --out "$d/run.h5" --threads 1 $sets > "$d/dem.log" 2>&1; then
    echo "convergence.sh: dem failed, see $d/dem.log" >&2; exit 1
  fi' "$BIN/dem"

score() {  # label mu runs... -> one JSON row on stdout
  local label="$1" mu="$2"; shift 2
  CI=true "$BIN/compare" --from "$@" --format json --results "$OUT/scores/$label-$mu" --force \
    --no-plots 2>/dev/null | "$PY" -c '
import json, sys
r = json.load(sys.stdin)["rows"][0]
r["variant"] = sys.argv[1]
print(json.dumps(r))' "$label"
}
ROWS="$OUT/rows.jsonl"
: > "$ROWS"
for mu in $MU; do
  runs=(); for s in $(seq 1 "$SEEDS"); do runs+=("$OUT/reference/mu$mu/seed$s/run.h5"); done
  score reference "$mu" "${runs[@]}" >> "$ROWS"
  [ "$SEEDS" -gt 3 ] && score reference-3-seeds "$mu" "${runs[@]:0:3}" >> "$ROWS"
  for v in $VARIANTS; do
    runs=(); for s in $(seq 1 "$SEEDS"); do runs+=("$OUT/$v/mu$mu/seed$s/run.h5"); done
    score "$v" "$mu" "${runs[@]}" >> "$ROWS"
  done
done

"$PY" - "$ROWS" "$OUT" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
what = {"reference": "reference (dt 1e-4, wall 0.001 d/tau for 0.02 d, restart settle 2 tau at 1e-5)",
        "reference-3-seeds": "reference, first 3 seeds only",
        "dt": "dt 2e-4 tau", "wall": "wall 0.01 d/tau, same travel",
        "travel": "travel 0.05 d at 0.001 d/tau", "settle": "restart settled to 1e-6 (max 20 tau)"}
def pm(v, e, k=3): return "%.*f ± %.*f" % (k, v, k, e)
out = ["| variant | mu_w | seeds | verdict | RMS deviation [90%] | l/R | M_app/M_fill | Coulomb wall | Coulomb pair |",
       "|---|---:|---:|---|---|---|---|---|---|"]
for r in rows:
    verdict = r["verdict"] + (" (leans %s)" % r["leaning"] if r["leaning"] else "")
    out.append("| %s | %g | %d | %s | %.1f%% [%.1f, %.1f] | %s | %s | %s | %s |" % (
        what.get(r["variant"], r["variant"]), r["mu_w"], r["seeds"], verdict,
        100 * r["deviation_rms"], 100 * r["deviation_rms_low"], 100 * r["deviation_rms_high"],
        pm(r["l_over_R"], r["l_over_R_err"], 2), pm(r["m_app"] / r["m_fill"], r["m_app_err"] / r["m_fill"]),
        pm(r["wall_coulomb_share"], r["wall_coulomb_share_err"]),
        pm(r["pair_coulomb_share"], r["pair_coulomb_share_err"], 4)))
text = "\n".join(out) + "\n"
print(text, end="")
open(sys.argv[2] + "/convergence.md", "w").write(text)
json.dump(rows, open(sys.argv[2] + "/convergence.json", "w"), indent=1)
EOF

# The wall travel: M_app and the Coulomb shares against the travel at 0.001 d/tau, from the
# longest-travel runs, and where each levels off.
if [[ " $VARIANTS " == *" travel "* ]]; then
  for mu in $MU; do
    runs=(); for s in $(seq 1 "$SEEDS"); do runs+=("$OUT/travel/mu$mu/seed$s/run.h5"); done
    echo
    echo "Travel at mu_w = $mu (variant 'travel'):"
    "$PY" "$ROOT/scripts/travel_curve.py" "${runs[@]}" --every 0.005 --json "$OUT/travel_mu$mu.json" |
      tee "$OUT/travel_mu$mu.md"
  done
fi
