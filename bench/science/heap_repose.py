#!/usr/bin/env python3
"""A poured heap's angle of repose against the rolling-friction coefficient mu_r (issue 13), for the
two rolling laws of docs/rolling-resistance.md: `constant_torque` (Ai et al.'s model A) and `epsd`
(model C, rolling_damping 0.3).

    bench/science/heap_repose.py [--quick] [--fresh] [--dem PATH] [--figure PATH] [--runs DIR] [--out DIR]
                                 [--laws constant_torque,epsd] [--mu-r 0,0.05,0.1,0.2,0.4] [--seed 1]

Set-up (scene template scenes/heap/heap.toml, `kind = "box"`; the script writes the LAMMPS data files):
a quasi-2-D heap, periodic along z over DEPTH = 8 mm (4 mean diameters), a flat floor at y = 0 and
plane walls at x = +-X_WALL = +-0.15 m, all of the grains' material: sliding friction 0.5 and the same
rolling friction as the grains (the pair value is the mean of the two, so the floor-grain pair has mu_r
too). Soft glass-like spheres (E = 5e7 Pa as scenes/tumbler.toml, density 2500 kg/m^3, radii uniform in
1 mm +- 10 %), Thornton + Mindlin (yield stress 5e5 Pa: Thornton's yield velocity ~8 mm/s, so landings
and avalanches dissipate), dt = 6.5 us (0.19 of the Rayleigh step of a 0.9 mm sphere). The heaps with
mu_r > 0 stay within +-65 mm; at mu_r = 0 the spheres that reach the foot roll on along the flat floor
(nothing resists their rolling) to the walls and back: the floor is not a remedy there, see below.

Pouring: the heap is built from `batches` batches of particles (a pour from a low, wide funnel, not a
column collapse). Each batch is a loose jittered lattice of particles at rest, `batch_width` wide
(centred on x = 0), its bottom 2 mm above the heap's highest point within that width, so it lands at
<= ~0.6 m/s; it runs `batch_time` of simulated time, and its final.data (positions, velocities, angular
velocities) plus the next batch start the next run. What a restart loses: the contact history (the
Mindlin and EPSD springs start from zero), so each batch is also a small perturbation of the heap
beneath. The last batch runs on as the settling run, which keeps its history (its extensions resume from
its checkpoint, `settle` at a time), until at rest: the kinetic energy of the heap body (the particles
above the floor layer, centre higher than 2 R0: spheres rolling along the floor are left out) below
REST_RATIO = 1e-5 x N m g d (an rms speed of ~0.6 mm/s) and the angle changed by less than
ANGLE_TOL = 0.5 deg over the last segment; or at `max_settle` after the last batch's release, and the row
then says at_rest = False (settle_s: the simulated time from the last batch's release to the end).

Angle (from the settled run's final.data): the surface profile is the highest particle top per x bin
of one mean diameter (a particle's disc seen from the side, projected over the periodic depth: in a bin
its highest point within the bin). The heap's height H is the highest bin; each flank (the bins left and
right of the highest one) is fitted by a least-squares line over the bins with 0.2 H <= h <= 0.8 H (at
least MIN_BINS of them, else that flank has no angle). Angle of a flank = atan |slope|, its standard
error sigma from the fit's slope error. The heap's angle is the mean of the two flanks; its uncertainty
u = sqrt(((left - right)/2)^2 + (sigma_l^2 + sigma_r^2)/4): the two flanks' disagreement (a realisation's
spread) and the fits' errors.

Claim checked in the full study (printed PASS/FAIL per law): the angle at the largest mu_r exceeds the
angle at mu_r = 0 by more than the combined uncertainty sqrt(u_0^2 + u_max^2); the script also says
whether the rise is monotone. mu_r = 0 is one run (`model.rolling = "none"`, the same physics as either
law at mu_r = 0), the baseline of both laws.

Outputs in --out (default docs/science/heap; quick: <runs>/results): heap.csv (one row per run), heap.md
(the table), heap.png (angle against mu_r per law, error bars +-u; dem_figure), side_views.png (the
settled heaps, dem_figure montage of side_<case>.png, drawn here: discs shaded by depth, the profile in
red, the two fitted lines in blue), profile_<case>.csv (the profile), timing.json. Runs go to --runs
(default runs/science/heap, not committed). A case whose result row exists in <runs>/<case>/result.json
is not run again; an interrupted case is run again from its first batch (--fresh deletes all runs
first). --seed changes the random lattice jitter and radii (a second realisation of every heap).

Every run uses one thread (OMP_NUM_THREADS=1, OMP_PROC_BIND=false), one run at a time.

--quick: 240 particles in 3 batches, mu_r 0 and 0.4 (both laws), a short settle: a smoke test of
the whole path (data files, runs, resume, measurement, CSV, PNGs; CI); its angles mean nothing. The
script exits non-zero when a run fails, a value is missing or a figure was not written (quick and full),
and, in the full study, when the claim fails.
"""
import argparse
import csv
import json
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENE = os.path.join(ROOT, "scenes", "heap", "heap.toml")
NAN = float("nan")

R0, POLY, DENSITY = 1.0e-3, 0.10, 2500.0  # mean radius [m], radii uniform in R0 (1 +- POLY), kg/m^3
DEPTH = 8.0e-3                            # periodic z [m]: 4 mean diameters
X_WALL = 0.15                              # plane walls at x = +-X_WALL [m]
Y_TOP = 0.20                               # top wall [m] (never reached)
DT = 6.5e-6                                # run.dt [s] (0.19 of the Rayleigh step of a 0.9 mm sphere)
G = 9.81
REST_RATIO = 1e-5                          # at rest: heap body's KE < REST_RATIO * N m g d (rms ~0.6 mm/s)
ANGLE_TOL = 0.5                            # ... and the angle changed by less than this [deg] over a segment
MIN_BINS = 3

FULL = {"particles": 1500, "batches": 10, "batch_width": 0.020, "batch_time": 0.15, "settle": 0.3,
        "max_settle": 1.8, "laws": ["constant_torque", "epsd"], "mu_r": [0.0, 0.05, 0.1, 0.2, 0.4]}
QUICK = {"particles": 240, "batches": 3, "batch_width": 0.016, "batch_time": 0.05, "settle": 0.03,
         "max_settle": 0.12, "laws": ["constant_torque", "epsd"], "mu_r": [0.0, 0.4]}


# ---------------------------------------------------------------------------------------------------
# LAMMPS data files (atom_style sphere; docs/scene-format.md [initial])

def batch_atoms(n, width, y_bottom, rng, xc=0.0):
    """n particles at rest on a jittered lattice, `width` wide (centred on xc), DEPTH deep, from
    y_bottom up; lattice spacing 1.1 largest diameters (a loose cloud), no overlaps."""
    dmax = 2 * R0 * (1 + POLY)
    a = 1.1 * dmax
    nz = max(1, int(DEPTH // a))
    az = DEPTH / nz
    nx = max(1, int(width // a))
    ax = width / nx
    out, layer = [], 0
    while len(out) < n:
        for iz in range(nz):
            for ix in range(nx):
                if len(out) == n:
                    break
                r = R0 * (1 + rng.uniform(-POLY, POLY))
                room = [0.5 * (s - 2 * r) for s in (ax, a, az)]  # jitter that keeps neighbours apart
                x = xc - 0.5 * width + (ix + 0.5) * ax + rng.uniform(-1, 1) * room[0]
                y = y_bottom + (layer + 0.5) * a + rng.uniform(-1, 1) * room[1]
                z = (iz + 0.5) * az + rng.uniform(-1, 1) * room[2]
                out.append({"r": r, "rho": DENSITY, "x": [x, y, z], "v": [0.0] * 3, "w": [0.0] * 3})
        layer += 1
    return out


def write_data(path, atoms, title):
    with open(path, "w") as f:
        f.write("%s\n\n%d atoms\n1 atom types\n\n" % (title, len(atoms)))
        for k, (lo, hi) in enumerate([(-X_WALL, X_WALL), (0.0, Y_TOP), (0.0, DEPTH)]):
            f.write("%.17g %.17g %slo %shi\n" % (lo, hi, "xyz"[k], "xyz"[k]))
        f.write("\nAtoms # sphere\n\n")
        for i, a in enumerate(atoms):
            f.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n" % ((i + 1, 2 * a["r"], a["rho"]) + tuple(a["x"])))
        f.write("\nVelocities\n\n")
        for i, a in enumerate(atoms):
            f.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % ((i + 1,) + tuple(a["v"]) + tuple(a["w"])))


def read_data(path):
    """The atoms of a final.data (id order), with velocities when the file has them."""
    atoms, vel, section = {}, {}, None
    for line in open(path):
        t = line.split("#")[0].split()
        if not t:
            continue
        if t[0][0].isalpha():
            section = t[0]
            continue
        if section == "Atoms" and len(t) >= 7:
            atoms[int(t[0])] = {"r": 0.5 * float(t[2]), "rho": float(t[3]), "x": [float(c) for c in t[4:7]]}
        elif section == "Velocities" and len(t) == 7:
            vel[int(t[0])] = [float(c) for c in t[1:7]]
    out = []
    for i in sorted(atoms):
        a = atoms[i]
        v = vel.get(i, [0.0] * 6)
        a["v"], a["w"] = v[:3], v[3:]
        out.append(a)
    return out


# ---------------------------------------------------------------------------------------------------
# Measurement

def profile(atoms, bin_width):
    """(bin centres, highest particle top per bin): a disc of centre (x, y), radius r reaches
    y + sqrt(r^2 - dx^2) at dx from its centre; per bin the highest point of any disc within it."""
    prof = {}
    for a in atoms:
        x, y, r = a["x"][0], a["x"][1], a["r"]
        for b in range(int(math.floor((x - r) / bin_width)), int(math.floor((x + r) / bin_width)) + 1):
            lo, hi = b * bin_width, (b + 1) * bin_width
            dx = 0.0 if lo <= x <= hi else min(abs(x - lo), abs(x - hi))
            if dx < r:
                prof[b] = max(prof.get(b, 0.0), y + math.sqrt(r * r - dx * dx))
    if not prof:
        return [], []
    bins = range(min(prof), max(prof) + 1)
    return [(b + 0.5) * bin_width for b in bins], [prof.get(b, 0.0) for b in bins]


def fit_line(xs, ys):
    """Least squares y = a + b x: (a, b, standard error of b); b's error NaN with fewer than 3 points."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    if n < 3:
        return a, b, NAN
    rss = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys))
    return a, b, math.sqrt(rss / (n - 2) / sxx)


def measure(atoms):
    """The angle of repose of a settled heap (see the module's docstring)."""
    d = 2 * sum(a["r"] for a in atoms) / len(atoms)
    xs, hs = profile(atoms, d)
    H = max(hs)
    k_top = hs.index(H)
    res = {"height_m": H, "apex_x_m": xs[k_top], "bin_m": d, "profile": (xs, hs), "fits": {}}
    for side, idx in (("left", range(0, k_top)), ("right", range(k_top + 1, len(xs)))):
        sel = [k for k in idx if 0.2 * H <= hs[k] <= 0.8 * H]
        if len(sel) < MIN_BINS:
            res[side], res[side + "_sigma"], res[side + "_bins"] = NAN, NAN, len(sel)
            continue
        a, b, se = fit_line([xs[k] for k in sel], [hs[k] for k in sel])
        res[side] = math.degrees(math.atan(abs(b)))
        res[side + "_sigma"] = math.degrees(se / (1 + b * b))
        res[side + "_bins"] = len(sel)
        res["fits"][side] = (a, b, xs[sel[0]], xs[sel[-1]])
    L, R = res["left"], res["right"]
    res["angle_deg"] = 0.5 * (L + R)
    res["uncertainty_deg"] = math.sqrt((0.5 * (L - R)) ** 2 + 0.25 * (res["left_sigma"] ** 2 + res["right_sigma"] ** 2))
    return res


# ---------------------------------------------------------------------------------------------------
# Side view (a PNG written with zlib only: no imaging library on the machines this runs on)

def png_write(path, w, h, rgb):
    raw = b"".join(b"\x00" + bytes(rgb[y * w * 3:(y + 1) * w * 3]) for y in range(h))

    def chunk(tag, data):
        c = tag + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def side_view(path, atoms, meas, x_range, y_max, px_per_m=8000.0):
    """The heap from the side (+z towards the viewer): discs shaded by depth (far ones darker), the
    surface profile in red, the fitted flanks in blue, the floor in black."""
    x0, x1 = x_range
    w, h = int((x1 - x0) * px_per_m), int(y_max * px_per_m)
    img = bytearray([255] * (w * h * 3))

    def put(px, py, c):
        if 0 <= px < w and 0 <= py < h:
            k = 3 * (py * w + px)
            img[k:k + 3] = bytes(c)
    for a in sorted(atoms, key=lambda a: a["x"][2]):
        cx, cy, r = (a["x"][0] - x0) * px_per_m, (y_max - a["x"][1]) * px_per_m, a["r"] * px_per_m
        s = 0.55 + 0.45 * (a["x"][2] / DEPTH)
        col = (int(200 * s), int(170 * s), int(90 * s))
        for py in range(int(cy - r), int(cy + r) + 1):
            for px in range(int(cx - r), int(cx + r) + 1):
                if (px + 0.5 - cx) ** 2 + (py + 0.5 - cy) ** 2 <= r * r:
                    put(px, py, col)

    def line(xa, ya, xb, yb, c, thick=1):
        n = int(max(abs(xb - xa), abs(yb - ya)) * px_per_m) + 1
        for i in range(n + 1):
            t = i / n
            px = int((xa + t * (xb - xa) - x0) * px_per_m)
            py = int((y_max - (ya + t * (yb - ya))) * px_per_m)
            for dx in range(-thick + 1, thick):
                for dy in range(-thick + 1, thick):
                    put(px + dx, py + dy, c)
    xs, hs = meas["profile"]
    bw = meas["bin_m"]
    for x, y in zip(xs, hs):
        line(x - 0.5 * bw, y, x + 0.5 * bw, y, (220, 30, 30))
    for a_, b_, xa, xb in meas["fits"].values():
        line(xa - bw, a_ + b_ * (xa - bw), xb + bw, a_ + b_ * (xb + bw), (30, 60, 230), 2)
    line(x0, 0.0, x1, 0.0, (0, 0, 0), 2)
    png_write(path, w, h, img)


# ---------------------------------------------------------------------------------------------------
# Runs

def dem_run(dem, args, log):
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false")
    cmd = [dem, "run", "--threads", "1", "--quiet", "--force"] + args
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    with open(log, "a") as f:
        f.write("$ %s\n%s%s(exit %d, %.1f s)\n" % (" ".join(cmd), r.stdout, r.stderr, r.returncode, time.time() - t0))
    if r.returncode != 0:
        raise RuntimeError("%s exited %d:\n%s" % (" ".join(cmd), r.returncode, r.stderr[-2000:]))
    return time.time() - t0


def case_sets(law, mu_r):
    rolling = "none" if mu_r == 0 else law
    return ["--set", 'model.rolling="%s"' % rolling, "--set", "species.0.rolling_friction=%g" % mu_r,
            "--set", "wall.rolling_friction=%g" % mu_r, "--set", "run.dt=%g" % DT]


def body_energy(atoms):
    """Kinetic energy [J] of the particles above the floor layer (centre higher than 2 R0): the heap
    body. Spheres rolling away on the floor are left out; at mu_r = 0 they roll on without loss."""
    e = 0.0
    for a in atoms:
        if a["x"][1] > 2 * R0:
            m = a["rho"] * 4 / 3 * math.pi * a["r"] ** 3
            e += 0.5 * m * sum(v * v for v in a["v"]) + 0.2 * m * a["r"] ** 2 * sum(w * w for w in a["w"])
    return e


def steps_of(t):
    return max(1, int(round(t / DT)))


def run_case(dem, runs, case, law, mu_r, cfg, seed):
    """Pour the heap batch by batch, settle it, measure it; returns the result row."""
    d = os.path.join(runs, case)
    done = os.path.join(d, "result.json")
    if os.path.exists(done):
        return json.load(open(done)), "done before"
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    log = os.path.join(d, "log.txt")
    rng = random.Random(seed)
    sets = case_sets(law, mu_r)
    wall, steps, atoms = 0.0, 0, []
    n_b = cfg["particles"] // cfg["batches"]
    S = steps_of(cfg["settle"])
    last_steps = S * (-(-steps_of(cfg["batch_time"]) // S)) + S
    for k in range(cfg["batches"]):
        n = n_b if k < cfg["batches"] - 1 else cfg["particles"] - n_b * (cfg["batches"] - 1)
        near = [a["x"][1] + a["r"] for a in atoms if abs(a["x"][0]) < 0.5 * cfg["batch_width"] + R0]
        y_bottom = (max(near) if near else 0.0) + 2 * R0
        atoms = atoms + batch_atoms(n, cfg["batch_width"], y_bottom, rng)
        data = os.path.join(d, "batch_%02d.data" % k)
        write_data(data, atoms, "heap_repose.py: %s, batch %d of %d (%d + %d particles)" % (
            case, k + 1, cfg["batches"], len(atoms) - n, n))
        last = k == cfg["batches"] - 1
        # The last batch runs on as the settling run: a whole number of settle segments of S steps,
        # with a checkpoint at the end of each (the extensions resume from it).
        n_steps = last_steps if last else steps_of(cfg["batch_time"])
        out = os.path.join(d, "settle" if last else "batch_%02d" % k)
        extra = ["--set", "run.checkpoint_interval=%.17g" % (S * DT)] if last else []
        wall += dem_run(dem, [SCENE, "--out", out, "--set", 'initial.lammps_data="%s"' % os.path.abspath(data),
                              "--set", "box.steps=%d" % n_steps] + sets + extra, log)
        steps += n_steps
        if not last:
            atoms = read_data(os.path.join(out, "final.data"))
            shutil.rmtree(os.path.join(out, "snapshots"), ignore_errors=True)
    # Settle until at rest: extend the last run from its checkpoint (history kept) by `settle` at a time
    # until the heap body's kinetic energy is small and the angle stopped changing (see the docstring).
    seg, settled, prev, total = os.path.join(d, "settle"), last_steps * DT, NAN, last_steps
    n_ext = 0
    mass = sum(DENSITY * 4 / 3 * math.pi * a["r"] ** 3 for a in atoms)
    scale = mass * G * 2 * R0
    while True:
        final = read_data(os.path.join(seg, "final.data"))
        m = measure(final)
        body = body_energy(final) / scale
        change = abs(m["angle_deg"] - prev)
        at_rest = body < REST_RATIO and change < ANGLE_TOL
        if at_rest or settled >= cfg["max_settle"] - 0.5 * S * DT:
            break
        prev = m["angle_deg"]
        total += S
        n_ext += 1
        nxt = os.path.join(d, "settle_%d" % n_ext)
        wall += dem_run(dem, ["--resume", os.path.join(seg, "checkpoint.h5"), "--out", nxt,
                              "--set", "box.steps=%d" % total], log)
        steps += S
        settled += S * DT
        seg = nxt
    ke = json.load(open(os.path.join(seg, "summary.json")))["final_kinetic_energy"]
    row = {"case": case, "law": "none" if mu_r == 0 else law, "mu_r": mu_r, "angle_deg": m["angle_deg"],
           "left_deg": m["left"], "right_deg": m["right"], "uncertainty_deg": m["uncertainty_deg"],
           "left_sigma_deg": m["left_sigma"], "right_sigma_deg": m["right_sigma"],
           "left_bins": m["left_bins"], "right_bins": m["right_bins"], "height_m": m["height_m"],
           "apex_x_m": m["apex_x_m"], "particles": len(final), "batches": cfg["batches"], "steps": steps,
           "simulated_s": steps * DT, "settle_s": settled, "kinetic_energy_J": ke, "ke_ratio": ke / scale,
           "body_ke_ratio": body, "angle_change_deg": change, "at_rest": at_rest, "x_extent_m": [min(a["x"][0] for a in final), max(a["x"][0] for a in final)],
           "wall_seconds": wall, "final_data": os.path.relpath(os.path.join(seg, "final.data"), runs)}
    json.dump(row, open(done, "w"), indent=1)
    return row, "ran"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--fresh", action="store_true", help="delete the runs directory first")
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "openmp", "dem"))
    ap.add_argument("--figure", default=None, help="dem_figure binary (default: next to --dem)")
    ap.add_argument("--runs", default=None)
    ap.add_argument("--out", default=None)
    ap.add_argument("--laws", default=None, help="comma-separated (default: constant_torque,epsd; quick: epsd)")
    ap.add_argument("--mu-r", default=None, help="comma-separated (default 0,0.05,0.1,0.2,0.4; quick 0,0.4)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    cfg = dict(QUICK if a.quick else FULL)
    if a.laws:
        cfg["laws"] = a.laws.split(",")
    if a.mu_r:
        cfg["mu_r"] = [float(v) for v in a.mu_r.split(",")]
    runs = a.runs or os.path.join(ROOT, "runs", "science", "heap_quick" if a.quick else "heap")
    out = a.out or (os.path.join(runs, "results") if a.quick else os.path.join(ROOT, "docs", "science", "heap"))
    fig = a.figure or os.path.join(os.path.dirname(os.path.abspath(a.dem)), "dem_figure")
    if a.fresh and os.path.isdir(runs):
        shutil.rmtree(runs)
    os.makedirs(runs, exist_ok=True)
    os.makedirs(out, exist_ok=True)
    cases = []  # (case, law, mu_r)
    if 0.0 in cfg["mu_r"]:
        cases.append(("none_0", "none", 0.0))
    cases += [("%s_%g" % (law, m), law, m) for law in cfg["laws"] for m in cfg["mu_r"] if m != 0]
    t_start = time.time()
    print("# %s: %d cases, %d particles in %d batches each, runs in %s" % (
        time.strftime("%FT%TZ", time.gmtime()), len(cases), cfg["particles"], cfg["batches"], runs), flush=True)
    rows, failed = {}, []
    for case, law, m in cases:
        try:
            row, how = run_case(a.dem, runs, case, law, m, cfg, a.seed)
            rows[case] = row
            print("  %-20s %s: angle %.1f deg (left %.1f, right %.1f) +- %.1f, H %.1f mm, KE/(N m g d) %.1e, "
                  "%d steps, %.0f s" % (case, how, row["angle_deg"], row["left_deg"], row["right_deg"],
                                        row["uncertainty_deg"], 1e3 * row["height_m"], row["ke_ratio"],
                                        row["steps"], row["wall_seconds"]), flush=True)
        except (RuntimeError, OSError, ValueError, KeyError, ZeroDivisionError) as e:
            failed.append(case)
            print("  FAILED %s: %s" % (case, e), file=sys.stderr, flush=True)
    study_wall = time.time() - t_start

    cols = ["law", "mu_r", "angle_deg", "left_deg", "right_deg", "uncertainty_deg", "left_sigma_deg",
            "right_sigma_deg", "left_bins", "right_bins", "height_m", "particles", "batches", "steps",
            "simulated_s", "settle_s", "kinetic_energy_J", "ke_ratio", "body_ke_ratio", "angle_change_deg", "at_rest",
            "x_min_m", "x_max_m", "wall_seconds"]
    ordered = [rows[c] for c, _, _ in cases if c in rows]
    for r in ordered:
        r["x_min_m"], r["x_max_m"] = r["x_extent_m"]
    with open(os.path.join(out, "heap.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in ordered:
            w.writerow([("%.6g" % r[k]) if isinstance(r[k], float) else r[k] for k in cols])

    # Per law: the curve (with the shared mu_r = 0 baseline) and its error bars, for dem_figure (a NaN
    # row breaks a line: each bar is its own segment).
    # The laws are drawn side by side, shifted by +-OFFSET along mu_r so that their bars do not overlap
    # (the CSV's mu_r column is the true value, plot_x the shifted one).
    curves = {}
    offset = 0.003 if len(cfg["laws"]) > 1 else 0.0
    for i, law in enumerate(cfg["laws"]):
        pts = sorted([(r["mu_r"], r) for r in ordered if r["law"] in (law, "none")], key=lambda p: p[0])
        curves[law] = pts
        with open(os.path.join(out, "curve_%s.csv" % law), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["mu_r", "plot_x", "angle_deg", "bar_x", "bar_y"])
            for mu, r in pts:
                x, y, u = mu + offset * (2 * i - 1 if offset else 0), r["angle_deg"], r["uncertainty_deg"]
                cap = 0.004
                for bx, by in ((x, y), (x, y - u), (x, y + u), (x, ""), (x - cap, y - u), (x + cap, y - u),
                               (x, ""), (x - cap, y + u), (x + cap, y + u), (x, "")):
                    w.writerow([mu, x, y, bx, by])
    # Settled heaps from the side, on a common scale.
    views, pics = [], {}
    finals = {}
    for r in ordered:
        finals[r["case"]] = read_data(os.path.join(runs, r["final_data"]))
    if finals:
        xlo = min(min(a["x"][0] - a["r"] for a in at) for at in finals.values())
        xhi = max(max(a["x"][0] + a["r"] for a in at) for at in finals.values())
        ytop = max(max(a["x"][1] + a["r"] for a in at) for at in finals.values())
        half = max(abs(xlo), abs(xhi)) + 2 * R0
        # The view spans the heaps (the bins above 0.1 H, 1.3 x the widest), not the spheres that rolled
        # away along the floor, so the heaps keep a useful scale.
        feet = []
        for at in finals.values():
            m = measure(at)
            feet += [abs(x) for x, h in zip(*m["profile"]) if h >= 0.1 * m["height_m"]]
        half = min(half, 1.3 * max(feet))
        for r in ordered:
            m = measure(finals[r["case"]])
            with open(os.path.join(out, "profile_%s.csv" % r["case"]), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["x_m", "top_m"])
                w.writerows(zip(*m["profile"]))
            p = os.path.join(out, "side_%s.png" % r["case"])
            side_view(p, finals[r["case"]], m, (-half, half), ytop + 2 * R0,
                      px_per_m=700.0 / (2 * half))
            pics[r["case"]] = p
        # Rows: mu_r; columns: the laws (the mu_r = 0 heap, without a rolling law, heads every column).
        for m_ in sorted(set(r["mu_r"] for r in ordered)):
            for law in cfg["laws"]:
                r = next((r for r in ordered if r["mu_r"] == m_ and r["law"] in (law, "none")), None)
                if r:
                    views.append("%s, mu_r %g: %.1f +- %.1f deg=%s" % (
                        law if r["law"] != "none" else "no rolling law", m_, r["angle_deg"], r["uncertainty_deg"], pics[r["case"]]))

    verdicts = []
    with open(os.path.join(out, "heap.md"), "w") as f:
        f.write("| rolling law | mu_r | angle [deg] | left | right | u [deg] | height [mm] | particles | steps "
                "| settled [s] | body KE / (N m g d) | last change [deg] | wall [s] |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in ordered:
            f.write("| %s | %g | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %d | %.2f | %.0e | %.2f%s | %.0f |\n" % (
                r["law"], r["mu_r"], r["angle_deg"], r["left_deg"], r["right_deg"], r["uncertainty_deg"],
                1e3 * r["height_m"], r["particles"], r["steps"], r["settle_s"], r["body_ke_ratio"],
                r["angle_change_deg"], "" if r["at_rest"] else " (not at rest)", r["wall_seconds"]))
        for law, pts in curves.items():
            if len(pts) < 2 or pts[0][0] != 0:
                verdicts.append((law, None, "no mu_r = 0 baseline or no other mu_r"))
                continue
            r0, rm = pts[0][1], pts[-1][1]
            diff = rm["angle_deg"] - r0["angle_deg"]
            comb = math.hypot(r0["uncertainty_deg"], rm["uncertainty_deg"])
            ok = diff > comb
            ang = [p[1]["angle_deg"] for p in pts]
            mono = all(b > a_ for a_, b in zip(ang, ang[1:]))
            line = ("%s: angle(mu_r=%g) - angle(0) = %.1f - %.1f = %+.1f deg, combined uncertainty %.1f: %s; rise %s"
                    % (law, pts[-1][0], rm["angle_deg"], r0["angle_deg"], diff, comb, "PASS" if ok else "FAIL",
                       "monotone" if mono else "not monotone (%s)" % ", ".join("%.1f" % v for v in ang)))
            verdicts.append((law, ok, line))
        f.write("\n" + "\n".join("- " + v[2] for v in verdicts) + "\n")
    json.dump({"study_wall_seconds_this_invocation": study_wall,
               "sum_of_case_wall_seconds": sum(r["wall_seconds"] for r in ordered), "config": cfg, "dt": DT,
               "machine": "%s, %d cores" % (os.uname().nodename, os.cpu_count()),
               "cases": {r["case"]: {k: r[k] for k in ("wall_seconds", "steps", "particles", "x_extent_m")} for r in ordered}},
              open(os.path.join(out, "timing.json"), "w"), indent=1)

    figs = []
    if os.access(fig, os.X_OK) and ordered:
        series = []
        for law in curves:
            cv = os.path.join(out, "curve_%s.csv" % law)
            series += ["%s=%s:plot_x:angle_deg" % (law, cv), "%s +-u=%s:bar_x:bar_y" % (law, cv)]
        subprocess.run([fig, "xy", os.path.join(out, "heap.png"), "--title",
                        "Poured quasi-2-D heap: angle of repose against rolling friction (%d particles)" % cfg["particles"],
                        "--xlabel", "rolling friction mu_r (grains and floor)" + (
                            "; the laws shifted by -+%g for legibility" % offset if offset else ""), "--ylabel", "angle of repose [deg]"] + series,
                       check=True, capture_output=True)
        subprocess.run([fig, "montage", os.path.join(out, "side_views.png"), "--columns", str(len(cfg["laws"])), "--tile-width", "700",
                        "--title", "Settled heaps (side view; red: profile, blue: flank fits)"] + views,
                       check=True, capture_output=True)
        figs = ["heap.png", "side_views.png"]
    elif not os.access(fig, os.X_OK):
        print("heap_repose: no dem_figure at %s: no heap.png / side_views.png" % fig, file=sys.stderr)
    print(open(os.path.join(out, "heap.md")).read())
    print("# study wall time (this invocation): %.0f s; results in %s" % (study_wall, out))

    missing = [c for c, _, _ in cases if c not in rows]
    missing += [c for c, r in rows.items() if not math.isfinite(r["angle_deg"]) or not math.isfinite(r["uncertainty_deg"])]
    missing += [p for p in ["heap.csv", "heap.md"] + figs + ["side_%s.png" % c for c in rows]
                if not os.path.exists(os.path.join(out, p))]
    if not os.access(fig, os.X_OK):
        missing.append("dem_figure")
    if failed or missing:
        print("heap_repose: FAILED runs: %s; missing: %s" % (", ".join(failed) or "-", ", ".join(missing) or "-"),
              file=sys.stderr)
        sys.exit(1)
    if not a.quick and any(v[1] is not True for v in verdicts):
        print("heap_repose: the claim FAILED for %s" % ", ".join(v[0] for v in verdicts if v[1] is not True),
              file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
