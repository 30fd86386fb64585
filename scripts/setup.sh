#!/usr/bin/env bash
# Siloscope one-step set-up: install the Debian packages that are missing, configure and build
# (Release, binaries in build/bin/), then run the main job (`run`, the default) or the test suite
# (`test`: the suite in build/, then again built with AddressSanitizer and
# UndefinedBehaviorSanitizer in build-sanitize/). `sanitize` runs only the second half.
# Idempotent: with everything installed and built it only re-runs the job.
set -euo pipefail
mode=${1:-run}
case "$mode" in run|test|build|sanitize) ;; *) echo "usage: $0 [run|test|build|sanitize]" >&2; exit 2 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

packages=(
  g++ cmake make pkgconf
  libeigen3-dev libsundials-dev libgsl-dev libhdf5-dev hdf5-tools
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtoml11-dev libxxhash-dev
  gnuplot-nox python3 python3-h5py
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  slurm-wlm munge
  chromium python3-pil
)
source "$root/scripts/install-missing.sh"
install_missing setup "${packages[@]}"

jobs=$(nproc 2>/dev/null || echo 2)
# build_tree DIR CMAKE-ARGS...: configure and build DIR quietly, the logs in DIR.
build_tree() {
  local dir=$1
  shift
  mkdir -p "$dir"
  cmake -S . -B "$dir" "$@" >"$dir/configure.log" 2>&1 \
    || { cat "$dir/configure.log" >&2; exit 1; }
  cmake --build "$dir" -j "$jobs" >"$dir/build.log" 2>&1 \
    || { grep -E -A5 'error' "$dir/build.log" | head -80 >&2; echo "setup: build failed, see $dir/build.log" >&2; exit 1; }
}
# ctest runs one test process per core, each single-threaded: OpenMP teams on top of that would
# oversubscribe the cores, and spinning threads then wait for descheduled ones. Tests that need a
# team size set it themselves.
run_suite() {
  OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE ctest --test-dir "$1" --output-on-failure -j "$jobs" \
    ${2:+--exclude-regex "$2"}
}
# Under the sanitizers a DEM step costs about 40 times its release time, so to keep CI within 30
# minutes on 2 cores the sanitized pass runs the suite's short tests (161 of them, 9 s unsanitized:
# the contact law, collisions, scenarios and validation, the CLI's errors, readers and writers,
# neighbour lists, the continuum, fits, statistics, the case cache with its fake dem, profiles)
# and leaves out the tests that repeat those code paths for minutes: whole settled columns,
# restarts and engine equivalence runs, the sweeps with real dem processes (tiny sweeps, signals,
# faults, Slurm), the bootstrap's known-answer ensembles, the coverage runs; and the Python
# module, which the sanitized build does not make.
sanitize_skip='^(KnownAnswer\.|SlurmExecutor\.|CompareSignals\.|FaultsInASweep\.|Column\.|Coverage\.|python\.|Restart\.|RunFile\.TrajectoryEnds|Engine\.(SameSeed|ResultDoesNot|EqualBeads|ReleasedPair)|ContactList\.|TinySweep\.|BatchFilling\.|CacheWithRealDem\.|Import\.ImportedPackingRuns|ProfileEnsemble\.DepthFiles)'
# The sanitizer suite: every finding (an invalid access, a leak, undefined behaviour) aborts its
# test. Optimised as the release build is (-O2), with line tables only (-g1: the reports' file and
# line, at less compile time than full debug information).
sanitize() {
  build_tree build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILOSCOPE_SANITIZE=ON \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
  echo "setup: the test suite under AddressSanitizer and UndefinedBehaviorSanitizer (build-sanitize/)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 run_suite build-sanitize "$sanitize_skip"
}

if [ "$mode" = sanitize ]; then
  sanitize
  exit 0
fi
build_tree build -DCMAKE_BUILD_TYPE=Release

case "$mode" in
  build) ;;
  run)  exec "$root/scripts/main-job.sh" ;;
  test)
    # compare's Slurm tests run against a one-node cluster on this machine, brought up for the
    # tests and taken down after them, unless one already answers (then it is left as it is).
    # Starting it needs root (or sudo); without it those tests are skipped and say why.
    slurm_local=(env "SILOSCOPE_SLURM_DIR=${SILOSCOPE_SLURM_DIR:-/tmp/siloscope-slurm}")
    if ! squeue --noheader >/dev/null 2>&1; then
      [ "$(id -u)" -eq 0 ] || slurm_local=(sudo -n "${slurm_local[@]}")
      if "${slurm_local[@]}" true 2>/dev/null; then
        export SLURM_CONF=${SILOSCOPE_SLURM_DIR:-/tmp/siloscope-slurm}/slurm.conf
        if "${slurm_local[@]}" bash scripts/slurm-local.sh status >/dev/null 2>&1; then
          slurm_local=()  # up already (another run's): use it, leave it up
        else
          trap '"${slurm_local[@]}" bash scripts/slurm-local.sh stop >/dev/null' EXIT
          "${slurm_local[@]}" bash scripts/slurm-local.sh start
        fi
      else
        echo "setup: cannot start a local Slurm without root; the Slurm tests will be skipped" >&2
      fi
    fi
    run_suite build && sanitize
    ;;
esac
