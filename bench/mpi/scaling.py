#!/usr/bin/env python3
"""Stepping rate against MPI ranks on this machine, and a weak-scaling model for larger ones
(issue 16; docs/performance.md "Several processes").

For each case it runs, alternated `--repeats` times: one process with 1 thread, one process with
2 OpenMP threads, and `mpirun -np 2` with 1 thread per rank (more with --ranks), all on the same
binary; it checks that every run ends in the same final.data bytes, and reports the median
particle-steps/s of the stepping loop (summary.json timing) and each rank's owned particles and
ghosts. The model takes the 2-rank run's step apart (the perfectly shared work, the work that
grows with the cut faces: pairs across a cut done on both sides, ghosts in the detection,
migration; the exchange) and predicts the efficiency of an interior slab at 8, 64 and 512 ranks
with the same particles per rank, on two kinds of network (latency, bandwidth; 72 B per ghost
per step, three allreduces).

  bench/mpi/scaling.py --dem build/openmp/dem --out /tmp/scaling          # the default cases
  bench/mpi/scaling.py --quick ...                                          # CI smoke: tiny runs
"""
import argparse, json, os, statistics, subprocess, sys, hashlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ENV = dict(os.environ, OMP_PROC_BIND="false", OMP_WAIT_POLICY="passive",
           OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def cases(quick):
    tum = os.path.join(ROOT, "scenes", "tumbler.toml")
    rev = "0.004" if quick else "0.05"
    out = [("tumbler (1 800 beads, x cuts)", [tum, "--set", "tumbler.revolutions=" + rev,
            "--set", "run.checkpoint_interval=0.1", "--set", "run.snapshot_interval=10", "--set", "run.series_interval=10"],
            ["--slab-axis", "x"])]
    bed = os.path.join(ROOT, "build", "peers", "cache", "settled1e4.data")
    if os.path.exists(bed) and not quick:
        scene = os.path.join(ROOT, "bench", "mpi", "settled_bed.toml")
        out.append(("settled bed (10 000 spheres, x cuts)", [scene, "--set", "initial.lammps_data=\"%s\"" % bed,
                    "--set", "box.steps=2000", "--set", "run.checkpoint_interval=1"], ["--slab-axis", "x"]))
    return out


def run(dem, args, out, ranks, threads, extra):
    cmd = ([] if ranks == 0 else ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", str(ranks)]) + \
          [dem, "run"] + args + ["--out", out, "--force", "--quiet", "--threads", str(threads)] + (extra if ranks else [])
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), r.stderr[-3000:]))
    s = json.load(open(os.path.join(out, "summary.json")))
    digest = hashlib.sha256(open(os.path.join(out, "final.data"), "rb").read().split(b"\n", 1)[1]).hexdigest()
    return s, digest


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "openmp", "dem"))
    ap.add_argument("--out", default="/tmp/dem_scaling")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ranks", type=int, nargs="*", default=[2])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", help="write the results here")
    a = ap.parse_args()
    reps = 1 if a.quick else a.repeats
    results = []
    for name, args, extra in cases(a.quick):
        configs = [("1 process, 1 thread", 0, 1), ("1 process, 2 threads", 0, 2)] + \
                  [("%d ranks x 1 thread" % r, r, 1) for r in a.ranks]
        rates = {c[0]: [] for c in configs}
        dec, digests, dec_phases = {}, set(), {}
        for k in range(reps):
            for label, ranks, threads in configs:
                out = os.path.join(a.out, "%s-%d-%d-%d" % (name.split()[0], ranks, threads, k))
                s, d = run(a.dem, args, out, ranks, threads, extra)
                digests.add(d)
                rates[label].append(s["timing"]["particle_steps_per_second"])
                if "decomposition" in s:
                    dec[label] = s["decomposition"]
                    t = s["timing"]
                    dec_phases.setdefault(label, []).append(
                        {"loop_s_per_step": t["loop_seconds"] / t["steps"],
                         "communication": 1e-9 * t["phases"]["communication"]["ns_per_step"]})
        dec_phases = {k: {f: statistics.median(r[f] for r in v) for f in v[0]} for k, v in dec_phases.items()}
        if len(digests) != 1:
            sys.exit("%s: the runs did not end in the same state (%d different final.data)" % (name, len(digests)))
        n = s["particles"]
        row = {"case": name, "particles": n, "steps": s["steps"], "rates": {k: statistics.median(v) for k, v in rates.items()},
               "decomposition": dec}
        results.append(row)
        base = row["rates"]["1 process, 1 thread"]
        print("\n%s: %d particles, %d steps, medians of %d, final.data identical in every run" % (name, n, s["steps"], reps))
        print("  %-24s %14s %9s" % ("", "particle-steps/s", "speed-up"))
        for label, v in row["rates"].items():
            print("  %-24s %14.3g %8.2fx" % (label, v, v / base))
        for label, d in dec.items():
            g = sum(d["ghosts"]) / max(1, sum(d["owned"]))
            print("  %s: owned %s, ghosts %s (%.2f ghosts per owned particle), cuts %s" %
                  (label, d["owned"], d["ghosts"], g, ["%.4g" % c for c in d["cuts_m"]]))
            # Weak scaling, from this run's phases. Every rank keeps the m = N/2 particles it has
            # here. Of a rank's step time here, t_ideal = t1/2 is the perfectly shared work; the
            # rest (pairs across a cut computed on both sides, detection over ghosts, migration,
            # the shared-memory exchange) grows with the number of cut faces: an interior slab has
            # two where a slab here has `faces` (1 on a walled axis, 2 on a periodic one). On a
            # network each step also sends 72 B per ghost (two neighbours, latency L, bandwidth B)
            # and waits for three allreduces (L log2 P).
            ph = dec_phases[label]
            faces = 2 if d.get("periodic", False) else 1
            grow = 2 / faces
            t1 = n / base                                   # s per step, one thread, whole bed
            t_ideal = t1 / 2
            t_here = ph["loop_s_per_step"]
            overhead = max(0.0, t_here - t_ideal - ph["communication"])   # ghost work + migration
            gi = g * grow
            m = n / 2
            row.setdefault("model", {})[label] = []
            for lat, bw, net in ((2e-6, 10e9, "InfiniBand-class (2 us, 10 GB/s)"), (30e-6, 1.25e9, "10 GbE (30 us, 1.25 GB/s)")):
                eff = []
                for P in (8, 64, 512):
                    t_net = 2 * (lat + 72 * gi * m / 2 / bw) + 3 * lat * max(1, (P - 1).bit_length())
                    eff.append(t_ideal / (t_ideal + grow * overhead + t_net))
                row["model"][label].append({"network": net, "efficiency_8_64_512": eff})
                print("    weak-scaling model, %s, %d particles per rank: efficiency at 8 / 64 / 512 ranks %s" %
                      (net, m, " / ".join("%.2f" % e for e in eff)))
            print("    (here per step: ideal %.1f us, ghost work + migration %.1f us, exchange %.1f us; interior slabs x%.0f)" %
                  (1e6 * t_ideal, 1e6 * overhead, 1e6 * ph["communication"], grow))
    if a.json:
        json.dump(results, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
