#!/usr/bin/env bash
# Accuracy-cost study: bench/accuracy/run_study.sh [--quick] [study.py options]
#   DEM=/path/to/dem (default build/openmp/dem), DEM_FLOAT=/path (default build/float/dem: a
#   single-precision build, `cmake --preset float && cmake --build --preset float --target dem`),
#   DEM_PLOT=/path/to/dem_plot_csv (default: next to $DEM in bench/, or on PATH).
# Writes results/accuracy.csv and results/accuracy.png (log-log error vs cost, one curve per knob).
# Quick mode: fewer settings, 1 repeat, tiny drum (~1 min on 2 idle cores); full: 3 repeats (~3 min, measured 2026-12-12).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
export DEM="${DEM:-$root/build/openmp/dem}"
export DEM_FLOAT="${DEM_FLOAT:-$root/build/float/dem}"
out="${RESULTS:-$root/results}"   # RESULTS=/dir to write elsewhere
[[ -x "$DEM" ]] || { echo "run_study.sh: no dem binary at $DEM (set DEM=...)" >&2; exit 1; }
echo "# $(date -u +%FT%TZ) $(uname -n) $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 "$root/bench/accuracy/study.py" --dem "$DEM" --dem-float "$DEM_FLOAT" --out "$out" "$@"
plot="${DEM_PLOT:-}"
if [[ -z "$plot" ]]; then
  for c in "$(dirname "$DEM")/bench/dem_plot_csv" "$root/build/openmp/bench/dem_plot_csv" "$(command -v dem_plot_csv || true)"; do
    [[ -n "$c" && -x "$c" ]] && { plot="$c"; break; }
  done
fi
if [[ -z "$plot" ]]; then
  echo "run_study.sh: no dem_plot_csv (build target dem_plot_csv, or set DEM_PLOT=...); CSV only" >&2
  exit 0
fi
# One curve per knob: the headline metric of each scene (impact closed forms, tumbler angle and KE).
"$plot" "$out/accuracy.csv" "$out/accuracy.png" contact_duration_rel max_overlap_rel restitution_abs \
  restitution_abs_vs_thornton_closed_form tangential_restitution_abs_vs_mindlin_dt0.02 \
  angle_of_repose_abs_deg kinetic_energy_rel energy_drift_rel
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
