#!/usr/bin/env python3
"""Dense periodic test bed as a LAMMPS data file (atom_style sphere), python3 stdlib only.

The same bed as bench/bench_common.hpp (makeBed): n = m^3 spheres on a simple-cubic lattice of
spacing a in a fully periodic cube of side m a, radii r_i = r0 (1 + poly u_i), u_i ~ U(-1, 1),
2 r0 = (1 + overlap) a, Gaussian position jitter sigma = jitter * a per axis clipped at 3 sigma,
all at rest. The random stream is Python's (Mersenne Twister 32-bit), not std::mt19937_64, so
the bed is statistically, not bitwise, the C++ one; the data file is what all codes read.

    make_bed.py --m 22 --out bed1e4.data          # 10 648 particles
    make_bed.py --n 1e5 --out bed1e5.data         # m = round(cbrt(n)) = 46: 97 336 particles

Sections: 'Atoms # sphere' (id type diameter density x y z) and 'Velocities' (id vx vy vz wx wy wz),
SI units, coordinates in [0, m a).
"""
import argparse
import math
import random
import sys


def make_bed(m, r0=1e-3, overlap=0.04, jitter=0.02, poly=0.02, density=2500.0, seed=12345):
    a = 2 * r0 / (1 + overlap)
    L = m * a
    rng = random.Random(seed)
    atoms = []
    i = 0
    for iz in range(m):
        for iy in range(m):
            for ix in range(m):
                i += 1
                x = []
                for c in (ix, iy, iz):
                    g = max(-3.0, min(3.0, rng.gauss(0.0, 1.0)))
                    v = ((c + 0.5 + jitter * g) * a) % L
                    x.append(v)
                r = r0 * (1 + poly * rng.uniform(-1.0, 1.0))
                atoms.append((i, 1, 2 * r, density, x[0], x[1], x[2]))
    return L, atoms


def write_data(path, title, lo, hi, atoms, vel=None):
    with open(path, "w") as f:
        f.write("LAMMPS data file: %s\n\n" % title)
        f.write("%d atoms\n1 atom types\n\n" % len(atoms))
        for k, ax in enumerate("xyz"):
            f.write("%.17g %.17g %slo %shi\n" % (lo[k], hi[k], ax, ax))
        f.write("\nAtoms # sphere\n\n")
        for a in atoms:
            f.write("%d %d %.17g %.17g %.17g %.17g %.17g\n" % a)
        f.write("\nVelocities\n\n")
        for k, a in enumerate(atoms):
            v = vel[k] if vel else (0.0,) * 6
            f.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % ((a[0],) + tuple(v)))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--m", type=int, help="lattice side (n = m^3)")
    p.add_argument("--n", type=float, help="target particle count (m = round(cbrt(n)))")
    p.add_argument("--seed", type=int, default=12345)
    p.add_argument("--r0", type=float, default=1e-3)
    p.add_argument("--density", type=float, default=2500.0)
    p.add_argument("--overlap", type=float, default=0.04, help="2 r0 = (1 + overlap) a")
    p.add_argument("--out", required=True)
    o = p.parse_args()
    if o.m is None and o.n is None:
        p.error("give --m or --n")
    m = o.m if o.m is not None else max(3, int(round(o.n ** (1.0 / 3.0))))
    L, atoms = make_bed(m, r0=o.r0, overlap=o.overlap, density=o.density, seed=o.seed)
    write_data(o.out, "dem peers bed m=%d n=%d seed=%d overlap=%g (bench/peers/make_bed.py)" % (m, m ** 3, o.seed, o.overlap),
               (0.0, 0.0, 0.0), (L, L, L), atoms)
    print("%s: %d particles, box %.6g m" % (o.out, len(atoms), L), file=sys.stderr)


if __name__ == "__main__":
    main()
