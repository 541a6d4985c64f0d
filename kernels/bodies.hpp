// The loads on the rigid bodies (the shear cell's floor and lid): the force of the free particles
// on each body, summed in particle-id order so the result is bitwise the same for every backend
// and thread count. A body is its frozen particles (BodyMotion roles) plus, optionally, one plane
// wall that backs them (the floor plane, the lid plane). No physics here.
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/bodies.hpp"
#include "dem/particles.hpp"
#include "kernels/forces.hpp"

namespace dem {

/// Columns of bodyLoads' result: the force on the fixed body (x, y, z), on the lid (x, y, z), and
/// on each extra wall listed in `extra_walls` (x, y, z each).
constexpr int body_load_fixed = 0, body_load_lid = 3, body_load_extra = 6;

/// Sums, over the particles in id order: for a body particle, its force less its weight (its
/// contacts, body-internal ones included: they cancel between the two ends); for every particle,
/// the load it puts on the body's plane (wall_load of a recorded step: fixed_plane, lid_plane;
/// -1 = none) and on each of `n_extra` further walls (`extra_walls`, e.g. the side walls).
/// `scratch` (n x cols) and `out` (cols) are resized as needed. gid must be a permutation of 0..n-1.
template <class Exec>
void bodyLoads(const Particles<typename Exec::memory_space>& p, const BodyMotion& bodies,
               const Kokkos::View<real**, typename Exec::memory_space>& wall_load, int fixed_plane, int lid_plane,
               const int* extra_walls, int n_extra, Vec3 gravity,
               Kokkos::View<double**, typename Exec::memory_space>& scratch,
               Kokkos::View<double*, typename Exec::memory_space>& out) {
  using mem = typename Exec::memory_space;
  constexpr int max_extra = 4;
  const int cols = body_load_extra + 3 * n_extra;
  if (scratch.extent(0) != size_t(p.n) || scratch.extent(1) != size_t(cols))
    scratch = Kokkos::View<double**, mem>("dem::Bodies::scratch", p.n, cols);
  if (out.extent(0) != size_t(cols)) out = Kokkos::View<double*, mem>("dem::Bodies::loads", cols);
  struct Extra { int w[max_extra]; };
  Extra ex{{-1, -1, -1, -1}};
  for (int k = 0; k < n_extra && k < max_extra; ++k) ex.w[k] = extra_walls[k];
  const int ne = n_extra < max_extra ? n_extra : max_extra;
  const auto pt = p;
  const auto wl = wall_load;
  const auto sc = scratch;
  const BodyMotion b = bodies;
  const bool have_loads = wall_load.extent(0) == size_t(p.n);
  Kokkos::parallel_for(
      "dem::Bodies::scatter", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        const index_t g = index_t(pt.gid(i));
        double row[body_load_extra + 3 * max_extra] = {};
        const int role = b.roleOf(pt.species(i));
        if (role != kFree) {
          const int c = role == kLidBody ? body_load_lid : body_load_fixed;
          const real m = pt.mass(i);
          row[c + 0] += double(pt.f(i, 0) - m * gravity.x);
          row[c + 1] += double(pt.f(i, 1) - m * gravity.y);
          row[c + 2] += double(pt.f(i, 2) - m * gravity.z);
        }
        if (have_loads) {
          const auto add = [&](int wall, int c) {
            if (wall < 0) return;
            const int wc = wall_load_columns * wall;
            for (int d = 0; d < 3; ++d) row[c + d] += double(wl(i, wc + d));
          };
          add(fixed_plane, body_load_fixed);
          add(lid_plane, body_load_lid);
          for (int k = 0; k < ne; ++k) add(ex.w[k], body_load_extra + 3 * k);
        }
        for (int c = 0; c < body_load_extra + 3 * ne; ++c) sc(g, c) = row[c];
      });
  const auto o = out;
  const index_t n = p.n;
  Kokkos::parallel_for(
      "dem::Bodies::sum", Kokkos::RangePolicy<Exec>(0, 1), KOKKOS_LAMBDA(const index_t) {
        // Every column summed in id order, all columns in one pass over the rows (a pass per
        // column read the whole table up to 12 times; docs/performance.md: the dry shear cell's
        // integrate phase 39 -> 34 ns per particle-step).
        const int nc = body_load_extra + 3 * ne;
        double s[body_load_extra + 3 * max_extra] = {};
        for (index_t g = 0; g < n; ++g)
          for (int c = 0; c < nc; ++c) s[c] += sc(g, c);
        for (int c = 0; c < nc; ++c) o(c) = s[c];
      });
}

}  // namespace dem
