// Ownership by spatial slabs, the geometry of a decomposition into processes (issue 16), host
// only and without any communication: which rank owns a point, where to cut so that each rank
// carries about the same work, and which other ranks need a particle as a ghost.
//
// Slabs are cut along one axis of the box [lo, hi): rank r owns [cut[r], cut[r+1]) (cut[0] = lo,
// cut[R] = hi). The cuts are weighted quantiles of the particles' coordinates (weight = work,
// e.g. listed pairs + 1 per particle), so a drum whose bed fills part of its box is still shared
// out evenly; a slab may be empty (more ranks than the bed has room for), and every function
// here keeps working then. Ownership is decided from the position alone, so a particle that
// crossed several slabs since the last migration lands on its owner in one step.
// A ghost is a copy of a particle on a rank whose slab lies within `halo` of it (halo = the
// largest interaction distance + skin: 2 r_max + skin + the cohesive range). On a periodic axis
// distances wrap; a slab thinner than the halo simply means more ranks see the particle.
#pragma once
#include <vector>

namespace dem {

struct Slabs {
  int axis = 0;                ///< 0, 1, 2: x, y, z
  bool periodic = false;       ///< whether the axis wraps (distances by minimum image)
  std::vector<double> cut;     ///< [ranks + 1], non-decreasing, cut.front() = lo, cut.back() = hi

  int ranks() const { return int(cut.size()) - 1; }
  double length() const { return cut.back() - cut.front(); }
  /// The rank that owns coordinate c (wrapped into [lo, hi) on a periodic axis, clamped otherwise).
  /// Empty slabs own nothing; a point on a cut belongs to the slab above it.
  int owner(double c) const;
  /// Distance from coordinate c to slab r (0 inside it; minimum image on a periodic axis).
  double distance(double c, int r) const;
  /// The ranks other than owner(c) whose slab lies within `halo` of c, in increasing rank order.
  std::vector<int> ghostRanks(double c, double halo) const;
};

/// Cuts along `axis` of [lo, hi) into `ranks` slabs of about equal total weight: cut k is the
/// smallest coordinate below which a fraction k/ranks of the weight lies (weights >= 0, one per
/// coordinate; all equal when `weight` is empty). Throws std::invalid_argument for ranks < 1,
/// hi <= lo, sizes that differ, or a negative or non-finite weight.
Slabs weightedSlabs(const std::vector<double>& coord, const std::vector<double>& weight, int ranks, int axis,
                    double lo, double hi, bool periodic);

}  // namespace dem
