#!/usr/bin/env bash
# Long libFuzzer run of the scene parser/validator/set-up (fuzz/scene_fuzzer.cpp).
#   1. installs clang + the compiler-rt sanitizer/libFuzzer runtimes when missing (apt-get, idempotent);
#   2. (re)writes the seed corpus fuzz/corpus/seed_* from scenes/*.toml and
#      tests/data/bad_scenes/*.toml (each prefixed by an empty override line, see
#      fuzz/scene_fuzz_entry.hpp) plus a few --set seeds;
#   3. configures build/fuzz with clang++ -DDEM_ENABLE_FUZZ=ON and builds scene_fuzzer;
#   4. fuzzes: new inputs go to build/fuzz/corpus (not the tree), crashes to build/fuzz/artifacts.
# Usage: scripts/fuzz.sh [seconds (default 600)] [extra libFuzzer flags...]
#        scripts/fuzz.sh --seed-only          (step 2 only)
#        scripts/fuzz.sh --reproduce FILE...  (build, then run the target on the given inputs)
# A crash prints the input path; add it to fuzz/corpus/ as a regression case once fixed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD="$ROOT/build/fuzz"

seed_corpus() {
  mkdir -p fuzz/corpus
  local f
  for f in scenes/*.toml tests/data/bad_scenes/*.toml; do
    local tag; tag="$(basename "$(dirname "$f")")"
    { printf '\n'; cat "$f"; } > "fuzz/corpus/seed_${tag}_$(basename "$f" .toml)"
  done
  # --set seeds: "<override>\n<scene>".
  { echo 'tumbler.rpm=20'; cat scenes/tumbler.toml; } > fuzz/corpus/seed_set_rpm
  { echo 'species.1.radius=1.0e-3'; cat scenes/tumbler_wet.toml; } > fuzz/corpus/seed_set_species
  { echo 'run.gravity=[0.0, 0.0, -9.81]'; cat scenes/impact_spheres.toml; } > fuzz/corpus/seed_set_gravity
  { echo 'model.cohesion=["capillary", "lubrication"]'; cat scenes/tumbler.toml; } > fuzz/corpus/seed_set_cohesion
  { echo 'kind="impact"'; cat scenes/impact_oblique.toml; } > fuzz/corpus/seed_set_kind
  # One extreme --set per kind of value, so mutations start next to the range checks.
  local i=0 ov
  for ov in 'run.dt_fraction=1e-300' 'run.max_impact_speed=1e300' 'run.gravity=[0.0, -1e300, 0.0]' \
            'run.seed=9223372036854775807' 'run.reorder_every=-1' 'tumbler.diameter=1e300' \
            'tumbler.depth=5e-324' 'tumbler.fill_fraction=0.9' 'tumbler.segregation_cells=100000' \
            'tumbler.initial="mixed"' 'species.0.radius=1e-300' 'species.1.fraction=0.5' \
            'species.0.poisson_ratio=0.49999999999999994' 'species.0.density=1e308' \
            'model.normal="thornton_ning"' 'model.tangential="thornton_yin"' \
            'capillary.table_points=4096' 'wall.youngs_modulus=1e-300'; do
    { echo "$ov"; cat scenes/tumbler_wet.toml; } > "fuzz/corpus/seed_set_extreme_$i"; i=$((i + 1))
  done
  for ov in 'impact.speed=1e300' 'impact.angle_deg=89.99999999999999' 'impact.spin=-1e308' \
            'run.duration=1e300' 'impact.target="sphere"' 'impact.target_species=1'; do
    { echo "$ov"; cat scenes/impact_spheres.toml; } > "fuzz/corpus/seed_set_extreme_$i"; i=$((i + 1))
  done
}

if [ "${1:-}" = "--seed-only" ]; then seed_corpus; exit 0; fi

SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[fuzz] installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
KOKKOS="$HOME/.cache/dem/kokkos-3.4.01-omp"
[ -f "$KOKKOS/.dem-kokkos-ok" ] || KOKKOS="$(scripts/setup.sh | tail -n 1)"

seed_corpus
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DDEM_ENABLE_PYTHON=OFF -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKokkos_ROOT="$KOKKOS" -DDEM_ENABLE_FUZZ=ON \
      -DDEM_ENABLE_TESTS=OFF -DDEM_ENABLE_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j "${DEM_FUZZ_JOBS:-2}" --target scene_fuzzer

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_container_overflow=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
if [ "${1:-}" = "--reproduce" ]; then shift; exec "$BUILD/fuzz/scene_fuzzer" "$@"; fi

SECONDS_TOTAL="${1:-600}"; shift || true
mkdir -p "$BUILD/corpus" "$BUILD/artifacts"
# -max_len: scenes are ~1-4 kB; 16 kB leaves room for growth without wasting executions.
# -use_value_profile: rewards progress inside comparisons (the range checks on numbers).
# -timeout: one input taking 10 s is a hang. -rss_limit_mb: a runaway allocation is a bug.
exec "$BUILD/fuzz/scene_fuzzer" "$BUILD/corpus" fuzz/corpus \
     -dict=fuzz/scene.dict -use_value_profile=1 -max_total_time="$SECONDS_TOTAL" -max_len=16384 -timeout=10 \
     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/" "$@"
