#!/usr/bin/env bash
# Siloscope vs LAMMPS on silo columns of N beads (d = 1, `landry`), same packing for both codes,
# same skin (0.3) and rebuild rule, three stages of the paper's protocol.
#
#   bench/vs_lammps.sh [--sizes 20000,200000,2000000] [--stage pour,settle,motion]
#                      [--reps K] [--nsteps auto|S] [--threads "1 2"] [--json FILE]
#                      [--packing FILE.h5] [--work DIR] [--no-silo] [--make-packings-only]
#                      [--make-packing SEED] [--seed-packings "A.h5 B.h5 ..."] [--memory-slope]
#
#   --sizes    comma list of N, each a multiple of 20000 (default 20000)
#   --stage    comma list of pour, settle, motion (default motion):
#                motion  k = N/20000 copies of the settled packing (--packing, default the
#                        seed-1 reference) stacked in the R = 10 silo, cylinder sliding up at
#                        0.001 d/tau (k = 1: the reference work itself)
#                settle  the same column with seeded Gaussian velocities (KE 1e-2 m g d per
#                        bead, spin 0), walls at rest
#                pour    a random gas at volume fraction 0.13, 0.505 <= z <= 284.6, at rest,
#                        falling under gravity in a silo of radius R = 0.5 + 9.5 sqrt(N/20000)
#   --nsteps   steps per run: auto (default) = 1e8/N rounded to a multiple of 100, at least 100
#              (20000: 5000, 200000: 500, 2000000: 100), or one multiple of 100 for all sizes
#   --json     also write every record of the table, with the command, date and machine
#   --make-packings-only   build the cached packings (WORK/packings/) and exit
# Per repeat, for each (size, stage), it runs LAMMPS on 1 rank, Siloscope on 1 thread, LAMMPS on
# 2 ranks, Siloscope on 2 threads (--threads), and reports medians over repeats of
#   particle-steps/s = N * steps / stepping time (LAMMPS: its "Loop time"; dem: its loop's rate)
#   stage wall time = that stepping time (s)
#   peak RSS per particle = (sum over ranks of the peak RSS) / N   (GNU time, %M)
#   and (peak RSS - start-up RSS) / N, the start-up RSS being that of the code run with no
#   particles (`dem keys`; `lmp -in /dev/null` on as many ranks): what the particles cost
# with the Siloscope/LAMMPS ratio and the parallel efficiency P(T)/(T P(1)) (of the medians, and
# the median over rounds of each round's own: its runs are minutes apart), as a Markdown
# table; then the physics after the first repeat's 1-rank / 1-thread runs: apparent mass and
# sigma_zz profile (motion; the profile at N <= 20000 only), mean kinetic energy per bead
# (every stage). --seed-packings: the scatter of LAMMPS's motion results at N = 20000 over
# packings of other seeds; --memory-slope: (peak RSS at N - at N/2) / (N/2), 1 thread / 1 rank,
# on the motion column of the first size and its lowest half. --make-packing SEED: make a
# settled 20000-bead packing with LAMMPS (bench/lammps/make_packing.in) and exit.
# Needs: lmp (Debian `lammps`), mpirun (openmpi), /usr/bin/time (`time`), /usr/bin/python3
# with numpy, scipy, h5py.  See bench/README.md.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LDIR="$ROOT/bench/lammps"
PY=/usr/bin/python3
LMP="${LMP:-lmp}"
COMMAND="bench/vs_lammps.sh $*"
REPS=3
NSTEPS=auto
THREADS="1 2"
PACKING="$ROOT/data/packings/landry_N20000_R10_seed1.h5"
WORK="$ROOT/build/vs_lammps"   # build*/ is git-ignored
RUN_SILO=1
MAKE_SEED=""
SEED_PACKINGS=""
MEMORY_SLOPE=0
SIZES=20000
STAGES=motion
JSON=""
PACKINGS_ONLY=0
VW=0.001
BASE_N=20000        # beads of one copy of the settled packing
SETTLE_KE=1e-2      # m g d per bead, the settle stage's initial translational kinetic energy
SEED=1              # of the settle stage's velocities and of the pour's gas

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
    --sizes) SIZES="$2"; shift 2 ;;
    --stage) STAGES="$2"; shift 2 ;;
    --json) JSON="$2"; shift 2 ;;
    --make-packings-only) PACKINGS_ONLY=1; shift ;;
    -h|--help) sed -n '2,38p' "$0"; exit 0 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
SIZES="${SIZES//,/ }"
STAGES="${STAGES//,/ }"
for n in $SIZES; do
  if ! [[ "$n" =~ ^[0-9]+$ ]] || [ "$n" -le 0 ] || [ $((n % BASE_N)) -ne 0 ]; then
    echo "--sizes: $n is not a positive multiple of $BASE_N (the stacked columns are copies of the $BASE_N-bead packing)" >&2; exit 2
  fi
done
for s in $STAGES; do
  case "$s" in pour|settle|motion) ;; *) echo "--stage: '$s' is not pour, settle or motion" >&2; exit 2 ;; esac
done
if [ "$NSTEPS" != auto ] && { ! [[ "$NSTEPS" =~ ^[0-9]+$ ]] || [ "$NSTEPS" -le 0 ] || [ $((NSTEPS % 100)) -ne 0 ]; }; then
  echo "--nsteps must be auto or a positive multiple of 100" >&2; exit 2
fi
if [ -n "$JSON" ] && [ -e "$JSON" ]; then echo "--json: $JSON exists; remove it first" >&2; exit 2; fi

for tool in "$LMP" mpirun /usr/bin/time "$PY"; do
  command -v "$tool" >/dev/null || { echo "missing $tool (apt-get install lammps openmpi-bin time)" >&2; exit 1; }
done
mkdir -p "$WORK"

steps_for() {  # N -> steps per run
  if [ "$NSTEPS" = auto ]; then
    awk -v n="$1" 'BEGIN {s = int(1e8 / n / 100 + 0.5) * 100; print (s < 100 ? 100 : s)}'
  else
    echo "$NSTEPS"
  fi
}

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

# ------------------------------------------------------------------ the packings of each stage
# Cached in $WORK/packings/ (deleted by hand when --packing or packing_tool.py changes); an
# interrupted build leaves only a .tmp file behind.
PDIR="$WORK/packings"
PBASE="$(basename "$PACKING" .h5)"
silo_radius() {  # N stage -> R
  if [ "$2" = pour ]; then awk -v n="$1" -v b="$BASE_N" 'BEGIN {printf "%.10g", 0.5 + 9.5 * sqrt(n / b)}'
  else echo 10; fi
}
packing_h5() {  # N stage -> path
  case "$2" in
    motion) echo "$PDIR/motion_N$1_${PBASE}.h5" ;;
    settle) echo "$PDIR/settle_N$1_${PBASE}_ke${SETTLE_KE}_seed$SEED.h5" ;;
    pour) echo "$PDIR/pour_N$1_R$(silo_radius "$1" pour)_phi0.13_seed$SEED.h5" ;;
  esac
}
make_stage_packing() {  # N stage: makes packing_h5 and its .data if missing
  local n="$1" stage="$2" h5 k t0
  h5="$(packing_h5 "$n" "$stage")"; k=$((n / BASE_N))
  mkdir -p "$PDIR"
  if [ ! -f "$h5" ]; then
    t0=$(date +%s.%N)
    case "$stage" in
      motion) "$PY" "$LDIR/packing_tool.py" stack "$PACKING" "$h5.tmp.h5" --copies "$k" > /dev/null ;;
      settle) "$PY" "$LDIR/packing_tool.py" stack "$PACKING" "$h5.tmp.h5" --copies "$k" \
                  --ke "$SETTLE_KE" --seed "$SEED" > /dev/null ;;
      pour) "$PY" "$LDIR/packing_tool.py" insert "$h5.tmp.h5" --n "$n" --phi 0.13 --seed "$SEED" \
                --silo-radius "$(silo_radius "$n" pour)" > /dev/null ;;
    esac
    mv "$h5.tmp.h5" "$h5"
    echo "made $(basename "$h5") ($(du -h "$h5" | cut -f1), $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s)" >&2
  fi
  if [ ! -f "${h5%.h5}.data" ]; then
    t0=$(date +%s.%N)
    "$PY" "$LDIR/packing_tool.py" to-data "$h5" "${h5%.h5}.data.tmp"
    mv "${h5%.h5}.data.tmp" "${h5%.h5}.data"
    echo "made $(basename "${h5%.h5}.data") ($(du -h "${h5%.h5}.data" | cut -f1), $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s)" >&2
  fi
}
for n in $SIZES; do for stage in $STAGES; do make_stage_packing "$n" "$stage"; done; done
if [ "$MEMORY_SLOPE" = 1 ] || [ -n "$SEED_PACKINGS" ]; then
  for n in $SIZES; do make_stage_packing "$n" motion; break; done
fi
if [ "$PACKINGS_ONLY" = 1 ]; then ls -l "$PDIR"; exit 0; fi

# ------------------------------------------------------------------ one LAMMPS run
# prints: particle_steps_per_s peak_rss_kB(sum over ranks) loop_s process_wall_s ke_per_bead
run_lammps() {  # ranks rundir datafile nsteps R VW final(1: write the final dump)
  local np="$1" d="$2" data="$3" nsteps="$4" R="$5" vw="$6" final="$7"
  mkdir -p "$d"; rm -f "$d"/rss.*
  local t0 t1
  t0=$(date +%s.%N)
  (cd "$d" && mpirun --allow-run-as-root --oversubscribe -np "$np" \
      "$LDIR/rss_wrap.sh" "$d/rss" "$LMP" -in "$LDIR/run_silo.in" -var lmpdir "$LDIR" \
      -var data "$data" -var NSTEPS "$nsteps" -var VW "$vw" -var R "$R" -var FINAL "$final" \
      -var out run -log log.lammps -screen none)
  t1=$(date +%s.%N)
  local n loop rss ke
  n=$(awk '/^RESULT N / {print $3}' "$d/log.lammps")
  loop=$(awk '/^Loop time of/ {t=$4} END {print t}' "$d/log.lammps")
  ke=$(awk '/^RESULT ke_per_bead_final/ {print $3}' "$d/log.lammps")
  rss=$(cat "$d"/rss.* | awk '{s+=$1} END {print s}')
  awk -v n="$n" -v s="$nsteps" -v t="$loop" -v r="$rss" -v w="$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')" \
      -v ke="$ke" 'BEGIN {printf "%.6g %d %.6g %.4g %s\n", n*s/t, r, t, w, ke}'
}

# ------------------------------------------------------------------ one Siloscope run
# Prints "particle_steps_per_s peak_rss_kB loop_s process_wall_s ke_per_bead" on stdout
# (non-zero return: skipped), and leaves in $2/mapp.txt the apparent mass after the run and, for
# motion at N <= 20000, in $2/profile.csv the last sample's sigma_zz(z) (the columns of
# bench/lammps/analyse_run.py that dem measures the same way: z_lo,z_hi,sigma_zz_volume,
# phi_volume). Same packing, steps, skin 0.3 and rebuild rule (any bead moved > skin/2),
# dt = 1e-4, `landry`, mu = mu_w = 0.5 (bench/silo_bench.toml) as LAMMPS.
# motion: one settle step, then nsteps of the cylinder sliding up; settle and pour: nsteps of
# the settle stage with walls at rest (ke_threshold tiny: it must not end early).
# The rate is the stepping loop's own, as LAMMPS's "Loop time" is: not start-up or I/O, not the
# sampling of observables, and not the set-up before the first step (the first neighbour list,
# spatial sort and forces), which LAMMPS does in its run's setup, outside "Loop time".
run_siloscope() {  # threads rundir packing.h5 nsteps stage N R
  local t="$1" d="$2" packing="$3" nsteps="$4" stage="$5" n="$6" R="$7"
  local dem="$ROOT/build/bin/dem" toml="$ROOT/bench/silo_bench.toml"
  [ -x "$dem" ] && [ -f "$toml" ] || return 1
  mkdir -p "$d"
  local duration
  duration=$(awk -v s="$nsteps" 'BEGIN {printf "%.10g", s * 1e-4}')
  local sets=(--set initial.packing="$packing" --set particles.count="$n" --set silo.radius="$R")
  if [ "$stage" = motion ]; then
    sets+=(--set motion.duration="$duration")
  else
    sets+=(--set settle.max_time="$duration" --set settle.ke_threshold=1e-300 --set motion.wall=none)
  fi
  /usr/bin/time -f "%M %e" -o "$d/time.txt" \
      "$dem" run "$toml" --out "$d/tmp.h5" --force --threads "$t" "${sets[@]}" > "$d/out.txt" 2>&1 || return 1
  local rss wall rate steps
  read -r rss wall < "$d/time.txt"
  # dem's stepping rate without its sampling of observables (a full profile set at each stage's
  # start and end, which at 2e6 beads costs seconds); LAMMPS's Loop time keeps its light thermo
  # and one stress/atom per 100 steps. A dem without that line: the whole loop's rate.
  rate=$(sed -n 's/^dem: stepping .*, \([0-9.e+]*\) particle-steps\/s/\1/p' "$d/out.txt" | tail -1)
  [ -n "$rate" ] || rate=$(sed -n 's/.* s wall, \([0-9.e+]*\) particle-steps\/s/\1/p' "$d/out.txt" | tail -1)
  steps=$(sed -n 's/^dem: \([0-9]*\) steps in .*/\1/p' "$d/out.txt" | tail -1)
  local ke
  ke=$("$PY" - "$d/tmp.h5" "$d" "$stage" "$n" <<'EOF'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    o = f["observables"]
    mapp = o["apparent_mass/value"][-1]
    t = o["apparent_mass/time"][-1]
    ke = o["kinetic_energy_per_bead/value"][-1]
    if sys.argv[3] == "motion" and int(sys.argv[4]) <= 20000:
        edges = o["slab_edges"][()]
        s = o["sigma_zz/value"][-1]
        phi = o["volume_fraction/value"][-1]
        np.savetxt(sys.argv[2] + "/profile.csv", np.column_stack([edges[:-1], edges[1:], s, phi]),
                   delimiter=",", header="z_lo,z_hi,sigma_zz_volume,phi_volume", comments="")
open(sys.argv[2] + "/mapp.txt", "w").write("%.6g (floor force / g at t = %.4g tau)\n" % (mapp, t))
print("%.6e" % ke)
EOF
  ) || return 1
  # a run file of 2e6 beads is ~100 MB (+ its sidecars); only the numbers above are kept
  [ "$n" -gt 20000 ] && rm -f "$d"/tmp.*
  awk -v p="$rate" -v r="$rss" -v n="$n" -v s="$steps" -v w="$wall" -v ke="$ke" \
      'BEGIN {printf "%.6g %d %.6g %s %s\n", p, r, n*s/p, w, ke}'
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
rundir() { echo "$WORK/runs/N$1_$2/$3"; }   # N stage name
echo "sizes: $SIZES  stages: $STAGES  steps: $(for n in $SIZES; do printf '%s ' "$(steps_for "$n")"; done) reps=$REPS  threads/ranks: $THREADS"
for rep in $(seq 1 "$REPS"); do
  for n in $SIZES; do
    steps=$(steps_for "$n")
    for stage in $STAGES; do
      h5="$(packing_h5 "$n" "$stage")"; R="$(silo_radius "$n" "$stage")"
      vw=0; [ "$stage" = motion ] && vw="$VW"
      final=0; [ "$stage" = motion ] && final=1   # the dump the physics check reads
      for t in $THREADS; do
        d="$(rundir "$n" "$stage" "lammps_np${t}_rep$rep")"
        r=$(run_lammps "$t" "$d" "${h5%.h5}.data" "$steps" "$R" "$vw" "$final")
        { [ "$rep" -gt 1 ] || [ "$t" != 1 ]; } && [ "$n" -gt 20000 ] && rm -f "$d/run.final.dump"
        echo "run $n $stage $steps lammps $t $r" >> "$RES"; echo "rep $rep  N=$n $stage  LAMMPS    np=$t : $r"
        if [ "$RUN_SILO" = 1 ]; then
          if r=$(run_siloscope "$t" "$(rundir "$n" "$stage" "silo_t${t}_rep$rep")" "$h5" "$steps" "$stage" "$n" "$R"); then
            echo "run $n $stage $steps siloscope $t $r" >> "$RES"; echo "rep $rep  N=$n $stage  Siloscope  T=$t : $r"
          else
            echo "rep $rep  N=$n $stage  Siloscope  T=$t : skipped (no build/bin/dem, or dem failed: see its out.txt)"
          fi
        fi
      done
    done
  done
done

# ------------------------------------------------------------------ table (+ JSON)
LAMMPS_VERSION=$(sed -n '1s/^LAMMPS (\(.*\))$/\1/p' "$(ls "$WORK"/runs/*/lammps_np*_rep1/log.lammps | head -1)")
CPU_MODEL=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
GIT_COMMIT=$(git -C "$ROOT" rev-parse HEAD 2>/dev/null || echo unknown)
[ -n "$(git -C "$ROOT" status --porcelain 2>/dev/null)" ] && GIT_COMMIT="$GIT_COMMIT (with uncommitted changes)"
"$PY" - "$RES" "$JSON" "$COMMAND" "$(nproc)" "$CPU_MODEL" "$GIT_COMMIT" "$LAMMPS_VERSION" "$REPS" <<'EOF'
import sys, json, datetime, statistics as st
res, jpath, command, nproc, cpu, commit, lver, reps = sys.argv[1:9]
runs, startup, order = {}, {}, []
for line in open(res):
    w = line.split()
    if w[0] == "startup":
        startup[(w[1], int(w[2]))] = float(w[3])
        continue
    _, n, stage, steps, code, t, ps, rss, loop, wall, ke = w
    key = (int(n), stage, code, int(t))
    if (int(n), stage) not in order:
        order.append((int(n), stage))
    runs.setdefault(key, dict(steps=int(steps), v=[]))["v"].append(
        (float(ps), float(rss), float(loop), float(wall)))
# The efficiency within each round (its T-thread run over T times its 1-thread run, which ran
# minutes apart at most), then the median over rounds: on a host whose speed drifts between
# rounds this is steadier than the ratio of the two medians.
def paired_ratio(n, stage, t):  # Siloscope over LAMMPS within each round (adjacent runs)
    s_runs, l_runs = runs.get((n, stage, "siloscope", t)), runs.get((n, stage, "lammps", t))
    if not s_runs or not l_runs:
        return None
    return st.median(a[0] / b[0] for a, b in zip(s_runs["v"], l_runs["v"]))
def paired_efficiency(n, stage, code, t):
    one, many = runs.get((n, stage, code, 1)), runs.get((n, stage, code, t))
    if not one or not many:
        return None
    effs = [b[0] / (t * a[0]) for a, b in zip(one["v"], many["v"])]
    return st.median(effs) if effs else None
med = {}
for k, r in runs.items():
    v = r["v"]
    med[k] = dict(steps=r["steps"], ps=st.median(x[0] for x in v), rss=st.median(x[1] for x in v),
                  loop=st.median(x[2] for x in v), wall=st.median(x[3] for x in v), runs=len(v))
threads = sorted({k[3] for k in med})
records = []
def fmt(x, f):
    return "n/a" if x is None else f % x
print("\n| N | stage | code | threads / MPI ranks | steps | particle-steps/s (median) | runs | stage wall time (s) | parallel efficiency | peak RSS / particle (bytes) | (peak - start-up RSS) / particle (bytes) | efficiency, median of rounds |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for n, stage in order:
    for code, name in (("siloscope", "Siloscope"), ("lammps", "LAMMPS")):
        for t in threads:
            m = med.get((n, stage, code, t))
            if m is None:
                print("| %d | %s | %s | %d | | n/a | 0 | | | | | |" % (n, stage, name, t))
                continue
            one = med.get((n, stage, code, 1))
            eff = m["ps"] / (t * one["ps"]) if one else None
            base = startup.get((code, t))
            lam = med.get((n, stage, "lammps", t))
            rec = dict(particles=n, stage=stage, code=name, threads=t, steps=m["steps"],
                       particle_steps_per_s=m["ps"], runs=m["runs"], stage_wall_time_s=m["loop"],
                       process_wall_time_s=m["wall"], peak_rss_bytes_per_particle=m["rss"] * 1024.0 / n,
                       net_rss_bytes_per_particle=None if base is None else (m["rss"] - base) * 1024.0 / n,
                       parallel_efficiency=eff,
                       paired_parallel_efficiency=paired_efficiency(n, stage, code, t),
                       speed_ratio_to_lammps=m["ps"] / lam["ps"] if lam else None,
                       paired_speed_ratio_to_lammps=paired_ratio(n, stage, t) if lam else None,
                       rss_ratio_to_lammps=m["rss"] / lam["rss"] if lam else None)
            records.append(rec)
            print("| %d | %s | %s | %d | %d | %.4g | %d | %.4g | %s | %.0f | %s | %s |" % (
                n, stage, name, t, m["steps"], m["ps"], m["runs"], m["loop"], fmt(eff, "%.2f"),
                rec["peak_rss_bytes_per_particle"], fmt(rec["net_rss_bytes_per_particle"], "%.0f"),
                fmt(rec["paired_parallel_efficiency"], "%.2f")))
    for t in threads:
        s, l = med.get((n, stage, "siloscope", t)), med.get((n, stage, "lammps", t))
        if s and l:
            print("| %d | %s | ratio Siloscope/LAMMPS | %d | | %.3f | | %.3f | | %.3f | | %.3f |" % (
                n, stage, t, s["ps"] / l["ps"], s["loop"] / l["loop"], s["rss"] / l["rss"],
                paired_ratio(n, stage, t)))
        else:
            print("| %d | %s | ratio Siloscope/LAMMPS | %d | | n/a | | | | n/a | | |" % (n, stage, t))
if jpath:
    meta = dict(command=command, date_utc=datetime.datetime.utcnow().strftime("%Y-%m-%dT%H:%M:%SZ"),
                machine=dict(nproc=int(nproc), cpu_model=cpu), git_commit=commit,
                lammps_version=lver, reps=int(reps),
                startup_rss_kB={"%s %d" % k: v for k, v in startup.items()})
    with open(jpath + ".tmp", "w") as fh:
        json.dump(dict(metadata=meta, records=records), fh, indent=1)
    import os
    os.replace(jpath + ".tmp", jpath)
    print("\nwrote %s (%d records)" % (jpath, len(records)))
EOF

# ------------------------------------------------------------------ memory per extra particle
FIRST_N=$(for n in $SIZES; do echo "$n"; break; done)
if [ "$MEMORY_SLOPE" = 1 ]; then
  FULL_H5="$(packing_h5 "$FIRST_N" motion)"
  HALF=$((FIRST_N / 2))
  "$PY" "$LDIR/packing_tool.py" lowest "$FULL_H5" "$WORK/half.h5" --n "$HALF"
  "$PY" "$LDIR/packing_tool.py" to-data "$WORK/half.h5" "$WORK/half.data"
  : > "$WORK/half.txt"
  hsteps=$(steps_for "$FIRST_N")   # the peak does not grow with the steps
  for rep in 1 2; do
    echo "lammps $(run_lammps 1 "$WORK/half_lammps_rep$rep" "$WORK/half.data" "$hsteps" 10 "$VW" 1)" >> "$WORK/half.txt"
    if [ "$RUN_SILO" = 1 ] && r=$(run_siloscope 1 "$WORK/half_silo_rep$rep" "$WORK/half.h5" "$hsteps" motion "$HALF" 10); then
      echo "siloscope $r" >> "$WORK/half.txt"
    fi
  done
  # the N-bead side: the motion runs above at 1 thread, or two runs now
  if ! grep -q "^run $FIRST_N motion .* lammps 1 " "$RES"; then
    for rep in 1 2; do
      echo "run $FIRST_N motion $hsteps lammps 1 $(run_lammps 1 "$WORK/full_lammps_rep$rep" "${FULL_H5%.h5}.data" "$hsteps" 10 "$VW" 1)" >> "$RES"
      if [ "$RUN_SILO" = 1 ] && r=$(run_siloscope 1 "$WORK/full_silo_rep$rep" "$FULL_H5" "$hsteps" motion "$FIRST_N" 10); then
        echo "run $FIRST_N motion $hsteps siloscope 1 $r" >> "$RES"
      fi
    done
  fi
  echo
  echo "Memory per extra particle, 1 thread / 1 rank: (peak RSS at N = $FIRST_N - at N = $HALF) / $((FIRST_N - HALF))"
  "$PY" - "$RES" "$WORK/half.txt" "$FIRST_N" "$HALF" <<'EOF'
import sys, statistics as st
full, half = {}, {}
n, h = int(sys.argv[3]), int(sys.argv[4])
for line in open(sys.argv[1]):
    w = line.split()
    if w[0] == "run" and int(w[1]) == n and w[2] == "motion" and int(w[5]) == 1:
        full.setdefault(w[4], []).append(float(w[7]))
for line in open(sys.argv[2]):
    w = line.split()
    half.setdefault(w[0], []).append(float(w[2]))
for code, name in (("siloscope", "Siloscope"), ("lammps", "LAMMPS")):
    if code in full and code in half:
        a, b = st.median(full[code]), st.median(half[code])
        print("  %-9s peak RSS %.0f KB at N = %d, %.0f KB at N = %d: %.0f bytes per extra particle"
              % (name, a, n, b, h, (a - b) * 1024.0 / (n - h)))
EOF
fi

# ------------------------------------------------------------------ physics after the run
for n in $SIZES; do
  steps=$(steps_for "$n")
  for stage in $STAGES; do
    L="$(rundir "$n" "$stage" lammps_np1_rep1)"; S="$(rundir "$n" "$stage" silo_t1_rep1)"
    [ -f "$L/log.lammps" ] || continue
    echo
    echo "Physics after $steps steps, N = $n, $stage, first repeat, 1 rank / 1 thread:"
    lke=$(awk '/^RESULT ke_per_bead_final/ {print $3}' "$L/log.lammps")
    ske=$(awk '/^run / && $2 == N && $3 == ST && $5 == "siloscope" && $6 == 1 {print $11; exit}' N="$n" ST="$stage" "$RES")
    echo "  mean kinetic energy per bead (m g d): LAMMPS $lke, Siloscope ${ske:-n/a}"
    if [ "$stage" = motion ]; then
      grep '^RESULT apparent_mass' "$L/log.lammps" | sed 's/^RESULT/  LAMMPS   /'
      [ -f "$S/mapp.txt" ] && echo "  Siloscope M_app $(cat "$S/mapp.txt")"
      if [ "$n" -le 20000 ] && [ -f "$L/run.final.dump" ]; then
        "$PY" "$LDIR/analyse_run.py" "$L/run.final.dump" --csv "$L/profile.csv" | sed 's/^/  LAMMPS    /'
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
        else
          echo "  Siloscope: no profile (its run was skipped)"
        fi
      fi
    else
      grep '^RESULT apparent_mass_final' "$L/log.lammps" | sed 's/^RESULT/  LAMMPS   /'
      [ -f "$S/mapp.txt" ] && echo "  Siloscope M_app $(cat "$S/mapp.txt")"
    fi
  done
done
L="$(rundir 20000 motion lammps_np1_rep1)"
if [ -n "$SEED_PACKINGS" ] && [ -f "$L/profile.csv" ]; then
  echo "Scatter between seeds (LAMMPS, 1 rank, N = 20000, motion, same steps and wall speed):"
  csvs=("$L/profile.csv"); k=0
  for p in $SEED_PACKINGS; do
    k=$((k + 1)); sd="$WORK/seed$k"; mkdir -p "$sd"
    "$PY" "$LDIR/packing_tool.py" to-data "$p" "$sd/packing.data"
    run_lammps 1 "$sd" "$sd/packing.data" "$(steps_for 20000)" 10 "$VW" 1 > /dev/null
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
elif [ -n "$SEED_PACKINGS" ]; then
  echo "  (scatter between seeds: needs N = 20000 in --sizes and motion in --stage)"
else
  echo "  (scatter between seeds: pass --seed-packings with packings of other seeds)"
fi
