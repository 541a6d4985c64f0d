#!/usr/bin/env python3
"""Two dem binaries on one scene, interleaved: the side-by-side figure a change's speed is judged by.

    bench/ab_run.py --base OLD/dem --new build/openmp/dem --scene scenes/tumbler.toml \\
        --set tumbler.revolutions=0.06 --pairs 5 --backend openmp --threads 2

A checkpoint as --scene is resumed (e.g. the shear cell carried in docs/science/shear/state:
--scene docs/science/shear/state/7.6c/resume_5/checkpoint.h5 --set run.duration=20.97).

Runs base, new, base, new, ... (`--pairs` of each, alternated so that a drift of the shared
machine's speed hits both alike), each with `dem run --quiet`, and reads the stepping rate from each
run's summary.json (timing.ns_per_particle_step: wall time of the steps only, output excluded).
Prints every run, the medians, and the median of the per-pair ratios new/base (< 1: new is faster),
with the phase breakdown (ns per particle-step) of each binary's median run. Also checks that the two
binaries' final.data are byte-identical (a change meant to keep the results must keep them).

--pause PATTERN: SIGSTOP the processes whose command line matches PATTERN (pgrep -f) for the
duration and SIGCONT them after, e.g. long studies sharing the machine (they lose only the time).
"""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile


def run_once(binary, args, out):
    # A checkpoint (.h5) is resumed: a segment of a long run (only the run's length may be --set).
    scene = ["--resume", args.scene] if args.scene.endswith(".h5") else [args.scene]
    cmd = [binary, "run", *scene, "--backend", args.backend, "--threads", str(args.threads), "--quiet",
           "--out", out, "--force"]
    for s in args.set:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_PROC_BIND=os.environ.get("OMP_PROC_BIND", "false"))
    r = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"ab_run: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    t = dict(s["timing"])
    t["particles"] = s["particles"]
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base", required=True, help="the reference dem binary")
    ap.add_argument("--new", required=True, help="the changed dem binary")
    ap.add_argument("--scene", required=True, help="a scene .toml, or a checkpoint .h5 to resume")
    ap.add_argument("--set", action="append", default=[], help="scene override KEY=VALUE (repeatable)")
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--backend", default="openmp", choices=["openmp", "serial"])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--pause", default=None, help="pgrep -f pattern of processes to stop meanwhile")
    ap.add_argument("--work", default=None, help="directory for the runs (default: a temporary one)")
    args = ap.parse_args()
    for b in (args.base, args.new):
        if not os.access(b, os.X_OK):
            sys.exit(f"ab_run: {b} is not an executable dem binary")
    if not os.path.isfile(args.scene):
        sys.exit(f"ab_run: scene {args.scene} not found")
    work = args.work or tempfile.mkdtemp(prefix="ab_run_")
    paused = []
    if args.pause:
        r = subprocess.run(["pgrep", "-f", args.pause], capture_output=True, text=True)
        paused = [int(p) for p in r.stdout.split() if int(p) != os.getpid()]
        for p in paused:
            os.kill(p, signal.SIGSTOP)
    runs = {"base": [], "new": []}
    try:
        for k in range(args.pairs):
            for name in ("base", "new"):
                out = os.path.join(work, f"{name}-{k}")
                t = run_once(getattr(args, name), args, out)
                runs[name].append(t)
                print(f"{name} {k}: {t['ns_per_particle_step']:.1f} ns per particle-step", flush=True)
    finally:
        for p in paused:
            try:
                os.kill(p, signal.SIGCONT)
            except ProcessLookupError:
                pass
    ns = {n: [t["ns_per_particle_step"] for t in v] for n, v in runs.items()}
    ratios = [b_new / b_old for b_old, b_new in zip(ns["base"], ns["new"])]
    print(f"\nmedian ns per particle-step: base {statistics.median(ns['base']):.1f}, "
          f"new {statistics.median(ns['new']):.1f}; median ratio new/base {statistics.median(ratios):.3f} "
          f"({args.pairs} pairs, {args.backend}, {args.threads} thread(s))")
    for name, v in runs.items():
        med = sorted(v, key=lambda t: t["ns_per_particle_step"])[len(v) // 2]
        steps, n = med.get("steps", 0), med["particles"]
        parts = " ".join(f"{k}={p['seconds'] * 1e9 / (steps * n):.1f}" for k, p in med.get("phases", {}).items()
                         if steps and n and p["seconds"] > 0)
        print(f"  {name} phases (ns per particle-step): {parts}")
    same = all(open(os.path.join(work, f"base-{k}", "final.data"), "rb").read() ==
               open(os.path.join(work, f"new-{k}", "final.data"), "rb").read()
               for k in range(args.pairs) if os.path.exists(os.path.join(work, f"base-{k}", "final.data")))
    print("final.data: " + ("byte-identical" if same else "DIFFERENT") + " between base and new")


if __name__ == "__main__":
    main()
