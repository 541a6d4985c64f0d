#!/usr/bin/env python3
"""Helpers of bench/peers/run_peers.sh (python3 stdlib only): scene generation, peer input
scripts, log parsing, the physics check and the tables. Subcommands:

  drum-init   loose lattice in the lower part of a z drum (input of the LAMMPS settling run)
  drum-spin   settled data file -> the drum case's start: solid-body rotation omega about +z
  input       LAMMPS / LIGGGHTS input script of one run (stdout)
  scene       our engine's scene TOML of one run (stdout)
  parse       one run's output (a LAMMPS/LIGGGHTS log, or our run directory) -> JSON line
  datastats   KE, angular momentum about z, centre of mass of a data file -> JSON line
  report      results.jsonl -> table.md + results.csv (medians), check section

One material everywhere (MATERIAL below); every number of a run is in its input script.
"""
import argparse
import csv
import json
import math
import os
import re
import statistics
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_bed import write_data  # noqa: E402

# ---------------------------------------------------------------------------------------------
# The one material and the mapping to each code's parameters.
MATERIAL = dict(E=5e7, nu=0.3, mu=0.5, rho=2500.0, d=2e-3)
DT = 5e-6           # s; Rayleigh step of the smallest bed sphere (r = 0.98 mm) is 3.8e-5 s
SKIN = 0.1 * MATERIAL["d"]  # 2e-4 m
GRAVITY = 9.81      # drum: along -y; settled bed: along -z (periodic bed: none)


def moduli(m=MATERIAL):
    E, nu = m["E"], m["nu"]
    G = E / (2 * (1 + nu))
    E_star = 1.0 / (2 * (1 - nu * nu) / E)   # same material both sides
    G_star = 1.0 / (2 * (2 - nu) / G)
    return E_star, G_star


def lammps_kn_kt():
    """gran/hertz/history: Fn = Kn delta sqrt(delta R*), Ft = Kt sqrt(delta R*) * shear."""
    E_star, G_star = moduli()
    return 4.0 / 3.0 * E_star, 8.0 * G_star


# ---------------------------------------------------------------------------------------------
# data files

def read_data(path):
    """Minimal reader for the files written here and by LAMMPS/LIGGGHTS write_data (sphere)."""
    lo, hi = [0.0] * 3, [0.0] * 3
    atoms, vel = {}, {}
    section = None
    with open(path) as f:
        lines = f.readlines()
    for ln in lines[1:]:
        s = ln.split("#")[0].strip()
        if not s:
            continue
        t = s.split()
        if len(t) >= 4 and t[2] in ("xlo", "ylo", "zlo"):
            k = "xyz".index(t[2][0])
            lo[k], hi[k] = float(t[0]), float(t[1])
            continue
        if t[0] in ("Atoms", "Velocities", "Masses", "Pair", "PairIJ"):
            section = t[0]
            continue
        if section == "Atoms" and len(t) >= 7:
            atoms[int(t[0])] = [int(t[1])] + [float(v) for v in t[2:7]]
        elif section == "Velocities" and len(t) >= 7:
            vel[int(t[0])] = [float(v) for v in t[1:7]]
    return lo, hi, atoms, vel


def data_stats(path):
    lo, hi, atoms, vel = read_data(path)
    ke_t = ke_r = lz = mt = iz = 0.0
    com = [0.0, 0.0, 0.0]
    for i, a in atoms.items():
        _, dia, rho, x, y, z = a
        m = rho * math.pi / 6 * dia ** 3
        I = 0.1 * m * dia * dia
        v = vel.get(i, [0.0] * 6)
        ke_t += 0.5 * m * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
        ke_r += 0.5 * I * (v[3] ** 2 + v[4] ** 2 + v[5] ** 2)
        lz += m * (x * v[1] - y * v[0])
        iz += m * (x * x + y * y) + I
        mt += m
        com[0] += m * x
        com[1] += m * y
        com[2] += m * z
    lz += sum(0.1 * a[2] * math.pi / 6 * a[1] ** 5 * vel.get(i, [0.0] * 6)[5] for i, a in atoms.items())
    return dict(n=len(atoms), ke_trans=ke_t, ke_rot=ke_r, ke=ke_t + ke_r, Lz=lz, Iz=iz,
                com=[c / mt for c in com] if mt else com)


# ---------------------------------------------------------------------------------------------
# drum

def drum_geometry(n_target):
    """Drum sized for n_target spheres of d = 2 mm at ~45 % of the cross-section (settled),
    periodic depth 5.25 d (as in /work/shared/PERFORMANCE.md)."""
    d = MATERIAL["d"]
    depth = 5.25 * d
    # settled: N = phi * f * pi R^2 * depth / (pi d^3 / 6), phi ~0.6, f ~0.45
    R = math.sqrt(n_target * math.pi * d ** 3 / 6 / (0.6 * 0.45 * math.pi * depth))
    return R, depth


def cmd_drum_init(o):
    d = MATERIAL["d"]
    R, depth = drum_geometry(o.n)
    s = 1.06 * d                     # loose simple-cubic spacing
    nz = int(depth / s)
    sz = depth / nz                  # fit the periodic depth exactly
    sites = []
    k = int(R / s) + 1
    for iy in range(-k, k + 1):
        for ix in range(-k, k + 1):
            x, y = ix * s, iy * s
            if math.hypot(x, y) < R - 0.75 * d:
                for iz in range(nz):
                    sites.append((y, x, (iz + 0.5) * sz))
    sites.sort()
    if len(sites) < o.n:
        sys.exit("drum-init: only %d sites" % len(sites))
    sites = sites[:o.n]
    import random
    rng = random.Random(7)
    atoms = []
    for i, (y, x, z) in enumerate(sites):
        # small jitter breaks the lattice symmetry; a 2 % radius spread like the bed
        atoms.append((i + 1, 1, d * (1 + 0.02 * rng.uniform(-1, 1)), MATERIAL["rho"],
                      x + 0.02 * d * rng.uniform(-1, 1), y + 0.02 * d * rng.uniform(-1, 1), z))
    ext = R + 2 * 1.02 * d
    write_data(o.out, "dem peers drum lattice R=%.6g depth=%.6g" % (R, depth),
               (-ext, -ext, 0.0), (ext, ext, depth), atoms)
    print(json.dumps(dict(R=R, depth=depth, n=len(atoms))))


def cmd_drum_spin(o):
    lo, hi, atoms, _ = read_data(o.inp)
    w = o.omega
    out, vel = [], []
    moved = 0
    for i in sorted(atoms):
        t, dia, rho, x, y, z = atoms[i]
        # our engine refuses a particle that reaches beyond the drum; the settled bed presses
        # into the wall by ~1 um: pull those spheres in radially to touch it (all codes start
        # from this file)
        if o.radius > 0:
            rr = math.hypot(x, y)
            lim = o.radius - dia / 2 - 1e-9
            if rr > lim:
                x, y = x * lim / rr, y * lim / rr
                moved += 1
        # wrap z into the periodic depth
        L = hi[2] - lo[2]
        z = lo[2] + (z - lo[2]) % L
        out.append((i, t, dia, rho, x, y, z))
        vel.append((-w * y, w * x, 0.0, 0.0, 0.0, w))
    write_data(o.out, "dem peers drum start: settled bed in solid-body rotation omega=%.6g rad/s" % w,
               lo, hi, out, vel)
    print("drum-spin: %d spheres pulled in to touch the wall" % moved, file=sys.stderr)


# ---------------------------------------------------------------------------------------------
# input scripts

STYLES = {
    # label: (code, description)
    "lmp-hh": ("lammps", "LAMMPS gran/hertz/history"),
    "lmp-mindlin": ("lammps", "LAMMPS granular hertz/material + mindlin"),
    "lmp-mindlin-force": ("lammps", "LAMMPS granular hertz/material + mindlin/force"),
    "lig": ("liggghts", "LIGGGHTS gran hertz/history"),
}


def lammps_pair(style):
    E, nu, mu = MATERIAL["E"], MATERIAL["nu"], MATERIAL["mu"]
    if style == "lmp-hh":
        kn, kt = lammps_kn_kt()
        return "pair_style gran/hertz/history %.17g %.17g 0.0 0.0 %g 0\npair_coeff * *\n" % (kn, kt, mu)
    tang = "mindlin" if style == "lmp-mindlin" else "mindlin/force"
    return ("pair_style granular\npair_coeff * * hertz/material %g 0.0 %g damping mass_velocity "
            "tangential %s NULL 0.0 %g\n" % (E, nu, tang, mu))


def lammps_wall(style, R, omega, plane=None):
    """The drum in LAMMPS: fix wall/gran/region on a rotating cylinder region. (fix wall/gran
    zcylinder + shear accumulates the wall velocity over atoms in this LAMMPS version
    (`vwall[0] += ...` inside the atom loop): the bed gains 40x KE in 2000 steps.)"""
    E, nu, mu = MATERIAL["E"], MATERIAL["nu"], MATERIAL["mu"]
    if style == "lmp-hh":
        kn, kt = lammps_kn_kt()
        model = "hertz/history %.17g %.17g 0.0 0.0 %g 0" % (kn, kt, mu)
    else:
        tang = "mindlin" if style == "lmp-mindlin" else "mindlin/force"
        model = ("granular hertz/material %g 0.0 %g damping mass_velocity tangential %s NULL 0.0 %g"
                 % (E, nu, tang, mu))
    if plane:
        return "fix wall all wall/gran %s %s\n" % (model, plane)
    return ("variable theta equal %.17g*elapsed*dt\n"
            "region drum cylinder z 0 0 %.17g INF INF side in move NULL NULL NULL rotate v_theta 0 0 0 0 0 1\n"
            "fix wall all wall/gran/region %s region drum\n" % (omega, R, model))


def input_script(o):
    drum, settled = o.case == "drum", o.case == "settled"
    bounds = "f f p" if drum else ("p p f" if settled else "p p p")
    if settled and not o.zhi:   # the walls where our box puts them: the data file's zlo, zhi
        lo, hi, _, _ = read_data(o.data)
        o.zlo, o.zhi = lo[2], hi[2]
    code = "lammps" if o.style.startswith("lmp") or o.style == "settle" else "liggghts"
    L = []
    a = L.append
    a("# generated by bench/peers/peers.py: case %s, style %s" % (o.case, o.style))
    a("units si")
    if code == "lammps":
        a("atom_style sphere")
        a("atom_modify map array")
        a("boundary %s" % bounds)
        a("comm_modify vel yes")
    else:
        a("atom_style granular")
        a("atom_modify map array")
        a("boundary %s" % bounds)
        a("newton off")
        a("communicate single vel yes")
    a("read_data %s" % o.data)
    a("neighbor %g bin" % SKIN)
    a("neigh_modify delay 0 every 1 check yes")
    if o.style == "settle":
        # damped Hertz + static wall + weak drag: only to make the drum's start
        kn, kt = lammps_kn_kt()
        a("pair_style gran/hertz/history %.17g %.17g 3e8 1.5e8 %g 1" % (kn, kt, MATERIAL["mu"]))
        a("pair_coeff * *")
        a("fix wall all wall/gran hertz/history %.17g %.17g 3e8 1.5e8 %g 1 %s" %
          (kn, kt, MATERIAL["mu"], "zplane 0.0 NULL" if settled else "zcylinder %.17g" % o.radius))
        a("fix drag all viscous 2e-4")
    elif code == "lammps":
        a(lammps_pair(o.style).strip())
        if drum:
            a(lammps_wall(o.style, o.radius, o.omega).strip())
        if settled:   # the floor and the box's lid (never touched), as our box's two z walls
            a(lammps_wall(o.style, 0, 0, "zplane %.17g %.17g" % (o.zlo, o.zhi)).strip())
    else:
        E, nu, mu = MATERIAL["E"], MATERIAL["nu"], MATERIAL["mu"]
        ntypes = 1
        a("fix m1 all property/global youngsModulus peratomtype %g" % E)
        a("fix m2 all property/global poissonsRatio peratomtype %g" % nu)
        a("fix m3 all property/global coefficientRestitution peratomtypepair %d 1.0" % ntypes)
        a("fix m4 all property/global coefficientFriction peratomtypepair %d %g" % (ntypes, mu))
        a("pair_style gran model hertz tangential history")
        a("pair_coeff * *")
        if drum:
            a("fix wall all wall/gran model hertz tangential history primitive type 1 zcylinder %.17g 0. 0. shear x %.17g"
              % (o.radius, o.omega))
        if settled:
            a("fix floor all wall/gran model hertz tangential history primitive type 1 zplane %.17g" % o.zlo)
            a("fix lid all wall/gran model hertz tangential history primitive type 1 zplane %.17g" % o.zhi)
    a("fix integ all nve/sphere")
    if drum or settled:
        a("fix grav all gravity %g vector 0 %s" % (GRAVITY, "0 -1" if settled else "-1 0"))
    a("timestep %.17g" % (o.dt if o.dt else DT))
    a("compute erot all erotate/sphere")
    a("compute ket all ke")
    a("compute ca all contact/atom")
    a("compute nc all reduce sum c_ca")
    a("thermo_style custom step atoms c_ket c_erot c_nc")
    a("thermo_modify format float %.15g" if code == "lammps" else "thermo_modify format float %.15g")
    a("thermo %d" % (o.thermo if o.thermo else o.steps))
    a("run %d" % o.steps)
    if o.final:
        a("write_data %s" % o.final)
    return "\n".join(L) + "\n"


def cmd_input(o):
    if o.mu is not None:
        MATERIAL["mu"] = o.mu
    sys.stdout.write(input_script(o))


# ---------------------------------------------------------------------------------------------
# our engine's scene

def cmd_scene(o):
    if o.mu is not None:
        MATERIAL["mu"] = o.mu
    E, nu, mu, rho = MATERIAL["E"], MATERIAL["nu"], MATERIAL["mu"], MATERIAL["rho"]
    L = []
    a = L.append
    a("# generated by bench/peers/peers.py: case %s, tangential %s" % (o.case, o.tangential))
    if o.case == "drum":
        a('kind = "tumbler"')
    else:
        a('kind = "box"')
    a("[run]")
    a("dt = %.17g" % (o.dt if o.dt else DT))
    a("skin = 0.1")
    a("gravity = %s" % {"drum": "[0.0, -%g, 0.0]" % GRAVITY, "settled": "[0.0, 0.0, -%g]" % GRAVITY}.get(
        o.case, "[0.0, 0.0, 0.0]"))
    a("max_impact_speed = %g" % o.max_impact_speed)
    a("[initial]")
    a('lammps_data = "%s"' % os.path.abspath(o.data))
    a("[[species]]")
    a('name = "glass"')
    # radius and density come from the data file
    a("youngs_modulus = %g" % E)
    a("poisson_ratio = %g" % nu)
    a("friction = %g" % mu)
    a("[wall]")
    a("youngs_modulus = %g" % E)
    a("poisson_ratio = %g" % nu)
    a("friction = %g" % mu)
    a("[model]")
    a('normal = "hertz"')
    a('tangential = "%s"' % o.tangential)
    if o.case == "drum":
        R = o.radius
        a("[tumbler]")
        a("diameter = %.17g" % (2 * R))
        a("depth = %.17g" % o.depth)
        rpm = o.omega * 60 / (2 * math.pi)
        a("rpm = %.17g" % rpm)
        # the tumbler runs for revolutions: (steps - 1/4) dt of them, so rounding or ceil gives steps
        a("revolutions = %.17g" % ((o.steps - 0.25) * (o.dt if o.dt else DT) * rpm / 60))
    else:
        a("[box]")
        a("periodic = [true, true, %s]" % ("false" if o.case == "settled" else "true"))
        a("steps = %d" % o.steps)
    sys.stdout.write("\n".join(L) + "\n")


# ---------------------------------------------------------------------------------------------
# parsing

NUM = r"[-+0-9.eE]+"


def parse_log(path):
    txt = open(path, errors="replace").read()
    r = {}
    m = None
    for m in re.finditer(r"Loop time of (%s) on (\d+) procs for (\d+) steps with (\d+) atoms" % NUM, txt):
        pass
    if not m:
        raise SystemExit("%s: no 'Loop time' line" % path)
    r["loop_seconds"] = float(m.group(1))
    r["procs"] = int(m.group(2))
    r["steps"] = int(m.group(3))
    r["n"] = int(m.group(4))
    # the last thermo block: header "Step Atoms ..." then rows
    rows = []
    lines = txt.splitlines()
    for i, ln in enumerate(lines):
        if re.match(r"\s*Step\s+Atoms", ln):
            rows = []
            for ln2 in lines[i + 1:]:
                t = ln2.split()
                if len(t) >= 5 and re.fullmatch(r"\d+", t[0]):
                    rows.append(t)
                else:
                    break
    if rows:
        last = rows[-1]
        r["last_step"] = int(last[0])
        r["ke_trans"], r["ke_rot"] = float(last[2]), float(last[3])
        r["ke"] = r["ke_trans"] + r["ke_rot"]
        r["contacts"] = float(last[4]) / 2   # contact/atom counts each contact at both ends
    m = re.findall(r"Total # of neighbors = (\d+)", txt)
    if m:
        r["listed_pairs"] = int(m[-1])
    m = re.findall(r"Neighbor list builds = (\d+)", txt)
    if m:
        r["rebuilds"] = int(m[-1])
    return r


def parse_ours(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    t = s.get("timing", {})
    r = dict(loop_seconds=t.get("loop_seconds"), steps=t.get("steps"), n=s.get("particles"),
             threads=t.get("threads"), backend=t.get("backend"))
    ke = s.get("kinetic_energy", {})
    if ke:
        r["ke_trans"], r["ke_rot"] = ke.get("translational"), ke.get("rotational")
        if r["ke_trans"] is not None and r["ke_rot"] is not None:
            r["ke"] = r["ke_trans"] + r["ke_rot"]
    r["contacts"] = s.get("final_contacts")
    r["listed_pairs"] = s.get("final_listed_pairs")
    if r["n"] is None and os.path.exists(os.path.join(d, "final.data")):
        r["n"] = data_stats(os.path.join(d, "final.data"))["n"]
    return r


def cmd_parse(o):
    r = parse_ours(o.path) if os.path.isdir(o.path) else parse_log(o.path)
    for kv in o.tag or []:
        k, v = kv.split("=", 1)
        r[k] = int(v) if re.fullmatch(r"\d+", v) else v
    if o.final and os.path.exists(o.final):
        st = data_stats(o.final)
        r["final_Lz"], r["final_com"] = st["Lz"], st["com"]
        r["final_ke_data"] = st["ke"]
    print(json.dumps(r))


def cmd_datastats(o):
    print(json.dumps(data_stats(o.path)))


# ---------------------------------------------------------------------------------------------
# report

LABEL = {"lmp-hh": "LAMMPS gran/hertz/history", "lmp-mindlin": "LAMMPS granular mindlin",
         "lmp-mindlin-force": "LAMMPS granular mindlin/force", "lig": "LIGGGHTS hertz/history",
         "ours-serial": "ours Serial (mindlin)", "ours-omp": "ours OpenMP (mindlin)",
         "ours-serial-linear": "ours Serial (linear_coulomb)",
         "ours-omp-linear": "ours OpenMP (linear_coulomb)"}


def fmt(x, f="%.3g"):
    return "-" if x is None else (f % x)


def cmd_report(o):
    rows = [json.loads(l) for l in open(o.results) if l.strip()]
    speed = [r for r in rows if r.get("phase") == "speed" and r.get("loop_seconds")]
    checks = {ph: [r for r in rows if r.get("phase") == ph] for ph in ("check0", "check")}
    groups = {}
    for r in speed:
        groups.setdefault((r["case"], r["code"], int(r["cores"])), []).append(r)
    table = []
    for (case, code, cores), rs in groups.items():
        n = rs[0]["n"]
        steps = rs[0]["steps"]
        loop = statistics.median(r["loop_seconds"] for r in rs)
        pss = n * steps / loop
        cont = [r["contacts"] for r in rs if r.get("contacts")]
        lp = [r["listed_pairs"] for r in rs if r.get("listed_pairs")]
        C = statistics.median(cont) if cont else None
        table.append(dict(case=case, n=n, code=code, cores=cores, steps=steps, repeats=len(rs),
                          loop_seconds=loop, loop_min=min(r["loop_seconds"] for r in rs),
                          loop_max=max(r["loop_seconds"] for r in rs), pss=pss,
                          ns_ps=1e9 / pss, ns_contact=(1e9 * loop / (steps * C) if C else None),
                          cpp=(C / n if C else None),
                          lpc=(statistics.median(lp) / C if (lp and C) else None)))
    ref = {(t["case"], t["cores"]): t["pss"] for t in table if t["code"] == "lmp-hh"}
    order = ["lmp-hh", "lmp-mindlin", "lmp-mindlin-force", "lig", "ours-serial", "ours-omp",
             "ours-serial-linear", "ours-omp-linear"]
    cases = ["bed1e4", "bed1e5", "drum1e4", "settled1e4"]
    table.sort(key=lambda t: (cases.index(t["case"]) if t["case"] in cases else 9, t["cores"],
                              order.index(t["code"]) if t["code"] in order else 99))
    out = []
    w = out.append
    for ph, tol in (("check0", o.tolerance0), ("check", o.tolerance)):
        if checks[ph]:
            w(check_section(checks[ph], ph, tol))
    w("## Speed (median of %s repeats; each code's own loop time)\n" %
      ("/".join(sorted({str(t["repeats"]) for t in table})) or "0"))
    w("| case | N | code / style | cores | steps | particle-steps/s | ns / particle-step | ns / contact | contacts / particle | listed pairs / contact | vs LAMMPS gran/hertz/history | loop s (min-max) |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for t in table:
        rr = ref.get((t["case"], t["cores"]))
        w("| %s | %d | %s | %d | %d | %.3g | %.1f | %s | %s | %s | %s | %.3g (%.3g-%.3g) |" % (
            t["case"], t["n"], LABEL.get(t["code"], t["code"]), t["cores"], t["steps"], t["pss"],
            t["ns_ps"], fmt(t["ns_contact"], "%.1f"), fmt(t["cpp"], "%.2f"), fmt(t["lpc"], "%.2f"),
            ("%.2fx" % (t["pss"] / rr)) if rr else "-", t["loop_seconds"], t["loop_min"], t["loop_max"]))
    w("")
    w("cores: MPI ranks for LAMMPS/LIGGGHTS (OMP_NUM_THREADS=1), Kokkos threads for ours (Serial = 1). "
      "contacts: LAMMPS/LIGGGHTS `compute contact/atom` summed / 2 at the last step, ours `final_contacts`. "
      "listed pairs: LAMMPS/LIGGGHTS 'Total # of neighbors' (LIGGGHTS runs `newton off`: pairs with ghost "
      "atoms are listed on both sides, so its ratio is inflated, most at 2 ranks), ours `final_listed_pairs`.")
    o.start = json.load(open(o.drum_start)) if (o.drum_start and os.path.exists(o.drum_start)) else None
    drums = [r for r in speed if r["case"] == "drum1e4" and r.get("final_Lz") is not None]
    if drums and o.start:
        w("\n### Drum: does the bed turn? (one run per code, from its final data file)\n")
        w("Start: settled bed in solid-body rotation with the drum (omega = %.4g rad/s). Against a wall "
          "at rest, friction would stop it within a few ms (< the run), so Lz end / start near 1 "
          "means the wall turns the bed; the centre of mass moves towards the rising side (x > 0 for "
          "counter-clockwise rotation)." % (o.start["Lz"] / max(1e-300, o.start.get("Iz", 0)) if o.start.get("Iz") else float("nan")))
        w("")
        w("| code / style | cores | Lz end / Lz start | KE end / KE start | COM shift x, y [mm] |")
        w("|---|---|---|---|---|")
        seen = set()
        for r in drums:
            k = (r["code"], r["cores"])
            if k in seen:
                continue
            seen.add(k)
            s0 = o.start
            w("| %s | %d | %.3f | %.3f | %.3f, %.3f |" % (
                LABEL.get(r["code"], r["code"]), r["cores"], r["final_Lz"] / s0["Lz"],
                r["final_ke_data"] / s0["ke"], 1e3 * (r["final_com"][0] - s0["com"][0]),
                1e3 * (r["final_com"][1] - s0["com"][1])))
    md = "\n".join(out) + "\n"
    open(os.path.join(o.out, "table.md"), "w").write(md)
    with open(os.path.join(o.out, "results.csv"), "w", newline="") as f:
        cw = csv.writer(f)
        keys = ["case", "n", "code", "cores", "steps", "repeats", "loop_seconds", "loop_min", "loop_max",
                "pss", "ns_ps", "ns_contact", "cpp", "lpc"]
        cw.writerow(keys)
        for t in table:
            cw.writerow([t[k] for k in keys])
    sys.stdout.write(md)


CHECK_TEXT = {
    "check0": ("Frictionless (mu = 0), %d steps from rest: the Hertz normal law, the integrator and "
               "the contact detection alone. Every peer must match ours to the tolerance %.0e (the "
               "laws and the velocity-Verlet update are the same operations; measured: agreement to "
               "1e-15, i.e. rounding)."),
    "check": ("With friction (mu = 0.5), %d steps from rest, each code's linear tangential spring. "
              "PASS/FAIL for LAMMPS `granular ... mindlin/force` only, the same incremental-force law "
              "as ours `linear_coulomb`; tolerance %.0e on total KE. The one systematic difference is "
              "the lever arm of the rolling velocity (LAMMPS: full radii; ours: contact point "
              "r - alpha/2, 2-4 %% shorter on this bed with alpha ~ 0.04 d): it shifts KE by ~1.4 %%; "
              "with the full-radius arm patched in, ours matches mindlin/force to 1e-14 (docs/peers.md). "
              "The total-displacement laws (LAMMPS "
              "gran/hertz/history, LIGGGHTS) and our Mindlin microslip differ by >= 5 %% and are shown "
              "for information."),
}


def check_section(check, phase, tol):
    by = {r["code"]: r for r in check}
    ref = by.get("ours-serial-linear")
    steps = max([r.get("steps") or 0 for r in check] or [0])
    lines = ["## Same-physics check: %s, %s\n" % (check[0]["case"], "frictionless" if phase == "check0" else "mu = 0.5")]
    lines.append(CHECK_TEXT[phase] % (steps, tol))
    lines.append("")
    lines.append("| code / style | KE trans [J] | KE rot [J] | KE total [J] | rel. diff KE | contacts | rel. diff contacts | verdict |")
    lines.append("|---|---|---|---|---|---|---|---|")
    verdicts = []
    strict = (["lmp-mindlin-force", "lmp-hh", "lmp-mindlin", "lig", "ours-omp-linear"] if phase == "check0"
              else ["lmp-mindlin-force", "ours-omp-linear"])
    for code in ["ours-serial-linear", "ours-omp-linear", "lmp-mindlin-force", "lmp-mindlin", "lmp-hh", "lig",
                 "ours-serial"]:
        r = by.get(code)
        if not r:
            continue
        if r.get("failed"):
            lines.append("| %s | run failed | | | | | | FAIL |" % LABEL.get(code, code))
            verdicts.append("FAIL")
            continue
        dke = dc = None
        v = ""
        if ref and r is not ref and r.get("ke") is not None and ref.get("ke"):
            dke = r["ke"] / ref["ke"] - 1
            dc = (r["contacts"] / ref["contacts"] - 1) if (r.get("contacts") and ref.get("contacts")) else None
            if code in strict:
                ctol = tol if phase == "check0" else 1e-2
                ok = abs(dke) <= tol and (dc is None or abs(dc) <= ctol)
                v = "PASS" if ok else "FAIL"
                verdicts.append(v)
            else:
                v = "(info)"
        lines.append("| %s | %.9g | %.9g | %.9g | %s | %s | %s | %s |" % (
            LABEL.get(code, code), r.get("ke_trans", float("nan")), r.get("ke_rot", float("nan")),
            r.get("ke", float("nan")), fmt(dke, "%+.2e"), fmt(r.get("contacts"), "%.0f"),
            fmt(dc, "%+.2e"), v))
    lines.append("")
    verdict = ("PASS" if verdicts and all(v == "PASS" for v in verdicts)
               else ("FAIL" if verdicts else "NOT RUN (missing results)"))
    lines.append("**%s check: %s**" % ("Frictionless" if phase == "check0" else "Frictional", verdict))
    lines.append("")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------

def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sp = p.add_subparsers(dest="cmd", required=True)
    q = sp.add_parser("drum-init"); q.add_argument("--n", type=int, default=10000); q.add_argument("--out", required=True)
    q.set_defaults(f=cmd_drum_init)
    q = sp.add_parser("drum-spin"); q.add_argument("--in", dest="inp", required=True)
    q.add_argument("--omega", type=float, required=True); q.add_argument("--out", required=True)
    q.add_argument("--radius", type=float, default=0, help="drum radius: pull wall overlaps in")
    q.set_defaults(f=cmd_drum_spin)
    for name, f in (("input", cmd_input), ("scene", cmd_scene)):
        q = sp.add_parser(name)
        q.add_argument("--case", choices=["bed", "drum", "settled"], required=True)
        q.add_argument("--data", required=True)
        q.add_argument("--steps", type=int, required=True)
        q.add_argument("--dt", type=float, default=0)
        q.add_argument("--radius", type=float, default=0)
        q.add_argument("--depth", type=float, default=0)
        q.add_argument("--omega", type=float, default=0)
        q.add_argument("--zlo", type=float, default=0, help="settled: the floor")
        q.add_argument("--zhi", type=float, default=0, help="settled: the box's lid")
        q.add_argument("--mu", type=float, default=None, help="friction override (check runs)")
        if name == "input":
            q.add_argument("--style", required=True, choices=list(STYLES) + ["settle"])
            q.add_argument("--thermo", type=int, default=0)
            q.add_argument("--final", default="")
        else:
            q.add_argument("--tangential", default="mindlin")
            q.add_argument("--max-impact-speed", type=float, default=1.0)
        q.set_defaults(f=f)
    q = sp.add_parser("parse"); q.add_argument("path"); q.add_argument("--tag", action="append")
    q.add_argument("--final", default=""); q.set_defaults(f=cmd_parse)
    q = sp.add_parser("datastats"); q.add_argument("path"); q.set_defaults(f=cmd_datastats)
    q = sp.add_parser("report"); q.add_argument("--results", required=True); q.add_argument("--out", required=True)
    q.add_argument("--tolerance", type=float, default=3e-2)
    q.add_argument("--tolerance0", type=float, default=1e-9); q.add_argument("--drum-start", default="")
    q.set_defaults(f=cmd_report)
    o = p.parse_args()
    o.f(o)


if __name__ == "__main__":
    main()
