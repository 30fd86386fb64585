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
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtoml11-dev
  gnuplot-nox python3 python3-h5py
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
  OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE ctest --test-dir "$1" --output-on-failure -j "$jobs"
}
# The sanitizer suite: every finding (an invalid access, a leak, undefined behaviour) aborts its
# test. RelWithDebInfo: optimised as the release build is, with the lines in the reports.
sanitize() {
  build_tree build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILOSCOPE_SANITIZE=ON
  echo "setup: the test suite under AddressSanitizer and UndefinedBehaviorSanitizer (build-sanitize/)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 run_suite build-sanitize
}

if [ "$mode" = sanitize ]; then
  sanitize
  exit 0
fi
build_tree build -DCMAKE_BUILD_TYPE=Release

case "$mode" in
  build) ;;
  run)  exec "$root/scripts/main-job.sh" ;;
  test) run_suite build && sanitize ;;
esac
