#!/usr/bin/env bash
# Run the dem_bench suite at 1 and 2 OpenMP threads (plus Serial) and print a median table.
#
#   bench/run_benchmarks.sh [--quick] [--bin PATH] [--out DIR] [-- extra benchmark flags]
#
#   --quick   1e4 and 1e5 particles, 3 repetitions, 0.05 s minimum per repetition (~2 min on 2 cores)
#   default   1e4, 1e5, 1e6 particles, 5 repetitions, 0.1 s minimum per repetition (~10 min)
#   --bin     the dem_bench executable (default: build/bench/bench/dem_bench, built with the
#             `bench` CMake preset — Release, -march=native — when missing)
#   --out     results directory (default: build/bench-results/<date-time>)
#
# OpenMP's thread count is fixed when Kokkos initialises, so each thread count is its own run
# (Kokkos 3.4 flag: --kokkos-threads=N). Serial runs once, in the 1-thread run. Output: one
# Google Benchmark JSON per run (aggregates over repetitions: mean, median, stddev, cv) and
# table.md, the median table printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."

quick=0
bin=build/bench/bench/dem_bench
out=""
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1 ;;
    --bin) bin="$2"; shift ;;
    --out) out="$2"; shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
  shift
done
out=${out:-build/bench-results/$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"

if [[ ! -x "$bin" ]]; then
  echo "building $bin (preset bench)" >&2
  cmake --preset bench >/dev/null
  cmake --build --preset bench --target dem_bench -j2
fi

if [[ $quick == 1 ]]; then
  sizes=1e4,1e5; reps=3; min_time=0.05
else
  sizes=1e4,1e5,1e6; reps=5; min_time=0.1
fi

export OMP_PROC_BIND=${OMP_PROC_BIND:-false}
{
  echo "date: $(date -Iseconds)"
  echo "cpu: $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cpus)"
  echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "git: $(git rev-parse --short HEAD 2>/dev/null || echo '?') $(git status --porcelain 2>/dev/null | wc -l) dirty files"
} | tee "$out/machine.txt"

run() {  # run <threads> <backends> <json>
  echo "== --kokkos-threads=$1, backends $2 ==" >&2
  "$bin" --kokkos-threads="$1" --dem_sizes="$sizes" --dem_backends="$2" --dem_min_time="$min_time" \
    --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$3" --benchmark_out_format=json "${extra[@]}" >"$3.log" 2>&1 || {
      echo "dem_bench failed; see $3.log" >&2; tail -20 "$3.log" >&2; exit 1; }
}
start=$SECONDS
run 1 serial,openmp "$out/threads1.json"
run 2 openmp "$out/threads2.json"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg); wall $((SECONDS - start)) s" | tee -a "$out/machine.txt"

python3 - "$out" <<'EOF' | tee "$out/table.md"
# Median-over-repetitions table. ns/p = wall ns per particle per call; cpu = process CPU ns per
# particle per call (all threads); for `step` the call is one whole Simulation::step().
import json, sys, os
out = sys.argv[1]
rows = {}   # (N, kernel, model) -> {config: bench}
stream = {}
configs = []
for fname, threads in (("threads1.json", 1), ("threads2.json", 2)):
    path = os.path.join(out, fname)
    if not os.path.exists(path):
        continue
    data = json.load(open(path))
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        parts = b["run_name"].split("/")
        if parts[0] == "stream":
            cfg = parts[2] if parts[2] == "serial" else f"omp{threads}"
            stream.setdefault(parts[1], {})[cfg] = b["GB_per_s"]
            continue
        if len(parts) < 4 or not parts[3].isdigit():  # not a kernel benchmark (e.g. BM_Cohesion_*)
            continue
        kernel, backend, model, n = parts[0], parts[1], parts[2], int(parts[3])
        cfg = "serial" if backend == "serial" else f"omp{threads}"
        if cfg not in configs:
            configs.append(cfg)
        rows.setdefault((n, kernel, model), {})[cfg] = b

order = ["displacement", "cells", "detect", "reorder", "remap", "pair", "gather_nowall", "gather_drum", "integrate", "step"]
def key(k):
    n, kernel, model = k
    return (n, model != "thornton+mindlin", order.index(kernel) if kernel in order else 99)

print("## Per-call cost, median over repetitions (ns per particle; wall | process CPU)\n")
hdr = "| N | kernel | model | " + " | ".join(f"{c} wall | {c} cpu" for c in configs) + " |"
print(hdr)
print("|" + "---|" * (3 + 2 * len(configs)))
for k in sorted(rows, key=key):
    n, kernel, model = k
    cells = []
    for c in configs:
        b = rows[k].get(c)
        cells += [f"{b['ns_per_ps']:.1f}", f"{b['cpu_ns_per_ps']:.1f}"] if b else ["", ""]
    print(f"| {n} | {kernel} | {model} | " + " | ".join(cells) + " |")

print("\n## Bed and step statistics (median)\n")
print("| N | model | config | coordination 2C/N | listed pairs / contact | candidates / particle | "
      "rebuilds / step | Mcontacts/s (pair) | Mparticle-steps/s (step) |")
print("|---|---|---|---|---|---|---|---|---|")
for k in sorted(rows, key=key):
    n, kernel, model = k
    if kernel != "step":
        continue
    for c in configs:
        s = rows[k].get(c)
        p = rows.get((n, "pair", model), {}).get(c)
        d = rows.get((n, "detect", "thornton+mindlin"), {}).get(c)
        if not s:
            continue
        f = lambda b, name, fmt: format(b[name], fmt) if b else ""
        print(f"| {n} | {model} | {c} | {s['coordination']:.2f} | {s['pairs_per_contact']:.2f} | "
              f"{f(d, 'candidates_per_p', '.1f')} | {s['rebuilds_per_step_total']:.3f} | "
              f"{f(p, 'Mcontacts_per_s', '.2f')} | {s['Mps_per_s']:.3f} |")

if stream:
    print("\n## STREAM-like bandwidth (GB/s, median)\n")
    cfgs = sorted({c for v in stream.values() for c in v})
    print("| kernel | " + " | ".join(cfgs) + " |")
    print("|---|" + "---|" * len(cfgs))
    for name, v in sorted(stream.items()):
        print(f"| {name} | " + " | ".join(f"{v[c]:.1f}" if c in v else "" for c in cfgs) + " |")
EOF
echo "results in $out" >&2
