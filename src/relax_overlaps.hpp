// Host-side overlap diagnostics and relaxation of an initial state (no time integration).
//
// largestPairOverlap: the deepest particle-particle overlap (r_i + r_j - |x_j - x_i|, minimum
// image along periodic axes) as a fraction of the smaller radius of the pair, with the pair.
// It uses a cell grid of side >= the largest diameter: O(N). (Wall overlaps of a data file are
// checked per atom in src/setup_scene.cpp.)
//
// relaxOverlaps: deterministic iterative push-apart with the dynamics frozen (velocities and
// angular velocities are not touched; no forces, no time step). One sweep:
//   1. (re)build a Verlet pair list from a cell grid (counting sort, index order per cell) with a
//      skin of (r_min + r_max)/4, whenever a particle has moved half the skin since the last build;
//   2. measure every listed pair (a pair of two particles that neither moved nor pushed in the
//      last sweep is skipped: it was apart and its distance is unchanged), overlap_ij =
//      r_i + r_j + pad - d_ij; when the largest overlap /
//      smaller radius is <= target and every wall overlap (r + wall_pad - distance to the wall) is
//      <= target x r, stop (converged);
//   3. every pair with d_ij < s_ij = r_i + r_j + 2 pad + target min(r_i, r_j) / 2 is pushed apart
//      along its centre line to separation s_ij (the margin beyond the acceptance makes the
//      iteration end in finitely many sweeps), the two moving in inverse proportion to their
//      volumes (a large particle moves less); the pushes a particle gets in one sweep are summed,
//      multiplied by kRelaxOmega (0.8, under-relaxation: a particle squeezed from several sides
//      does not overshoot; 0.8 took half the sweeps of 0.5 and fewer than 1.0 on the tests' beds),
//      and capped at step_cap x its radius (no particle jumps across its neighbours);
//   4. particles are projected back inside the walls (drum: distance from the axis <=
//      R - r - 1.5 wall_pad; planes: distance >= r + 1.5 wall_pad) and wrapped along periodic axes.
// Plain serial loops in a fixed order: the result does not depend on the thread count.
// Coincident centres are separated along +x (then the pair order decides the direction).
#pragma once
#include <cstddef>
#include <vector>

#include "dem/domain.hpp"
#include "dem/walls.hpp"

namespace dem {

constexpr double kRelaxOmega = 0.8;  ///< under-relaxation of the summed pushes per sweep [-]

struct PairOverlap {
  double overlap = 0;   ///< r_i + r_j - d [m] (<= 0: no pair touches; then a, b = -1)
  double fraction = 0;  ///< overlap / min(r_i, r_j) [-]
  long a = -1, b = -1;  ///< particle indices, a < b
};
/// x: n*3 interleaved positions; radius: n.
PairOverlap largestPairOverlap(const std::vector<double>& x, const std::vector<double>& radius, const Domain& dom);

struct RelaxSpec {
  double target = 0.01;      ///< stop when every overlap <= target x the smaller radius (walls: x r)
  double pad = 0;            ///< [m] surface gap kept between particles (measured at r_i + r_j + pad)
  double wall_pad = 0;       ///< [m] gap kept to the walls
  double step_cap = 0.1;     ///< largest displacement per sweep / own radius
  long max_iterations = 10000;
};
struct RelaxResult {
  bool converged = false;
  long iterations = 0;          ///< sweeps that moved particles
  double initial_fraction = 0;  ///< largest pair overlap (with pad) / smaller radius before
  double final_fraction = 0;    ///< ... after (the largest of pairs and walls)
  double largest_displacement = 0;  ///< [m] largest distance a particle moved in all
};

/// Moves x in place (see the header comment); never throws on non-convergence (converged =
/// false, x is the last sweep's state).
RelaxResult relaxOverlaps(std::vector<double>& x, const std::vector<double>& radius, const Domain& dom,
                          const WallSet& walls, const RelaxSpec& spec);

}  // namespace dem
