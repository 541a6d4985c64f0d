#!/usr/bin/env python3
"""Write a small LAMMPS data file (atom_style sphere) of a periodic granular bed.

A simple-cubic lattice of n^3 sites with spacing a in a periodic cube of side n*a; radii uniform in
r0 (1 +- 2 %), 2 r0 = 1.04 a (neighbours overlap by ~4 % of a diameter, so the bed starts
compressed and springs apart), every centre jittered by a Gaussian of standard deviation 0.02 a
per axis. Standard library only; the seed fixes the file.

    python3 scenes/data/make_bed.py [--n 6] [--radius 1e-3] [--density 2500] [--seed 1] [-o FILE]
"""
import argparse
import math
import random


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=6, help="lattice sites per axis (n^3 particles)")
    ap.add_argument("--radius", type=float, default=1e-3, help="mean radius r0 [m]")
    ap.add_argument("--density", type=float, default=2500.0, help="particle density [kg/m^3]")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("-o", "--output", default="bed_small.data")
    args = ap.parse_args()

    rng = random.Random(args.seed)
    r0 = args.radius
    a = 2 * r0 / 1.04
    L = args.n * a
    lines = []
    k = 0
    for iz in range(args.n):
        for iy in range(args.n):
            for ix in range(args.n):
                k += 1
                r = r0 * (1 + rng.uniform(-0.02, 0.02))
                x = [(i + 0.5) * a + rng.gauss(0.0, 0.02 * a) for i in (ix, iy, iz)]
                x = [c % L for c in x]  # wrap into [0, L)
                lines.append("%d 1 %.17g %.17g %.17g %.17g %.17g" % (k, 2 * r, args.density, x[0], x[1], x[2]))
    with open(args.output, "w") as f:
        f.write("LAMMPS data file: periodic jittered simple-cubic bed, n = %d, r0 = %g m, 2 r0 = 1.04 a, "
                "seed %d (scenes/data/make_bed.py)\n\n" % (args.n, r0, args.seed))
        f.write("%d atoms\n1 atom types\n\n" % k)
        for ax in "xyz":
            f.write("0 %.17g %slo %shi\n" % (L, ax, ax))
        f.write("\nAtoms # sphere\n\n")
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
