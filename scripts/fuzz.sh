#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/, SILOSCOPE_FUZZ) and runs each for a bounded
# time: scripts/fuzz.sh [SECONDS] [TARGET...] (default 60 s each; targets scenario, range,
# run_file, packing). Each starts from its corpus in tests/fuzz/corpus/TARGET/ and adds what it
# finds there (run with --merge afterwards to keep it minimal: scripts/fuzz.sh --merge). A crash
# does not stop the run (a fork of the target dies, the next goes on); each leaves its input in
# build-fuzz/crashes/TARGET/, and the script then exits 1. Make each a regression test in tests/
# (tests/fuzz/README.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

merge=false
if [ "${1:-}" = --merge ]; then merge=true; shift; fi
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario range run_file packing)
case "$seconds" in ''|*[!0-9]*) echo "usage: $0 [--merge] [SECONDS] [TARGET...]" >&2; exit 2 ;; esac

packages=(clang libclang-rt-14-dev libomp-dev cmake make pkgconf libeigen3-dev libsundials-dev
          libgsl-dev libhdf5-dev libgtest-dev libgmock-dev libcli11-dev libtoml11-dev)
source "$root/scripts/install-missing.sh"
install_missing fuzz "${packages[@]}"

jobs=$(nproc 2>/dev/null || echo 2)
mkdir -p build-fuzz
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILOSCOPE_FUZZ=ON \
  >build-fuzz/configure.log 2>&1 || { cat build-fuzz/configure.log >&2; exit 1; }
cmake --build build-fuzz -j "$jobs" --target "${targets[@]/#/fuzz_}" >build-fuzz/build.log 2>&1 \
  || { grep -E -A5 'error' build-fuzz/build.log | head -80 >&2; echo "fuzz: build failed, see build-fuzz/build.log" >&2; exit 1; }

# Huge allocations asked for by a corrupt file are refused (bad_alloc, a clean error) rather
# than reported; everything else the sanitizers see is a crash.
export ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1
export LSAN_OPTIONS=suppressions=$root/tests/fuzz/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in "${targets[@]}"; do
  corpus=tests/fuzz/corpus/$t
  [ -d "$corpus" ] || { echo "fuzz: no corpus $corpus" >&2; exit 2; }
  if $merge; then
    # Keep only the inputs that add coverage (the corpus stays small in the repository).
    rm -rf "build-fuzz/merged/$t" && mkdir -p "build-fuzz/merged/$t"
    "build-fuzz/bin/fuzz_$t" -merge=1 "build-fuzz/merged/$t" "$corpus" >"build-fuzz/merge-$t.log" 2>&1
    rm -rf "$corpus" && mv "build-fuzz/merged/$t" "$corpus"
    echo "fuzz: $t: corpus merged to $(ls "$corpus" | wc -l) inputs, $(du -sk "$corpus" | cut -f1) KB"
    continue
  fi
  mkdir -p "build-fuzz/crashes/$t"
  dict=(); [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  echo "fuzz: $t for $seconds s (log build-fuzz/fuzz-$t.log)"
  before=$(ls "build-fuzz/crashes/$t" | wc -l)
  "build-fuzz/bin/fuzz_$t" "$corpus" "${dict[@]}" -fork=1 -ignore_crashes=1 \
    -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 \
    -artifact_prefix="build-fuzz/crashes/$t/" >"build-fuzz/fuzz-$t.log" 2>&1 || true
  grep -E '^#[0-9]+' "build-fuzz/fuzz-$t.log" | tail -1
  after=$(ls "build-fuzz/crashes/$t" | wc -l)
  if [ "$after" -gt "$before" ]; then
    status=1
    echo "fuzz: $t: $((after - before)) new crash input(s) in build-fuzz/crashes/$t/ (see build-fuzz/fuzz-$t.log)" >&2
  fi
done
exit $status
