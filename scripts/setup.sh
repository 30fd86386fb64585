#!/usr/bin/env bash
# Siloscope one-step set-up: install the Debian packages that are missing, configure and build
# (Release, binaries in build/bin/), then run the main job (`run`, the default) or the test suite
# (`test`). Idempotent: with everything installed and built it only re-runs the job.
set -euo pipefail
mode=${1:-run}
case "$mode" in run|test|build) ;; *) echo "usage: $0 [run|test|build]" >&2; exit 2 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

packages=(
  g++ cmake make pkgconf
  libeigen3-dev libsundials-dev libgsl-dev libhdf5-dev hdf5-tools
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtoml11-dev libxxhash-dev
  gnuplot-nox python3 python3-h5py
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  slurm-wlm munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
mkdir -p build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >build/configure.log 2>&1 \
  || { cat build/configure.log >&2; exit 1; }
cmake --build build -j "$jobs" >build/build.log 2>&1 \
  || { grep -E -A5 'error' build/build.log | head -80 >&2; echo "setup: build failed, see build/build.log" >&2; exit 1; }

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
    # ctest runs one test process per core, each single-threaded: OpenMP teams on top of that
    # would oversubscribe the cores, and spinning threads then wait for descheduled ones. Tests
    # that need a team size set it themselves.
    OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE ctest --test-dir build --output-on-failure -j "$jobs"
    ;;
esac
