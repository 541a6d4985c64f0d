#!/usr/bin/env python3
"""Accuracy-cost study of the engine's accuracy knobs (issue "What accuracy costs in time").

For each knob reachable through `dem run --set` (time step, neighbour skin, reorder frequency,
normal and tangential law, floating-point precision, liquid-bridge table resolution) this runs
short scenes, measures an ERROR against a reference that does not depend on the knob, and the
COST (wall time per step and per simulated second, median of the repeats, --threads 2; CPU time
of the child process is recorded too). Writes results/accuracy.csv; bench/accuracy/run_study.sh
then draws results/accuracy.png with dem_plot_csv.

Error references:
  * impact scenes: closed forms, re-implemented here from include/dem/laws/restitution.hpp:
      1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2, R* = R, m* = m = 4/3 pi R^3 rho (sphere on a plane),
      t_c = 2.86827 (m*^2 / (R* E*^2 v))^{1/5},   alpha_max = (15 m* v^2 / (16 E* sqrt R*))^{2/5},
      Thornton (1997): alpha_y = (pi p_y / (2 E*))^2 R*, F_y = 4/3 E* sqrt(R*) alpha_y^{3/2},
      V_y = sqrt(4 F_y alpha_y / (5 m*)), x = V/V_y, f = sqrt((6x^2-1)/5),
      e^2 = 1.2 sqrt(3) (1 - 1/(6x^2)) / sqrt(2f+1)  (e = 1 for x <= 1);
    oblique impact: tangential restitution of thornton/hertz+mindlin at dt_fraction 0.02;
  * tumbler: the same short run with the default laws at dt_fraction 0.05 (converged fine step),
    fields of summary.json: dynamic angle of repose (absolute difference, deg), final kinetic
    energy (relative difference), final intensity of segregation (absolute difference);
  * wet tumbler: the 128-point table run; the table's own interpolation error against the
    direct Laplace-Young solution is quoted from docs/cohesion-capillary.md (not re-measured).

Standard library only. Usage: study.py [--quick] [--dem PATH] [--dem-float PATH] [--out results]
"""
import argparse
import random
import csv
import json
import math
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def reduced_modulus(E1, nu1, E2, nu2):
    return 1.0 / ((1 - nu1 ** 2) / E1 + (1 - nu2 ** 2) / E2)


def impact_closed_forms(scene_path, overrides):
    """Closed forms of a sphere-plane impact (species 0 on the wall); overrides may change speed."""
    with open(scene_path, "rb") as f:
        s = tomllib.load(f)
    sp, w = s["species"][0], s["wall"]
    v = float(overrides.get("impact.speed", s["impact"]["speed"]))
    v *= math.cos(math.radians(s["impact"].get("angle_deg", 0.0)))  # normal part
    R, rho = sp["radius"], sp["density"]
    m = 4.0 / 3.0 * math.pi * R ** 3 * rho
    E = reduced_modulus(sp["youngs_modulus"], sp["poisson_ratio"], w["youngs_modulus"], w["poisson_ratio"])
    t_c = 2.86827 * (m * m / (R * E * E * v)) ** 0.2
    a_max = (15 * m * v * v / (16 * E * math.sqrt(R))) ** 0.4
    out = {"t_c": t_c, "alpha_max": a_max, "e": 1.0}
    p_y = sp.get("yield_stress", 0.0)
    if s["model"]["normal"] == "thornton" and p_y > 0:
        a_y = (math.pi * p_y / (2 * E)) ** 2 * R
        F_y = 4.0 / 3.0 * E * math.sqrt(R) * a_y ** 1.5
        V_y = math.sqrt(4 * F_y * a_y / (5 * m))
        x = v / V_y
        if x > 1:
            f = math.sqrt((6 * x * x - 1) / 5)
            out["e"] = math.sqrt(1.2 * math.sqrt(3) * (1 - 1 / (6 * x * x)) / math.sqrt(2 * f + 1))
        out["V_y"] = V_y
    return out


def read_data(path):
    """Box, radii, densities, positions, velocities of a LAMMPS atom_style sphere data file."""
    lo, hi, atoms, vels, sec = [0.0] * 3, [1.0] * 3, {}, {}, None
    with open(path) as f:
        for raw in f:
            line = raw.split("#")[0].strip() if not raw.strip().startswith("Atoms") else raw.strip()
            if not line:
                continue
            w = line.split()
            if len(w) == 4 and w[2].endswith("lo") and w[3].endswith("hi"):
                k = "xyz".index(w[2][0])
                lo[k], hi[k] = float(w[0]), float(w[1])
            elif w[0] in ("Atoms", "Velocities", "Masses"):
                sec = w[0]
            elif sec == "Atoms" and len(w) >= 7:
                atoms[int(w[0])] = [float(v) for v in w[2:7]]  # diameter density x y z
            elif sec == "Velocities" and len(w) >= 7:
                vels[int(w[0])] = [float(v) for v in w[1:7]]
    return lo, hi, atoms, vels


def elastic_energy(path, E, nu):
    """Total energy of an elastic, frictionless Hertz packing in a periodic box from its data file:
    sum 1/2 m v^2 + 1/2 I w^2 (I = 2/5 m r^2) + sum over overlapping pairs (8/15) E* sqrt(R*) a^{5/2},
    E* = E / (2 (1 - nu^2)) (equal materials), minimum image along all three axes."""
    lo, hi, atoms, vels = read_data(path)
    L = [hi[k] - lo[k] for k in range(3)]
    Es = E / (2 * (1 - nu * nu))
    ids = sorted(atoms)
    kin = 0.0
    for i in ids:
        d, rho = atoms[i][0], atoms[i][1]
        r = 0.5 * d
        m = rho * 4.0 / 3.0 * math.pi * r ** 3
        v = vels.get(i, [0.0] * 6)
        kin += 0.5 * m * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2) + 0.5 * 0.4 * m * r * r * (v[3] ** 2 + v[4] ** 2 + v[5] ** 2)
    pot = 0.0
    for a in range(len(ids)):
        ra, xa = 0.5 * atoms[ids[a]][0], atoms[ids[a]][2:5]
        for b in range(a + 1, len(ids)):
            rb, xb = 0.5 * atoms[ids[b]][0], atoms[ids[b]][2:5]
            d2 = 0.0
            for k in range(3):
                dk = xb[k] - xa[k]
                dk -= L[k] * round(dk / L[k])
                d2 += dk * dk
            ov = ra + rb - math.sqrt(d2)
            if ov > 0:
                Rs = ra * rb / (ra + rb)
                pot += 8.0 / 15.0 * Es * math.sqrt(Rs) * ov ** 2.5
    return kin + pot


def write_elastic_gas(dirpath, m=5, r=1e-3, spacing=2.6, vmax=0.2, rho=2500.0, E=1e7, nu=0.3, seed=3):
    """An elastic, frictionless packing that starts without overlaps: m^3 spheres of radius r on a
    lattice of spacing `spacing` r (solid fraction ~0.24), random velocities in [-vmax, vmax], in a
    periodic cube; a box scene reading it. Returns (scene path, initial energy)."""
    rng = random.Random(seed)
    a = spacing * r
    Lb = m * a
    lines = ["LAMMPS data file: elastic frictionless gas for the energy-drift study (bench/accuracy/study.py)", "",
             "%d atoms" % m ** 3, "1 atom types", ""] + ["0 %.17g %slo %shi" % (Lb, c, c) for c in "xyz"] + [
             "", "Atoms # sphere", ""]
    vel = ["", "Velocities", ""]
    n = 0
    for iz in range(m):
        for iy in range(m):
            for ix in range(m):
                n += 1
                x = [(c + 0.5) * a + 0.1 * r * (rng.random() - 0.5) for c in (ix, iy, iz)]
                lines.append("%d 1 %.17g %.17g %.17g %.17g %.17g" % (n, 2 * r, rho, x[0], x[1], x[2]))
                v = [vmax * (2 * rng.random() - 1) for _ in range(3)]
                vel.append("%d %.17g %.17g %.17g 0 0 0" % (n, v[0], v[1], v[2]))
    data = os.path.join(dirpath, "elastic_gas.data")
    with open(data, "w") as f:
        f.write("\n".join(lines + vel) + "\n")
    scene = os.path.join(dirpath, "elastic_gas.toml")
    with open(scene, "w") as f:
        f.write('kind = "box"\n[initial]\nlammps_data = "%s"\n[box]\nperiodic = [true, true, true]\nsteps = 100\n'
                '[run]\ngravity = [0.0, 0.0, 0.0]\nmax_impact_speed = 0.5\nsnapshot_interval = 0\n'
                '[[species]]\nname = "elastic"\nyoungs_modulus = %.17g\npoisson_ratio = %.17g\nfriction = 0.0\n'
                '[model]\nnormal = "hertz"\ntangential = "none"\n' % (data, E, nu))
    return scene, elastic_energy(data, E, nu)


class Runner:
    def __init__(self, args):
        self.args = args
        # Run outputs (HDF5 snapshots) go to a scratch dir outside the repository, removed at the end.
        self.work = tempfile.mkdtemp(prefix="dem_accuracy_")
        self.count = 0
        self.cache = {}

    def run(self, binary, scene, sets, repeats, extract=None):
        """Run `repeats` times; returns (summary of the last run, medians dict) or (None, error).
        `extract(out_dir)`, if given, reads extra numbers from the last run's files into
        summary["extra"] before the output is deleted."""
        key = (binary, scene, tuple(sorted(sets.items())), repeats)
        if key in self.cache:
            return self.cache[key]
        walls, exts, cpus, summ = [], [], [], None
        for r in range(repeats):
            self.count += 1
            out = os.path.join(self.work, "run%03d" % self.count)
            cmd = [binary, "run", os.path.join(ROOT, scene), "--out", out, "--force", "--threads",
                   str(self.args.threads), "--quiet"]
            for k, v in sets.items():
                cmd += ["--set", "%s=%s" % (k, v)]
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            ext = time.perf_counter() - t0
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            if p.returncode != 0:
                msg = (p.stderr.strip().splitlines() or ["exit %d" % p.returncode])[-1]
                print("  refused/failed: %s %s: %s" % (scene, sets, msg), flush=True)
                self.cache[key] = (None, msg)
                return self.cache[key]
            with open(os.path.join(out, "summary.json")) as f:
                summ = json.load(f)
            if extract is not None:
                summ["extra"] = extract(out)
            walls.append(summ["wall_seconds"])
            exts.append(ext)
            cpus.append(cpu)
            shutil.rmtree(out, ignore_errors=True)  # HDF5 snapshots: keep only the numbers
        sim_t = summ.get("simulated_time") or summ["steps"] * summ["dt"]
        wall = statistics.median(walls)
        med = {"wall": wall, "external_wall": statistics.median(exts), "cpu": statistics.median(cpus),
               "steps": summ["steps"], "sim_time": sim_t, "per_step": wall / max(summ["steps"], 1),
               "per_sim_s": wall / sim_t, "repeats": repeats}
        print("  %-28s %-58s %7.2f s  %6d steps" % (os.path.basename(scene), " ".join(
            "%s=%s" % kv for kv in sets.items())[:58], wall, summ["steps"]), flush=True)
        self.cache[key] = (summ, med)
        return self.cache[key]


def rel(a, b):
    return abs(a - b) / abs(b) if b != 0 else abs(a - b)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--dem", default=os.environ.get("DEM", os.path.join(ROOT, "build/openmp/dem")))
    ap.add_argument("--dem-float", default=os.environ.get("DEM_FLOAT", os.path.join(ROOT, "build/float/dem")))
    ap.add_argument("--out", default=os.path.join(ROOT, "results"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--only", default="", help="comma-separated knob groups (dt,skin,reorder,law,float,table,drift)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    q = args.quick
    reps = 1 if q else 3
    only = set(args.only.split(",")) if args.only else None
    R = Runner(args)
    rows = []

    def add(knob, setting, scene, metric, value, med, binary="double", note=""):
        rows.append({"knob": knob, "setting": setting, "precision": binary, "scene": os.path.basename(scene),
                     "error_metric": metric, "error_value": "%.6g" % value,
                     "cost_per_step_s": "%.6g" % med["per_step"], "cost_per_sim_second_s": "%.6g" % med["per_sim_s"],
                     "wall_s": "%.4g" % med["wall"], "external_wall_s": "%.4g" % med["external_wall"],
                     "cpu_s": "%.4g" % med["cpu"], "steps": med["steps"], "repeats": med["repeats"], "note": note})

    def want(g):
        return only is None or g in only

    # Small, short tumbler (full: D = 4 cm, quick: D = 3 cm); snapshots only at start and end.
    tumb = {"tumbler.diameter": "0.04" if not q else "0.03", "tumbler.fill_fraction": "0.35",
            "tumbler.revolutions": "0.03" if not q else "0.005", "run.snapshot_interval": "0"}
    T, TW = "scenes/tumbler.toml", "scenes/tumbler_wet.toml"
    E_EL, E_PL, E_OB = "scenes/impact_plane_elastic.toml", "scenes/impact_plane_plastic.toml", "scenes/impact_oblique.toml"
    dts = [0.05, 0.1, 0.25] if q else [0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4]
    dem, demf = args.dem, args.dem_float

    def tumbler_errors(knob, setting, summ, med, ref, scene=T, binary="double", note=""):
        add(knob, setting, scene, "angle_of_repose_abs_deg",
            abs(summ["dynamic_angle_of_repose_deg"] - ref["dynamic_angle_of_repose_deg"]), med, binary, note)
        add(knob, setting, scene, "kinetic_energy_rel",
            rel(summ["final_kinetic_energy"], ref["final_kinetic_energy"]), med, binary, note)
        add(knob, setting, scene, "intensity_of_segregation_abs",
            abs(summ["final_intensity_of_segregation"] - ref["final_intensity_of_segregation"]), med, binary, note)

    def impact_errors(knob, setting, scene, summ, med, cf, binary="double", note=""):
        if "V_y" not in cf:  # Hertz closed forms hold only for an elastic impact
            # contact_duration is counted in whole steps: its error floor is ~dt/t_c
            note = (note + "; " if note else "") + "dt/t_c=%.3g" % (summ["dt"] / cf["t_c"])
            add(knob, setting, scene, "contact_duration_rel", rel(summ["contact_duration"], cf["t_c"]), med, binary, note)
            add(knob, setting, scene, "max_overlap_rel", rel(summ["max_overlap"], cf["alpha_max"]), med, binary, note)
        add(knob, setting, scene, "restitution_abs", abs(summ["restitution_normal"] - cf["e"]), med, binary, note)

    # Tumbler reference: default laws, dt_fraction 0.05 (reused, not rerun, by the dt loop).
    ref = None
    need_ref = any(want(g) for g in ("dt", "skin", "reorder", "law", "float"))
    if need_ref:
        print("tumbler reference (dt_fraction 0.05)", flush=True)
        ref, _ = R.run(dem, T, dict(tumb, **{"run.dt_fraction": "0.05"}), 1)
        if ref is None:
            sys.exit("reference tumbler run failed")

    if want("dt"):
        print("knob: time step", flush=True)
        for scene in (E_EL, E_PL):
            cf = impact_closed_forms(os.path.join(ROOT, scene), {})
            for f in dts:
                summ, med = R.run(dem, scene, {"run.dt_fraction": f}, reps)
                if summ is None:
                    rows.append({"knob": "dt_fraction", "setting": f, "scene": os.path.basename(scene),
                                 "error_metric": "refused", "note": med})
                    continue
                impact_errors("dt_fraction", f, scene, summ, med, cf)
        for f in dts:
            summ, med = R.run(dem, T, dict(tumb, **{"run.dt_fraction": str(f)}), reps if f != 0.05 else 1)
            if summ is None:
                rows.append({"knob": "dt_fraction", "setting": f, "scene": "tumbler.toml",
                             "error_metric": "refused", "note": med})
                continue
            tumbler_errors("dt_fraction", f, summ, med, ref, note="vs dt_fraction 0.05 (0 at 0.05 by construction)")

    if want("skin"):
        print("knob: neighbour skin", flush=True)
        skins = [0.05, 0.1, 0.4] if q else [0.02, 0.05, 0.1, 0.2, 0.4]
        base, _ = R.run(dem, T, dict(tumb, **{"run.dt_fraction": "0.25", "run.skin": "0.05"}), reps)
        for sk in skins:
            summ, med = R.run(dem, T, dict(tumb, **{"run.dt_fraction": "0.25", "run.skin": sk}), reps)
            if summ is None:
                continue
            tumbler_errors("skin", sk, summ, med, base, note="vs skin 0.05 (the default) at dt 0.25; rebuilds %d" % summ["neighbour_rebuilds"])

    if want("reorder"):
        print("knob: reorder frequency", flush=True)
        ros = [0, 20, 100] if q else [0, 1, 5, 20, 100]
        base, _ = R.run(dem, T, dict(tumb, **{"run.dt_fraction": "0.25", "run.reorder_every": "20"}), reps)
        for ro in ros:
            summ, med = R.run(dem, T, dict(tumb, **{"run.dt_fraction": "0.25", "run.reorder_every": ro}), reps)
            if summ is None:
                continue
            tumbler_errors("reorder_every", ro, summ, med, base, note="vs reorder_every 20 at dt 0.25")

    if want("law"):
        print("knob: contact laws", flush=True)
        laws = [("thornton", "mindlin"), ("hertz", "mindlin"), ("thornton", "linear_coulomb"), ("thornton", "none")]
        if not q:
            laws += [("hertz", "linear_coulomb"), ("hertz", "none")]
        for n, t in laws:
            sets = dict(tumb, **{"run.dt_fraction": "0.25", "model.normal": '"%s"' % n, "model.tangential": '"%s"' % t})
            summ, med = R.run(dem, T, sets, reps)
            if summ is not None:
                tumbler_errors("law", "%s+%s" % (n, t), summ, med, ref, note="vs thornton+mindlin dt 0.05")
        # Impacts: plastic scene (closed form e) with hertz vs thornton; oblique tangential restitution.
        cf = impact_closed_forms(os.path.join(ROOT, E_PL), {})
        for n in ("thornton", "hertz"):
            summ, med = R.run(dem, E_PL, {"model.normal": '"%s"' % n}, reps)
            if summ is not None:
                add("law", "%s+mindlin" % n, E_PL, "restitution_abs_vs_thornton_closed_form",
                    abs(summ["restitution_normal"] - cf["e"]), med)
        oref, _ = R.run(dem, E_OB, {"run.dt_fraction": "0.02"}, 1)
        for t in ("mindlin", "linear_coulomb", "none"):
            summ, med = R.run(dem, E_OB, {"model.tangential": '"%s"' % t}, reps)
            if summ is not None and oref is not None:
                a = summ["restitution_tangential"]["contact_point"]
                b = oref["restitution_tangential"]["contact_point"]
                add("law", "hertz+%s" % t, E_OB, "tangential_restitution_abs_vs_mindlin_dt0.02", abs(a - b), med,
                    note="e_t=%.4f ref %.4f" % (a, b))

    if want("float"):
        print("knob: precision", flush=True)
        if not os.access(demf, os.X_OK):
            print("  no float binary at %s: skipped (cmake --preset float && cmake --build --preset float --target dem)" % demf)
        else:
            for prec, b in (("double", dem), ("float", demf)):
                summ, med = R.run(b, T, dict(tumb, **{"run.dt_fraction": "0.25"}), reps)
                if summ is not None:
                    tumbler_errors("precision", prec, summ, med, ref, binary=prec, note="vs double dt 0.05")
                for scene in (E_EL, E_PL):
                    cf = impact_closed_forms(os.path.join(ROOT, scene), {})
                    summ, med = R.run(b, scene, {}, reps)
                    if summ is not None:
                        impact_errors("precision", prec, scene, summ, med, cf, binary=prec)

    if want("table"):
        print("knob: capillary table points", flush=True)
        wet = dict(tumb, **{"run.dt_fraction": "0.25"})
        tps = [16, 64, 128] if q else [16, 32, 64, 128]
        wref, _ = R.run(dem, TW, dict(wet, **{"capillary.table_points": "128"}), reps)
        quoted = {16: "1.1e-3..2.7e-3", 32: "1.3e-4..5.3e-4", 64: "5.7e-6..9.5e-5", 128: "4.4e-7..3.3e-5"}
        for tp in tps:
            summ, med = R.run(dem, TW, dict(wet, **{"capillary.table_points": tp}), reps)
            if summ is None or wref is None:
                continue
            tumbler_errors("table_points", tp, summ, med, wref, scene=TW,
                           note="vs 128 points; F(S) interpolation error vs direct solution %s (docs/cohesion-capillary.md)" % quoted[tp])

    if want("drift"):
        # Energy drift of an elastic, frictionless packing: total energy (kinetic + Hertz elastic,
        # from final.data) after the same simulated time, against the initial energy (all kinetic:
        # no overlaps at the start). Velocity Verlet is symplectic: the error is bounded and ~dt^2
        # for a smooth force; Hertz's alpha^{3/2} is not smooth at contact onset, which is what
        # the finite step pays for.
        print("knob: energy drift (elastic frictionless packing)", flush=True)
        gas, E0 = write_elastic_gas(R.work)
        E_gas, nu_gas, r_gas, rho_gas = 1e7, 0.3, 1e-3, 2500.0
        G = E_gas / (2 * (1 + nu_gas))
        dt_R = math.pi * r_gas * math.sqrt(rho_gas / G) / (0.1631 * nu_gas + 0.8766)
        T_sim = 0.05 if q else 0.2
        final = lambda out: elastic_energy(os.path.join(out, "final.data"), E_gas, nu_gas)
        for prec, b, fs in (("double", dem, dts), ("float", demf, [0.2])):
            if prec == "float" and not os.path.exists(b):
                continue
            for f in fs:
                steps = max(1, int(round(T_sim / (f * dt_R))))
                summ, med = R.run(b, gas, {"run.dt_fraction": f, "box.steps": steps}, reps, extract=final)
                if summ is None:
                    rows.append({"knob": "energy_drift", "setting": f, "precision": prec, "scene": "elastic_gas.toml",
                                 "error_metric": "refused", "note": med})
                    continue
                add("energy_drift", f, gas, "energy_drift_rel", rel(summ["extra"], E0), med, prec,
                    note="|E(T) - E(0)|/E(0), T = %.3g s, %d steps, 125 spheres, Hertz frictionless; E0 = %.6g J" % (
                        steps * summ["dt"], steps, E0))

    path = os.path.join(args.out, "accuracy.csv")
    fields = ["knob", "setting", "precision", "scene", "error_metric", "error_value", "cost_per_step_s",
              "cost_per_sim_second_s", "wall_s", "external_wall_s", "cpu_s", "steps", "repeats", "note"]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in fields})
    with open(os.path.join(args.out, "accuracy_table.md"), "w") as f:  # for docs/accuracy.md
        f.write("| knob | setting | prec | scene | metric | error | wall/step [s] | wall/sim s [s] | cpu [s] |\n")
        f.write("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n")
        for r in rows:
            f.write("| %s |\n" % " | ".join(str(r.get(k, "")) for k in (
                "knob", "setting", "precision", "scene", "error_metric", "error_value", "cost_per_step_s",
                "cost_per_sim_second_s", "cpu_s")))
    shutil.rmtree(R.work, ignore_errors=True)
    print("wrote %s (%d rows, %d runs)" % (path, len(rows), R.count))


if __name__ == "__main__":
    main()
