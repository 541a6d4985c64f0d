#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of the whole test suite.
#   1. configures the "asan" CMake preset (build/asan; g++ -fsanitize=address,undefined,
#      -O1 -g1: line tables for the reports, half the compile time of -O2 -g; no benchmarks) against the Kokkos prefix from scripts/setup.sh;
#   2. builds dem and dem_tests;
#   3. runs ctest with leak detection on and every UBSan report fatal.
# Usage: scripts/asan.sh [extra ctest args, e.g. -R Scene]
# Env:   DEM_ASAN_JOBS  parallel build jobs (default 2)
# Kokkos itself is NOT instrumented. Mixing instrumented and uninstrumented code can give
# false "container-overflow" reports on std::vector (the annotations are inline and only the
# instrumented half updates them), so detect_container_overflow=0 is set; see docs/robustness.md.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
if [ ! -f "$HOME/.cache/dem/kokkos-3.4.01-omp/.dem-kokkos-ok" ]; then
  scripts/setup.sh >/dev/null
fi
cmake --preset asan >/dev/null
cmake --build --preset asan -j "${DEM_ASAN_JOBS:-2}" --target dem dem_tests
# fontconfig (reached through cairo's text API in src/output/) keeps its caches until exit by
# design; those are the only leaks LeakSanitizer reports that are not ours.
SUPP="$ROOT/build/asan/lsan.supp"
printf 'leak:libfontconfig.so\n' > "$SUPP"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$SUPP:print_suppressions=0}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_container_overflow=0:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"  # ctest -j: no spinning threads stealing cores (Makefile)
echo "[asan] ASAN_OPTIONS=$ASAN_OPTIONS UBSAN_OPTIONS=$UBSAN_OPTIONS LSAN_OPTIONS=$LSAN_OPTIONS" >&2
# The study smoke test (science.*) only drives the dem binary through a Python script; its code
# paths are the tumbler driver's, which the suite's own tests cover under the sanitizers, so it is
# left out here to keep CI's time (it runs in the OpenMP, Serial and float suites).
ctest --preset asan --timeout 1200 -E '^science\.' "$@"
