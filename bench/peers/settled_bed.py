#!/usr/bin/env python3
"""The settled bed of bench/peers (python3 stdlib only): a bed at rest under gravity on a frictional
floor, the state most of a real packed bed and of a drum is in, where only ~2/3 of the listed pairs
touch and most contacts carry a slowly varying load (the lattice beds of the suite are every pair
loaded and springing apart: they flatter a branch-free pair pass).

    settled_bed.py init --m 22 --out settled_lattice.data   # loose lattice above the floor, at rest
    (LAMMPS settles it: peers.py input --case settled --style settle ... ; write_data)
    settled_bed.py start --in settled_raw.data --out settled1e4.data

`init`: m x m x m spheres of d = 2 mm (2 % radius spread) on a simple-cubic lattice of spacing 1.06 d,
x and y periodic over m x 1.06 d, the floor at z = 0, the lid of the box at 1.2 x the lattice height
(never touched), small x/y jitter, at rest. `start`: the settled file with x and y wrapped into the
box (LAMMPS writes image flags), velocities kept as LAMMPS left them (a bed at rest, KE ~1e-9 of its
potential energy): every code starts from this file.
"""
import argparse
import random
import sys

from make_bed import write_data
from peers import MATERIAL, read_data

SPACING = 1.06  # loose lattice spacing, in diameters


def cmd_init(o):
    d = MATERIAL["d"]
    a = SPACING * d
    L = o.m * a
    rng = random.Random(11)
    atoms = []
    for iz in range(o.m):
        for iy in range(o.m):
            for ix in range(o.m):
                x = ((ix + 0.5) * a + 0.02 * d * rng.uniform(-1, 1)) % L
                y = ((iy + 0.5) * a + 0.02 * d * rng.uniform(-1, 1)) % L
                atoms.append((len(atoms) + 1, 1, d * (1 + 0.02 * rng.uniform(-1, 1)), MATERIAL["rho"],
                              x, y, (iz + 0.5) * a))
    write_data(o.out, "dem peers settled-bed lattice m=%d spacing=%.6g" % (o.m, a),
               (0.0, 0.0, 0.0), (L, L, 1.2 * o.m * a), atoms)


def cmd_start(o):
    lo, hi, atoms, vel = read_data(o.inp)
    out, v = [], []
    for i in sorted(atoms):
        t, dia, rho, x, y, z = atoms[i]
        x = lo[0] + (x - lo[0]) % (hi[0] - lo[0])
        y = lo[1] + (y - lo[1]) % (hi[1] - lo[1])
        if not (lo[2] < z < hi[2]):
            sys.exit("settled_bed.py start: atom %d at z = %g outside [%g, %g]" % (i, z, lo[2], hi[2]))
        out.append((i, t, dia, rho, x, y, z))
        v.append(vel.get(i, [0.0] * 6))
    write_data(o.out, "dem peers settled bed (settled by LAMMPS under gravity on a frictional floor)",
               lo, hi, out, v)
    top = max(a[6] for a in out)
    print("settled_bed.py: %d spheres, bed top at z = %.4g m" % (len(out), top), file=sys.stderr)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sp = p.add_subparsers(dest="cmd", required=True)
    q = sp.add_parser("init"); q.add_argument("--m", type=int, default=22); q.add_argument("--out", required=True)
    q.set_defaults(f=cmd_init)
    q = sp.add_parser("start"); q.add_argument("--in", dest="inp", required=True); q.add_argument("--out", required=True)
    q.set_defaults(f=cmd_start)
    o = p.parse_args()
    o.f(o)


if __name__ == "__main__":
    main()
