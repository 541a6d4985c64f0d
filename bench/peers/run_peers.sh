#!/usr/bin/env bash
# Our engine against LAMMPS (Debian 20220106) and LIGGGHTS (Debian 3.8.0) on the same scenes,
# from the same data files, on 1 and 2 cores. See docs/peers.md.
#
#   bench/peers/run_peers.sh [--quick] [--out DIR] [--repeats N] [--cases "bed1e4 bed1e5 drum1e4 settled1e4"]
#                            [--no-install] [--no-build] [--dem BIN] [--dem-serial BIN]
#                            [--omp-wait passive|active] [--skip-check] [--skip-speed] [--cores "1 2"]
#
# --quick: fewer steps, 1 repeat. --dem/--dem-serial: use these binaries instead of building
# build/openmp/dem and build/serial/dem with the project's presets. Writes into DIR (default
# build/peers/<date-time>): table.md, results.csv, results.jsonl, machine.txt, runs/ (inputs,
# logs, run directories). Data files are cached in build/peers/cache/. --cores: the core counts of
# the speed runs (default "1 2"; "1" while something else holds the second core).
set -euo pipefail

ARGS="$*"
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
HERE="$ROOT/bench/peers"
PY="python3 $HERE/peers.py"
QUICK=0 OUT="" REPEATS="" CASES="bed1e4 bed1e5 drum1e4 settled1e4" INSTALL=1 BUILD=1 DEM="" DEM_SERIAL=""
OMP_WAIT=passive CHECK=1 SPEED=1 CORES="1 2"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1 ;;
    --out) OUT=$2; shift ;;
    --repeats) REPEATS=$2; shift ;;
    --cases) CASES=$2; shift ;;
    --no-install) INSTALL=0 ;;
    --no-build) BUILD=0 ;;
    --dem) DEM=$2; shift ;;
    --dem-serial) DEM_SERIAL=$2; shift ;;
    --omp-wait) OMP_WAIT=$2; shift ;;
    --skip-check) CHECK=0 ;;
    --skip-speed) SPEED=0 ;;
    --cores) CORES=$2; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "run_peers.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "$REPEATS" ]; then REPEATS=$([ $QUICK = 1 ] && echo 1 || echo 3); fi
if [ $QUICK = 1 ]; then
  declare -A STEPS=([bed1e4]=400 [bed1e5]=60 [drum1e4]=400 [settled1e4]=400)
else
  declare -A STEPS=([bed1e4]=2000 [bed1e5]=300 [drum1e4]=2000 [settled1e4]=4000)
fi
CHECK_STEPS=200 CHECK0_STEPS=20
[ -n "$OUT" ] || OUT="$ROOT/build/peers/$(date +%Y%m%d-%H%M%S)"
mkdir -p "$OUT/runs"
OUT=$(cd "$OUT" && pwd)
CACHE="$ROOT/build/peers/cache"
mkdir -p "$CACHE"
RES="$OUT/results.jsonl"
: > "$RES"
log() { printf '[peers %s] %s\n' "$(date +%H:%M:%S)" "$*" >&2; }

# ---- 1. the peers --------------------------------------------------------------------------
if [ $INSTALL = 1 ]; then
  missing=()
  for p in lammps liggghts openmpi-bin; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
    log "installing ${missing[*]}"
    $SUDO apt-get update -qq || true
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
  fi
fi
for b in lmp liggghts mpirun; do command -v $b >/dev/null || { echo "run_peers.sh: $b not found" >&2; exit 1; }; done
MPIRUN=(mpirun --allow-run-as-root --oversubscribe)

# ---- 2. our engine ---------------------------------------------------------------------------
if [ -z "$DEM" ]; then
  DEM="$ROOT/build/openmp/dem"
  if [ $BUILD = 1 ]; then
    log "building build/openmp/dem"
    (cd "$ROOT" && scripts/setup.sh && cmake --preset openmp >/dev/null && cmake --build --preset openmp --target dem)
  fi
fi
if [ -z "$DEM_SERIAL" ]; then
  DEM_SERIAL="$ROOT/build/serial/dem"
  if [ $BUILD = 1 ]; then
    log "building build/serial/dem"
    if ! (cd "$ROOT" && DEM_KOKKOS_BACKENDS=serial scripts/setup.sh && cmake --preset serial >/dev/null &&
          cmake --build --preset serial --target dem); then
      log "WARNING: serial-only build failed; Serial runs use $DEM --backend serial"
    fi
  fi
fi
DEM=$(realpath -m "$DEM") DEM_SERIAL=$(realpath -m "$DEM_SERIAL")   # the runs cd into their directories
SERIAL_BIN="$DEM_SERIAL"
[ -x "$DEM_SERIAL" ] || SERIAL_BIN="$DEM"   # then --backend serial of the OpenMP build
[ -x "$DEM" ] || { echo "run_peers.sh: $DEM not built" >&2; exit 1; }

# ---- machine and versions ----------------------------------------------------------------------
mkdir -p "$OUT/runs/probe"
(cd "$OUT/runs/probe"   # `liggghts -h` writes log.liggghts into the current directory
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "load at start: $(cat /proc/loadavg)"
  echo "command: $0 $ARGS  (quick=$QUICK repeats=$REPEATS cases=$CASES omp_wait=$OMP_WAIT)"
  echo "git: $(cd "$ROOT" && git rev-parse --short HEAD 2>/dev/null) $(cd "$ROOT" && git status --porcelain 2>/dev/null | wc -l) files modified/untracked"
  dpkg-query -W -f '${Package} ${Version}\n' lammps liggghts openmpi-bin 2>/dev/null
  lmp -h 2>/dev/null | sed -n '2p'
  liggghts -h 2>/dev/null | head -1
  "${MPIRUN[@]}" --version 2>/dev/null | head -1
  echo "ours: $DEM; serial: $SERIAL_BIN --backend serial"
  "$DEM" info 2>/dev/null | head -3
  lscpu
} > "$OUT/machine.txt" 2>&1 || true)   # (head closing a pipe is not an error)
rm -rf "$OUT/runs/probe"
log "versions: $(dpkg-query -W -f '${Package}=${Version} ' lammps liggghts openmpi-bin 2>/dev/null)"

# ---- 3. scenes ------------------------------------------------------------------------------
[ -f "$CACHE/bed1e4.data" ] || python3 "$HERE/make_bed.py" --m 22 --out "$CACHE/bed1e4.data"
if [[ " $CASES " == *" bed1e5 "* ]]; then
  [ -f "$CACHE/bed1e5.data" ] || python3 "$HERE/make_bed.py" --m 46 --out "$CACHE/bed1e5.data"
fi
GEOM=$(python3 -c "import sys; sys.path.insert(0,'$HERE'); import peers, math
R, h = peers.drum_geometry(10000); w = math.sqrt(5e-3 * peers.GRAVITY / R)
print(repr(R), repr(h), repr(w))")
read -r DRUM_R DRUM_DEPTH DRUM_W <<< "$GEOM"   # Froude number omega^2 R / g = 5e-3
if [[ " $CASES " == *" drum1e4 "* ]] && [ ! -f "$CACHE/drum1e4.data" ]; then
  log "drum: settling 1e4 spheres in LAMMPS (damped, static wall; ~0.25 s simulated, once, cached)"
  $PY drum-init --n 10000 --out "$CACHE/drum_lattice.data" >/dev/null
  $PY input --case drum --style settle --data "$CACHE/drum_lattice.data" --steps 25000 --dt 1e-5 \
      --radius "$DRUM_R" --thermo 5000 --final "$CACHE/drum_settled.data" > "$CACHE/settle.in"
  (cd "$CACHE" && OMP_NUM_THREADS=1 "${MPIRUN[@]}" -np 1 lmp -in settle.in -log settle.log -screen none)
  $PY drum-spin --in "$CACHE/drum_settled.data" --omega "$DRUM_W" --radius "$DRUM_R" --out "$CACHE/drum1e4.data"
fi
if [[ " $CASES " == *" settled1e4 "* ]] && [ ! -f "$CACHE/settled1e4.data" ]; then
  # A bed at rest under gravity on a frictional floor (periodic x, y): what a real packed bed looks
  # like, ~2/3 of the listed pairs touching, the loads varying slowly (bench/peers/settled_bed.py).
  log "settled bed: settling 22^3 spheres on a floor in LAMMPS (damped, 0.3 s simulated, once, cached)"
  python3 "$HERE/settled_bed.py" init --m 22 --out "$CACHE/settled_lattice.data"
  $PY input --case settled --style settle --data "$CACHE/settled_lattice.data" --steps 30000 --dt 1e-5 \
      --thermo 5000 --final "$CACHE/settled_raw.data" > "$CACHE/settle_bed.in"
  (cd "$CACHE" && OMP_NUM_THREADS=1 "${MPIRUN[@]}" -np 1 lmp -in settle_bed.in -log settle_bed.log -screen none)
  python3 "$HERE/settled_bed.py" start --in "$CACHE/settled_raw.data" --out "$CACHE/settled1e4.data"
fi
data_of() { echo "$CACHE/$1.data"; }
kind_of() { case $1 in drum*) echo drum ;; settled*) echo settled ;; *) echo bed ;; esac; }

# ---- one run ---------------------------------------------------------------------------------
# run_one PHASE CASE CODE CORES STEPS REP [MU]
run_one() {
  local phase=$1 case=$2 code=$3 cores=$4 steps=$5 rep=$6 mu=${7:-}
  local data kind dir
  data=$(data_of "$case"); kind=$(kind_of "$case")
  dir="$OUT/runs/$phase-$case-$code-c$cores-r$rep"
  rm -rf "$dir"; mkdir -p "$dir"
  local geo=(--radius "$DRUM_R" --depth "$DRUM_DEPTH" --omega "$DRUM_W")
  [ -n "$mu" ] && geo+=(--mu "$mu")
  local tags=(--tag phase=$phase --tag case=$case --tag code=$code --tag cores=$cores --tag rep=$rep)
  local rc=0
  case $code in
    lmp-*|lig)
      local bin=lmp; [ $code = lig ] && bin=liggghts
      $PY input --case $kind --style $code --data "$data" --steps $steps "${geo[@]}" \
          --final "$dir/final.data" > "$dir/in.run"
      (cd "$dir" && OMP_NUM_THREADS=1 timeout 1800 "${MPIRUN[@]}" -np $cores $bin -in in.run -log log.run -screen none) \
          > "$dir/stdout" 2>&1 || rc=$?
      [ $rc = 0 ] && $PY parse "$dir/log.run" "${tags[@]}" --final "$dir/final.data" >> "$RES" || rc=1
      ;;
    ours-*)
      local tang=mindlin; [[ $code == *-linear ]] && tang=linear_coulomb
      $PY scene --case $kind --data "$data" --steps $steps "${geo[@]}" --tangential $tang > "$dir/scene.toml"
      local bin opts
      if [[ $code == ours-serial* ]]; then bin=$SERIAL_BIN opts=(--backend serial); else bin=$DEM opts=(--backend openmp --threads $cores); fi
      (cd "$dir" && OMP_PROC_BIND=false OMP_WAIT_POLICY=$OMP_WAIT timeout 1800 "$bin" run scene.toml --out out --force --quiet "${opts[@]}") \
          > "$dir/stdout" 2>&1 || rc=$?
      [ $rc = 0 ] && $PY parse "$dir/out" "${tags[@]}" --final "$dir/out/final.data" >> "$RES" || rc=1
      ;;
  esac
  if [ $rc != 0 ]; then
    log "FAILED: $phase $case $code cores=$cores (see $dir/stdout)"; tail -3 "$dir/stdout" >&2 || true
    echo "{\"phase\": \"$phase\", \"case\": \"$case\", \"code\": \"$code\", \"cores\": $cores, \"failed\": true}" >> "$RES"
    return 0
  fi
  [ "$phase" = speed ] && log "$case $code cores=$cores rep=$rep: $(tail -1 "$RES" | python3 -c 'import json,sys; r=json.load(sys.stdin); print("%.3g particle-steps/s" % (r["n"]*r["steps"]/r["loop_seconds"]))')"
  return 0
}

# ---- 4. same-physics check ----------------------------------------------------------------------
if [ $CHECK = 1 ]; then
  log "physics check: bed1e4 frictionless, $CHECK0_STEPS steps, then mu = 0.5, $CHECK_STEPS steps"
  for code in ours-serial-linear ours-omp-linear lmp-mindlin-force lmp-hh lig; do
    run_one check0 bed1e4 $code $([ $code = ours-omp-linear ] && echo 2 || echo 1) $CHECK0_STEPS 1 0
  done
  for code in ours-serial-linear ours-omp-linear lmp-mindlin-force lmp-mindlin lmp-hh lig ours-serial; do
    run_one check bed1e4 $code $([ $code = ours-omp-linear ] && echo 2 || echo 1) $CHECK_STEPS 1
  done
fi

# ---- 5. speed, interleaved ----------------------------------------------------------------------
CONFIGS=("lmp-hh 1" "lmp-mindlin 1" "lig 1" "ours-serial 1" "ours-omp 1"
         "lmp-hh 2" "lmp-mindlin 2" "lig 2" "ours-omp 2")
if [ $SPEED = 1 ]; then
  for rep in $(seq 1 "$REPEATS"); do
    for case in $CASES; do
      for cfg in "${CONFIGS[@]}"; do
        read -r code cores <<< "$cfg"
        [[ " $CORES " == *" $cores "* ]] || continue
        run_one speed $case $code $cores ${STEPS[$case]} $rep
      done
    done
  done
fi
echo "load at end: $(cat /proc/loadavg)" >> "$OUT/machine.txt"

# drum start statistics (for the "does it turn" table)
if [[ " $CASES " == *" drum1e4 "* ]] && [ -f "$CACHE/drum1e4.data" ]; then
  $PY datastats "$CACHE/drum1e4.data" > "$OUT/drum_start.json"
fi
$PY report --results "$RES" --out "$OUT" --drum-start "$OUT/drum_start.json"
{ echo; echo "Load average: start $(sed -n 's/^load at start: //p' "$OUT/machine.txt" | cut -d' ' -f1-3), end $(sed -n 's/^load at end: //p' "$OUT/machine.txt" | cut -d' ' -f1-3) (2 cores)."; } | tee -a "$OUT/table.md"
log "wrote $OUT/table.md, results.csv, machine.txt"
