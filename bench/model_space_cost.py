#!/usr/bin/env python3
"""What each effect of the model space costs per step, alone and in combination (issue 13).

    bench/model_space_cost.py [--dem build/openmp/dem] [--dry-dem build/dryonly/dem] [--reps 3]
                              [--revolutions 0.05] [--depth 0.048] [--quick] [--out docs/benchmarks]

The case is a real bed: the wet tumbler of scenes/tumbler_wet.toml made 5x deeper (~6000 beads,
2.4/1.6 mm), settled for half a revolution once (its final.data is the start of every run), then
run for --revolutions of the drum at 30 rpm from that settled state with each configuration:
dry (Thornton + Mindlin), every subset of the cohesive effects (capillary, lubrication,
van_der_waals, coulomb) and each rolling law. Figures are the loop's ns per particle-step from
summary.json (set-up and output excluded), the median of --reps runs made in turns (config A,
B, ..., A, B, ...) so that a drift of the shared machine hits every configuration alike.

With --dry-dem (a build with -DDEM_DRY_ONLY=ON) the dry configuration is also run on that build:
the issue's "a dry scene in the full build costs at most 2 % more than in a dry-only build".

Writes <out>/model_space_cost.csv and <out>/model_space_cost.md (the table, with each
combination's cost against the sum of its parts' costs).
"""
import argparse
import csv
import itertools
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EFFECTS = ["capillary", "lubrication", "van_der_waals", "coulomb"]
TABLES = {
    "capillary": "[capillary]\nsurface_tension = 0.072\nbridge_volume_fraction = 1.0e-3\n",
    "lubrication": "[lubrication]\nviscosity = 1.0e-3\n",
    "van_der_waals": "[van_der_waals]\ncutoff = 1.0e-5\n",
    "coulomb": "[coulomb]\ncutoff = 4.8e-3\n",  # 2 large diameters
}


def scene_text(base, effects, rolling, data, revolutions, depth, conserved=False):
    """The wet tumbler with only the named effects' tables, extra material keys for the others
    (conserved: the capillary bridges with capillary.liquid = "conserved", docs/liquid.md)."""
    out, skip, table, name = [], False, "", ""
    for line in base.splitlines():
        s = line.strip()
        if s.startswith("["):
            table, name = s, ""
            skip = s in ("[capillary]", "[lubrication]")
        if skip:
            continue
        if s.startswith("name"):
            name = s.split("=")[1].strip().strip('"')
        if s.startswith("cohesion"):
            line = "cohesion = [%s]\nrolling = \"%s\"" % (", ".join('"%s"' % e for e in effects), rolling)
        if s.startswith("contact_angle_deg"):  # species and wall: the other effects' material keys
            line += "\nhamaker = 6.5e-20\nrolling_friction = 0.05"
            if table == "[[species]]":
                line += "\ncharge = %s" % ("1e-12" if name == "large" else "-1e-12")
        out.append(line)
    text = "\n".join(out) + "\n" + "".join(TABLES[e] for e in effects)
    if conserved:
        text = text.replace("[capillary]\n", "[capillary]\nliquid = \"conserved\"\n")
    text = text.replace("revolutions = 1.0", "revolutions = %g" % revolutions)
    text = text.replace("depth = 9.6e-3", "depth = %g" % depth)
    if data:
        text = text.replace("[tumbler]", "[initial]\nlammps_data = \"%s\"\n\n[tumbler]" % data)
    return text


def run(dem, scene_path, out_dir):
    r = subprocess.run([dem, "run", scene_path, "--out", out_dir, "--force", "--quiet"],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit("dem run %s failed:\n%s" % (scene_path, r.stdout[-3000:]))
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "openmp", "dem"))
    ap.add_argument("--dry-dem", default="")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--revolutions", type=float, default=0.05)
    ap.add_argument("--depth", type=float, default=0.048)
    ap.add_argument("--runs", default=os.path.join(ROOT, "runs", "model_space_cost"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "benchmarks"))
    ap.add_argument("--quick", action="store_true", help="a smoke test: 1 rep, a thin drum (19 mm), 0.005 revolutions")
    o = ap.parse_args()
    if o.quick:
        o.reps, o.revolutions, o.depth = 1, 0.005, 0.0192  # coulomb.cutoff needs 3 cells of 5.7 mm
    os.makedirs(o.runs, exist_ok=True)
    os.makedirs(o.out, exist_ok=True)
    with open(os.path.join(ROOT, "scenes", "tumbler_wet.toml")) as f:
        base = f.read()

    # 1. the settled bed (wet, half a revolution)
    settle_dir = os.path.join(o.runs, "settle")
    settle_scene = os.path.join(o.runs, "settle.toml")
    with open(settle_scene, "w") as f:
        f.write(scene_text(base, ["capillary", "lubrication"], "none", "", 0.05 if o.quick else 0.5, o.depth))
    data = os.path.join(settle_dir, "final.data")
    if not os.path.exists(data) or o.quick:
        print("settling the bed ...", flush=True)
        run(o.dem, settle_scene, settle_dir)

    # 2. the configurations
    configs = [("dry", [], "none", o.dem, False)]
    if o.dry_dem:
        configs.append(("dry (dry-only build)", [], "none", o.dry_dem, False))
    for k in range(1, len(EFFECTS) + 1):
        for sub in itertools.combinations(EFFECTS, k):
            configs.append(("+".join(sub), list(sub), "none", o.dem, False))
    for roll in ("constant_torque", "epsd"):
        configs.append(("rolling=" + roll, [], roll, o.dem, False))
    configs.append(("capillary (conserved liquid)", ["capillary"], "none", o.dem, True))
    configs.append(("capillary+lubrication (conserved liquid)", ["capillary", "lubrication"], "none", o.dem, True))
    ns = {c[0]: [] for c in configs}
    meta = {}
    for rep in range(o.reps):
        for name, eff, roll, dem, conserved in configs:
            tag = name.replace("+", "_").replace("=", "_").replace(" ", "_").replace("(", "").replace(")", "")
            path = os.path.join(o.runs, tag + ".toml")
            with open(path, "w") as f:
                f.write(scene_text(base, eff, roll, data, o.revolutions, o.depth, conserved))
            j = run(dem, path, os.path.join(o.runs, tag))
            ns[name].append(j["timing"]["ns_per_particle_step"])
            meta[name] = (j["particles"], j["model"])
            print("rep %d %-45s %8.1f ns/particle-step" % (rep + 1, name, ns[name][-1]), flush=True)

    med = {k: statistics.median(v) for k, v in ns.items()}
    dry = med["dry"]
    rows = []
    for name, eff, roll, _, conserved in configs:
        cost = med[name] - dry
        parts = sum(med[e] - dry for e in eff) if len(eff) > 1 and not conserved else None
        rows.append({"configuration": name, "model": meta[name][1], "particles": meta[name][0],
                     "ns_per_particle_step": round(med[name], 2), "runs": " ".join("%.1f" % x for x in ns[name]),
                     "cost_over_dry_ns": round(cost, 2),
                     "sum_of_parts_ns": None if parts is None else round(parts, 2),
                     "vs_sum_of_parts": None if parts is None or parts <= 0 else round(cost / parts, 3)})
    with open(os.path.join(o.out, "model_space_cost.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(o.out, "model_space_cost.md"), "w") as f:
        f.write("# What each effect costs per step (bench/model_space_cost.py)\n\n")
        f.write("Settled wet tumbler, %d beads, %g revolutions from the settled state per run, median of %d "
                "runs made in turns; loop ns per particle-step (set-up and output excluded). cost = ns - dry; "
                "a combination's cost against the sum of its parts' costs (issue 13: at most 1.10).\n\n"
                % (rows[0]["particles"], o.revolutions, o.reps))
        f.write("| configuration | ns / particle-step | runs | cost over dry | sum of parts | cost / sum |\n")
        f.write("| --- | ---: | --- | ---: | ---: | ---: |\n")
        for r in rows:
            f.write("| %s | %.1f | %s | %+.1f | %s | %s |\n" % (
                r["configuration"], r["ns_per_particle_step"], r["runs"], r["cost_over_dry_ns"],
                "" if r["sum_of_parts_ns"] is None else "%.1f" % r["sum_of_parts_ns"],
                "" if r["vs_sum_of_parts"] is None else "%.2f" % r["vs_sum_of_parts"]))
        if o.dry_dem:
            f.write("\nDry scene, full build / dry-only build: %.3f (issue 13: at most 1.02).\n"
                    % (dry / med["dry (dry-only build)"]))
    print("wrote %s/model_space_cost.{csv,md}" % o.out)


if __name__ == "__main__":
    main()
