#!/usr/bin/env bash
# Runs ctest in a sanitized build folder (configured with -DAOM_SANITIZE=...,
# `make test-asan` / `make test-tsan`) with the sanitizers' run-time options
# and the commented suppression files of tests/sanitizers/. Any report fails
# the process that made it (-fno-sanitize-recover=all, halt_on_error), so the
# test fails; the reports are in the ctest output and in BUILD_DIR/Testing.
# Usage: scripts/run_sanitized_tests.sh address|thread BUILD_DIR JOBS [ctest arguments...]
set -u
mode=${1:?address or thread}
build=${2:?build folder}
jobs=${3:?jobs}
shift 3
root=$(cd "$(dirname "$0")/.." && pwd)
supp="$root/tests/sanitizers"
# suppressions=FILE for a tool when tests/sanitizers has one (each entry there
# names the third-party library at fault and why); nothing otherwise.
suppressions() { [ -f "$supp/$1.supp" ] && printf ':suppressions=%s' "$supp/$1.supp"; }
case "$mode" in
  address)
    # detect_leaks=1: LeakSanitizer at exit (the default on x86-64 Linux, said);
    # strict_init_order / check_initialization_order: static initialisation
    # order bugs between aom's own translation units; halt_on_error=1: the
    # first report ends the process (ASan's default, said).
    export ASAN_OPTIONS="detect_leaks=1:strict_init_order=1:check_initialization_order=1:halt_on_error=1$(suppressions asan)"
    export LSAN_OPTIONS="print_suppressions=0$(suppressions lsan)"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1$(suppressions ubsan)"
    ;;
  thread)
    # halt_on_error=1: the first race ends the process, so the test fails;
    # second_deadlock_stack=1: both stacks of a lock-order inversion.
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1$(suppressions tsan)"
    ;;
  *) echo "run_sanitized_tests: mode '$mode': expected address or thread" >&2; exit 2 ;;
esac
started=$(date +%s)
cd "$build" && ctest --output-on-failure -j "$jobs" "$@"
status=$?
echo "run_sanitized_tests: $mode, $(( $(date +%s) - started )) s, ctest exit status $status"
exit $status
