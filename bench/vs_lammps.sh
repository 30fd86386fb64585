#!/usr/bin/env bash
# Siloscope vs LAMMPS on the reference work (N = 20000, d = 1, R = 10, `landry`,
# cylinder sliding up at 0.001 d/tau), same settled packing, same skin and rebuild rule.
#
#   bench/vs_lammps.sh [--reps K] [--nsteps S] [--threads "1 2"] [--packing FILE.h5]
#                      [--work DIR] [--no-silo] [--make-packing SEED]
#                      [--seed-packings "A.h5 B.h5 ..."] [--memory-slope]
#
# For each repeat it runs, alternately, LAMMPS with 1 and 2 MPI ranks and Siloscope with 1 and
# 2 threads, and reports the medians of
#   particle-steps/s = N * steps / loop time   (LAMMPS: its "Loop time", i.e. the run only)
#   peak RSS per particle = (sum over ranks of the peak RSS) / N   (GNU time, %M)
#   and (peak RSS - start-up RSS) / N, the start-up RSS being that of the code run with no
#   particles (`dem keys`; `lmp -in /dev/null` on as many ranks): what the particles cost
# with the Siloscope/LAMMPS ratio and the parallel efficiency P(T)/(T P(1)), as a Markdown
# table; then the physics after the run (apparent mass, sigma_zz profile) of both codes, and,
# with --seed-packings, the scatter of LAMMPS's results over packings of other seeds (one
# 1-rank run each) to judge the Siloscope-LAMMPS difference against; with --memory-slope, the
# memory one more particle costs: (peak RSS at N - peak RSS at N/2) / (N/2), 1 thread / 1 rank,
# N/2 being the lowest half of the packing (medians of 2 runs at N/2, of the runs above at N).
# Needs: lmp (Debian `lammps`), mpirun (openmpi), /usr/bin/time (`time`), /usr/bin/python3
# with numpy + h5py.  See bench/README.md.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LDIR="$ROOT/bench/lammps"
PY=/usr/bin/python3
LMP="${LMP:-lmp}"
REPS=3
NSTEPS=15000   # ~45-55 s per LAMMPS run on one idle rank
THREADS="1 2"
PACKING="$ROOT/data/packings/landry_N20000_R10_seed1.h5"
WORK="$ROOT/build/vs_lammps"   # build*/ is git-ignored
RUN_SILO=1
MAKE_SEED=""
SEED_PACKINGS=""
MEMORY_SLOPE=0
VW=0.001

while [ $# -gt 0 ]; do
  case "$1" in
    --reps) REPS="$2"; shift 2 ;;
    --nsteps) NSTEPS="$2"; shift 2 ;;
    --threads) THREADS="$2"; shift 2 ;;
    --packing) PACKING="$2"; shift 2 ;;
    --work) WORK="$2"; shift 2 ;;
    --no-silo) RUN_SILO=0; shift ;;
    --make-packing) MAKE_SEED="$2"; shift 2 ;;
    --seed-packings) SEED_PACKINGS="$2"; shift 2 ;;
    --memory-slope) MEMORY_SLOPE=1; shift ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
if [ $((NSTEPS % 100)) -ne 0 ]; then echo "--nsteps must be a multiple of 100" >&2; exit 2; fi

for tool in "$LMP" mpirun /usr/bin/time "$PY"; do
  command -v "$tool" >/dev/null || { echo "missing $tool (apt-get install lammps openmpi-bin time)" >&2; exit 1; }
done
mkdir -p "$WORK"

# ------------------------------------------------------------------ the reference packing
# Made once with LAMMPS (bench/lammps/make_packing.in, ~25 min on one idle core) and kept.
make_packing() {  # seed -> data/packings/landry_N20000_R10_seed<seed>.h5
  local seed="$1" d="$WORK/packing_seed$1"
  mkdir -p "$d"
  "$PY" "$LDIR/packing_tool.py" insert "$d/init.data" --n 20000 --phi 0.13 --seed "$seed"
  # three invocations (stage 1 | 2-3 | 4-5), each ~10-15 min on an idle core
  (cd "$d" && "$LMP" -in "$LDIR/make_packing.in" -var lmpdir "$LDIR" -var init init.data \
      -var out settled -var STOP 1 -log make1.log -screen none &&
   "$LMP" -in "$LDIR/make_packing.in" -var lmpdir "$LDIR" -var RESUME 1 -var STOP 3 \
      -var out settled -log make23.log -screen none &&
   "$LMP" -in "$LDIR/make_packing.in" -var lmpdir "$LDIR" -var RESUME 2 \
      -var out settled -log make45.log -screen none)
  "$PY" "$LDIR/packing_tool.py" to-h5 "$d/settled.dump" \
      "$ROOT/data/packings/landry_N20000_R10_seed$seed.h5" --silo-radius 10 --preset landry \
      --attr "seed=$seed" --attr "made_by=bench/lammps/make_packing.in (see bench/README.md)"
}
if [ -n "$MAKE_SEED" ]; then make_packing "$MAKE_SEED"; exit 0; fi
[ -f "$PACKING" ] || { echo "no packing $PACKING (make it with --make-packing 1)" >&2; exit 1; }
DATA="$WORK/packing.data"
"$PY" "$LDIR/packing_tool.py" to-data "$PACKING" "$DATA"
NATOMS=$(awk '/ atoms$/ {print $1; exit}' "$DATA")

# ------------------------------------------------------------------ one LAMMPS run
# prints: particle_steps_per_s peak_rss_kB(sum over ranks)
run_lammps() {  # ranks rundir [datafile]
  local np="$1" d="$2" data="${3:-$DATA}"
  mkdir -p "$d"; rm -f "$d"/rss.*
  (cd "$d" && mpirun --allow-run-as-root --oversubscribe -np "$np" \
      "$LDIR/rss_wrap.sh" "$d/rss" "$LMP" -in "$LDIR/run_silo.in" -var lmpdir "$LDIR" \
      -var data "$data" -var NSTEPS "$NSTEPS" -var VW "$VW" -var out run -log log.lammps \
      -screen none)
  local loop rss
  loop=$(awk '/^Loop time of/ {t=$4} END {print t}' "$d/log.lammps")
  rss=$(cat "$d"/rss.* | awk '{s+=$1} END {print s}')
  awk -v n="$NATOMS" -v s="$NSTEPS" -v t="$loop" -v r="$rss" 'BEGIN {printf "%.6g %d\n", n*s/t, r}'
}

# ------------------------------------------------------------------ one Siloscope run
# Prints "particle_steps_per_s peak_rss_kB" on stdout (non-zero return: skipped), and leaves in
# $2/profile.csv the last sample's sigma_zz(z) (the columns of bench/lammps/analyse_run.py that
# dem measures the same way: z_lo,z_hi,sigma_zz_volume,phi_volume) and in $2/mapp.txt the
# apparent mass after the run. Same packing ($PACKING), NSTEPS, VW, skin 0.3 and rebuild rule
# (any bead moved > skin/2), dt = 1e-4, `landry`, mu = mu_w = 0.5 (bench/silo_bench.toml).
# The rate is the stepping loop's own (not start-up/IO), as LAMMPS's "Loop time" is.
run_siloscope() {  # threads rundir [packing.h5]
  local t="$1" d="$2" packing="${3:-$PACKING}"
  local dem="$ROOT/build/bin/dem" toml="$ROOT/bench/silo_bench.toml"
  [ -x "$dem" ] && [ -f "$toml" ] || return 1
  mkdir -p "$d"
  # The packing and NSTEPS steps of wall motion; dem prints its stepping loop's own rate
  # ("... particle-steps/s"), which excludes reading the packing and writing the run file.
  local duration
  duration=$(awk -v s="$NSTEPS" 'BEGIN {printf "%.10g", s * 1e-4}')
  /usr/bin/time -f "%M %e" -o "$d/time.txt" \
      "$dem" run "$toml" --out "$d/tmp.h5" --force --threads "$t" \
      --set initial.packing="$packing" --set motion.duration="$duration" > "$d/out.txt" 2>&1 || return 1
  local rss wall rate
  read -r rss wall < "$d/time.txt"
  rate=$(sed -n 's/.* s wall, \([0-9.e+]*\) particle-steps\/s/\1/p' "$d/out.txt" | tail -1)
  "$PY" - "$d/tmp.h5" "$d" <<'EOF' || return 1
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    o = f["observables"]
    edges = o["slab_edges"][()]
    s = o["sigma_zz/value"][-1]
    phi = o["volume_fraction/value"][-1]
    mapp = o["apparent_mass/value"][-1]
    t = o["apparent_mass/time"][-1]
np.savetxt(sys.argv[2] + "/profile.csv", np.column_stack([edges[:-1], edges[1:], s, phi]),
           delimiter=",", header="z_lo,z_hi,sigma_zz_volume,phi_volume", comments="")
open(sys.argv[2] + "/mapp.txt", "w").write("%.6g (floor force / g at t = %.4g tau)\n" % (mapp, t))
EOF
  awk -v p="$rate" -v r="$rss" 'BEGIN {printf "%.6g %d\n", p, r}'
}

# ------------------------------------------------------------------ the runs, alternating
RES="$WORK/results.txt"
: > "$RES"
# Start-up RSS of each code with no particles (libraries, MPI, runtime): the peak minus this,
# per particle, is the memory the particles cost (the total per particle falls with N).
for t in $THREADS; do
  mkdir -p "$WORK/startup"; rm -f "$WORK/startup"/lmp.*
  (cd "$WORK/startup" && mpirun --allow-run-as-root --oversubscribe -np "$t" \
      "$LDIR/rss_wrap.sh" "$WORK/startup/lmp" "$LMP" -in /dev/null -log none -screen none)
  echo "startup lammps $t $(cat "$WORK/startup"/lmp.* | awk '{s+=$1} END {print s}')" >> "$RES"
  if [ "$RUN_SILO" = 1 ] && [ -x "$ROOT/build/bin/dem" ]; then
    /usr/bin/time -f "%M" -o "$WORK/startup/dem" "$ROOT/build/bin/dem" keys > /dev/null
    echo "startup siloscope $t $(cat "$WORK/startup/dem")" >> "$RES"
  fi
done
echo "packing $PACKING  N=$NATOMS  NSTEPS=$NSTEPS  reps=$REPS  threads/ranks: $THREADS"
for rep in $(seq 1 "$REPS"); do
  for t in $THREADS; do
    r=$(run_lammps "$t" "$WORK/lammps_np${t}_rep$rep")
    echo "lammps $t $r" >> "$RES"; echo "rep $rep  LAMMPS    np=$t : $r"
    if [ "$RUN_SILO" = 1 ]; then
      if r=$(run_siloscope "$t" "$WORK/silo_t${t}_rep$rep"); then
        echo "siloscope $t $r" >> "$RES"; echo "rep $rep  Siloscope  T=$t : $r"
      else
        echo "rep $rep  Siloscope  T=$t : skipped (no build/bin/dem or bench/silo_bench.toml)"
      fi
    fi
  done
done

# ------------------------------------------------------------------ table
"$PY" - "$RES" "$NATOMS" <<'EOF'
import sys, statistics as st
res, n = sys.argv[1], int(sys.argv[2])
runs, startup = {}, {}
for line in open(res):
    w = line.split()
    if w[0] == "startup":
        startup[(w[1], int(w[2]))] = float(w[3])
        continue
    code, t, ps, rss = w
    runs.setdefault((code, int(t)), []).append((float(ps), float(rss)))
med = {k: (st.median(p for p, _ in v), st.median(r for _, r in v), len(v)) for k, v in runs.items()}
threads = sorted({t for _, t in med})
print("\n| code | threads / MPI ranks | particle-steps/s (median) | runs | parallel efficiency | peak RSS / particle (bytes) | (peak - start-up RSS) / particle (bytes) |")
print("|---|---|---|---|---|---|---|")
for code, name in (("siloscope", "Siloscope"), ("lammps", "LAMMPS")):
    for t in threads:
        if (code, t) not in med:
            print("| %s | %d | n/a | 0 | n/a | n/a | n/a |" % (name, t)); continue
        ps, rss, k = med[(code, t)]
        eff = ps / (t * med[(code, 1)][0]) if (code, 1) in med else float("nan")
        base = startup.get((code, t), float("nan"))
        print("| %s | %d | %.4g | %d | %.2f | %.0f | %.0f |" % (name, t, ps, k, eff, rss * 1024.0 / n,
                                                            (rss - base) * 1024.0 / n))
for t in threads:
    if ("siloscope", t) in med and ("lammps", t) in med:
        print("| ratio Siloscope/LAMMPS | %d | %.3f | | | %.3f | |" % (
            t, med[("siloscope", t)][0] / med[("lammps", t)][0],
            med[("siloscope", t)][1] / med[("lammps", t)][1]))
    else:
        print("| ratio Siloscope/LAMMPS | %d | n/a | | | n/a | |" % t)
EOF

# ------------------------------------------------------------------ memory per extra particle
if [ "$MEMORY_SLOPE" = 1 ]; then
  HALF=$((NATOMS / 2))
  "$PY" "$LDIR/packing_tool.py" lowest "$PACKING" "$WORK/half.h5" --n "$HALF"
  "$PY" "$LDIR/packing_tool.py" to-data "$WORK/half.h5" "$WORK/half.data"
  : > "$WORK/half.txt"
  FULL_STEPS="$NSTEPS"; NSTEPS=1000   # the peak does not grow with the steps (run_silo.in needs >= 1000)
  for rep in 1 2; do
    echo "lammps $(run_lammps 1 "$WORK/half_lammps_rep$rep" "$WORK/half.data")" >> "$WORK/half.txt"
    if [ "$RUN_SILO" = 1 ] && r=$(run_siloscope 1 "$WORK/half_silo_rep$rep" "$WORK/half.h5"); then
      echo "siloscope $r" >> "$WORK/half.txt"
    fi
  done
  NSTEPS="$FULL_STEPS"
  echo
  echo "Memory per extra particle, 1 thread / 1 rank: (peak RSS at N = $NATOMS - at N = $HALF) / $((NATOMS - HALF))"
  "$PY" - "$RES" "$WORK/half.txt" "$NATOMS" "$HALF" <<'EOF'
import sys, statistics as st
full, half = {}, {}
for line in open(sys.argv[1]):
    w = line.split()
    if w[0] != "startup" and int(w[1]) == 1: full.setdefault(w[0], []).append(float(w[3]))
for line in open(sys.argv[2]):
    w = line.split()
    half.setdefault(w[0], []).append(float(w[2]))
n, h = int(sys.argv[3]), int(sys.argv[4])
for code, name in (("siloscope", "Siloscope"), ("lammps", "LAMMPS")):
    if code in full and code in half:
        a, b = st.median(full[code]), st.median(half[code])
        print("  %-9s peak RSS %.0f KB at N = %d, %.0f KB at N = %d: %.0f bytes per extra particle"
              % (name, a, n, b, h, (a - b) * 1024.0 / (n - h)))
EOF
fi

# ------------------------------------------------------------------ physics after the run
echo
echo "Physics after $NSTEPS steps (wall at $VW d/tau), first repeat, 1 rank / 1 thread:"
L="$WORK/lammps_np1_rep1"
"$PY" "$LDIR/analyse_run.py" "$L/run.final.dump" --csv "$L/profile.csv" | sed 's/^/  LAMMPS    /'
grep '^RESULT apparent_mass' "$L/log.lammps" | sed 's/^RESULT/  LAMMPS   /'
S="$WORK/silo_t1_rep1"
if [ -f "$S/profile.csv" ]; then
  "$PY" - "$L/profile.csv" "$S/profile.csv" <<'EOF'
import sys, numpy as np
a = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
b = np.genfromtxt(sys.argv[2], delimiter=",", names=True)
k = min(len(a), len(b))
d = b["sigma_zz_volume"][:k] - a["sigma_zz_volume"][:k]
print("  sigma_zz(z) Siloscope - LAMMPS over %d slabs: max |diff| %.4g, rms %.4g (LAMMPS max %.4g)"
      % (k, np.abs(d).max(), np.sqrt((d * d).mean()), a["sigma_zz_volume"].max()))
EOF
  [ -f "$S/mapp.txt" ] && echo "  Siloscope M_app $(cat "$S/mapp.txt")"
else
  echo "  Siloscope: no profile (its run was skipped)"
fi
if [ -n "$SEED_PACKINGS" ]; then
  echo "Scatter between seeds (LAMMPS, 1 rank, same NSTEPS and wall speed):"
  csvs=("$L/profile.csv"); k=0
  for p in $SEED_PACKINGS; do
    k=$((k + 1)); sd="$WORK/seed$k"; mkdir -p "$sd"
    "$PY" "$LDIR/packing_tool.py" to-data "$p" "$sd/packing.data"
    run_lammps 1 "$sd" "$sd/packing.data" > /dev/null
    "$PY" "$LDIR/analyse_run.py" "$sd/run.final.dump" --csv "$sd/profile.csv" | sed "s|^|  $(basename "$p") |"
    csvs+=("$sd/profile.csv")
  done
  "$PY" - "${csvs[@]}" <<'EOF'
import sys, numpy as np
P = [np.genfromtxt(f, delimiter=",", names=True)["sigma_zz_volume"] for f in sys.argv[1:]]
k = min(len(p) for p in P) - 2          # leave out the sparse top slabs
A = np.array([p[:k] for p in P])
sd = A.std(axis=0, ddof=1)
print("  sigma_zz(z) scatter over %d packings: slab s.d. median %.4g, max %.4g" % (len(P), np.median(sd), sd.max()))
EOF
else
  echo "  (scatter between seeds: pass --seed-packings with packings of other seeds)"
fi
