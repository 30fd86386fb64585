#!/usr/bin/env bash
# The dem binary's behaviour at its edges: exit codes, one-line errors, output files under a
# full disk and bad output paths. Usage: dem_cli_test.sh DEM CASE (one ctest per CASE).
set -u
dem=$1
case_name=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 2

# 20 beads, a coarse step: the whole run takes well under a second.
cat > tiny.toml <<'TOML'
[particles]
count = 20
[silo]
radius = 2.0
[time]
dt = 1e-3
force_dt = true
[settle]
max_time = 0.2
TOML

fail() { echo "FAIL: $*"; exit 1; }

# Runs dem with the remaining arguments; sets rc, and out/err to its stdout and stderr.
run_dem() {
  "$dem" "$@" > stdout.txt 2> stderr.txt
  rc=$?
  out=$(cat stdout.txt)
  err=$(cat stderr.txt)
}

# An error: exit 1 and exactly one line on stderr, "dem: error: ..." containing $1.
expect_error() {
  [ "$rc" -eq 1 ] || fail "exit $rc, expected 1 (stderr: $err)"
  [ "$(wc -l < stderr.txt)" -eq 1 ] || fail "stderr is not one line: $err"
  [[ $err == "dem: error: "* ]] || fail "stderr does not start with 'dem: error: ': $err"
  [[ $err == *"$1"* ]] || fail "stderr does not mention '$1': $err"
}

no_part_files() {
  local left
  left=$(find . -name '*.part*')
  [ -z "$left" ] || fail "part files left behind: $left"
}

case $case_name in
FullDiskWriteExitsOneAndKeepsTheEarlierFile)
  run_dem run tiny.toml --out run.h5 --threads 1
  [ "$rc" -eq 0 ] || fail "first run: exit $rc: $err"
  cp run.h5 earlier.h5
  # 50 KB per file: the run file (~170 KB) cannot be written. Once with SIGXFSZ at its default,
  # once ignored (as under a Python parent): the write fails with EFBIG either way.
  for mode in default ignored; do
    (
      [ $mode = ignored ] && trap '' XFSZ
      ulimit -f 50
      # Under the sanitizers: HDF5 cannot free a file whose close failed, and dem keeps it from
      # closing that file again at exit (H5dont_atexit, which is what stops its double free), so
      # the failed write's HDF5 structures stay allocated until the process ends a moment later.
      export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
      "$dem" run tiny.toml --out run.h5 --force --threads 1 > stdout.txt 2> stderr.txt
      echo $? > rc.txt
    )
    rc=$(cat rc.txt)
    err=$(cat stderr.txt)
    expect_error "writing run.h5 failed"
    cmp -s run.h5 earlier.h5 || fail "($mode) the earlier run.h5 was changed"
    no_part_files
  done
  ;;
ResumeOfACorruptOrNonHdf5FileIsAnError)
  echo "not an HDF5 file" > junk.h5
  run_dem resume junk.h5
  expect_error "junk.h5"
  run_dem run tiny.toml --out whole.h5 --threads 1
  [ "$rc" -eq 0 ] || fail "run: exit $rc: $err"
  head -c 20000 whole.h5 > cut.h5
  run_dem resume cut.h5
  expect_error "cut.h5"
  run_dem resume whole.h5  # a finished run is still fine
  [ "$rc" -eq 0 ] || fail "resume of a complete run: exit $rc: $err"
  [[ $out == *"complete; nothing to resume"* ]] || fail "resume of a complete run said: $out"
  ;;
OutputPathIsCheckedBeforeTheRun)
  # Refused before the run starts: dem prints nothing on stdout (its first line names the run).
  mkdir folder
  for target in "" folder missing/run.h5; do
    for force in "" --force; do
      run_dem run tiny.toml --out "$target" $force --threads 1
      expect_error "output"
      [ -z "$out" ] || fail "--out '$target' $force: the run started before the error: $out"
      no_part_files
    done
  done
  touch taken.h5
  run_dem run tiny.toml --out taken.h5 --threads 1
  expect_error "--force"
  [ -z "$out" ] || fail "existing output: the run started before the error: $out"
  ;;
OptionErrorsAreOneLineAndExitOne)
  run_dem run --bogus
  expect_error "--bogus"
  run_dem run tiny.toml --threads -1
  expect_error "threads"
  run_dem
  expect_error "subcommand"
  run_dem resume
  expect_error "run"
  run_dem --help
  [ "$rc" -eq 0 ] || fail "--help: exit $rc"
  ;;
BadScenarioValuesFailBeforeTheRun)
  for set in settle.max_time=inf settle.max_time=1e20 motion.duration=1e20 motion.relax_time=inf \
             output.interval=inf output.frame_interval=inf time.gravity=nan pour.velocity=inf \
             particles.count=100000000000; do
    run_dem run tiny.toml --set motion.wall=cylinder --set "$set" --out run.h5 --force --threads 1
    expect_error "${set%%=*}"
    [ -z "$out" ] || fail "--set $set: the run started before the error: $out"
  done
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
echo "ok: $case_name"
