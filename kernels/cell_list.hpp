// Uniform-grid cell list: particles binned by count -> exclusive scan -> fill, then each cell's
// indices sorted ascending so the list is identical for every backend and thread count.
//
// Grid: per axis n_k = floor(L_k / (h_min (1 + 1e-10))) cells (at least 1) of size h_k = L_k / n_k
// >= h_min, so any pair closer than h_min lies in the same or adjacent cells (the 1e-10 margin
// absorbs rounding in the cell coordinate). Periodic axes wrap coordinates into [lo, hi) and must
// be >= 3 h_min long; non-periodic axes clamp outliers into the edge cells (clamping is monotone,
// so adjacency is preserved). Cell id = ix + nx (iy + ny iz). The contact search bins in cells
// finer than its cutoff (build's `fraction`) and visits the cells within each particle's reach
// (forEachCellWithin); forEachNeighborCell's 27 cells need fraction 1.
#pragma once
#include <Kokkos_Core.hpp>
#include <stdexcept>
#include <string>

#include "dem/domain.hpp"
#include "dem/math.hpp"
#include "dem/types.hpp"

namespace dem {
namespace detail {
/// Allocation property: labelled, uninitialised (Kokkos 3.4 wants a std::string label here).
inline auto noInit(const std::string& label) { return Kokkos::view_alloc(Kokkos::WithoutInitializing, label); }
}  // namespace detail

/// A cell list's grid as plain values (no Views: a kernel copies it into locals, so its search
/// loop reads no closure members; CellList::grid()). The neighbour search of the contact detection.
struct CellGrid {
  int ncell[3] = {1, 1, 1};
  double lo[3] = {0, 0, 0};
  double inv_h[3] = {1, 1, 1};
  double h[3] = {1, 1, 1};  ///< cell size per axis [m]
  bool periodic[3] = {false, false, false};
  const index_t* offsets = nullptr;  ///< [n_cells + 1] CellList::cell_offsets

  /// Calls f(q0, q1) for ranges [q0, q1) of the cell list's particles that cover, each cell once, every cell
  /// that can hold a particle within distance `reach` of the point xi (minimum image): per axis the
  /// cells of [xi - reach, xi + reach]; rows (y, z) whose cells lie farther than reach are skipped
  /// and each row's x range is trimmed to the sphere. Conservative: coord() is monotone, edge cells
  /// of a non-periodic axis extend to infinity, and an axis the span covers whole is not pruned.
  /// Any cell size works (cells smaller than the cutoff give fewer candidates per particle).
  template <class F>
  KOKKOS_INLINE_FUNCTION void forEachCellWithin(const double xi[3], double reach, const F& f) const {
    int c0[3], c1[3];
    bool whole[3];
    double t[3];
    for (int k = 0; k < 3; ++k) {
      t[k] = (xi[k] - lo[k]) * inv_h[k];
      const double nk = double(ncell[k]), rk = reach * inv_h[k];
      const double a = t[k] - rk, b = t[k] + rk;
      // At most ncell cells (each once after the wrap), within one box length: else the whole
      // axis (also for NaN and far outliers).
      whole[k] = !(b - a < nk - 1.0) || !(a >= -nk && b < 2.0 * nk);
      c0[k] = whole[k] ? 0 : clampCell(k, int(math::floor(a)));
      c1[k] = whole[k] ? ncell[k] - 1 : clampCell(k, int(math::floor(b)));
    }
    const double r2 = reach * reach;
    for (int z = c0[2]; z <= c1[2]; ++z) {
      const double gz = axisGap(2, z, t[2], whole[2]);
      const double rz = r2 - gz * gz;
      if (rz < 0.0) continue;
      const int zw = wrapped(2, z);
      for (int y = c0[1]; y <= c1[1]; ++y) {
        const double gy = axisGap(1, y, t[1], whole[1]);
        const double ry = rz - gy * gy;
        if (ry < 0.0) continue;
        const int yw = wrapped(1, y);
        int x0 = c0[0], x1 = c1[0];
        if (!whole[0]) {  // trim the row to the sphere's chord at this (y, z)
          const double rx = math::sqrt(ry) * inv_h[0];
          const int a = clampCell(0, int(math::floor(t[0] - rx))), b = clampCell(0, int(math::floor(t[0] + rx)));
          x0 = a > x0 ? a : x0;
          x1 = b < x1 ? b : x1;
          if (x0 > x1) continue;
        }
        const index_t row = ncell[0] * (yw + ncell[1] * zw);
        const int nx = ncell[0];
        // Cells x0..x1 of the row (unwrapped, fewer than nx + 1): one range, or two across the wrap.
        if (x0 < 0 && x1 >= 0) {
          f(offsets[row + x0 + nx], offsets[row + nx]);
          x0 = 0;
        } else if (x0 < nx && x1 >= nx) {
          f(offsets[row + x0], offsets[row + nx]);
          x0 = 0;
          x1 -= nx;
        }
        const int w0 = wrapped(0, x0), w1 = wrapped(0, x1);
        f(offsets[row + w0], offsets[row + w1 + 1]);
      }
    }
  }

  /// On a non-periodic axis, c clamped into the cells (outliers live in the edge cells).
  KOKKOS_INLINE_FUNCTION int clampCell(int k, int c) const {
    if (periodic[k]) return c;
    return c < 0 ? 0 : (c >= ncell[k] ? ncell[k] - 1 : c);
  }
  /// Cell c's index along axis k after the periodic wrap (c within one box length of the box).
  KOKKOS_INLINE_FUNCTION int wrapped(int k, int c) const {
    return c < 0 ? c + ncell[k] : (c >= ncell[k] ? c - ncell[k] : c);
  }
  /// Distance [m] along axis k from the point at cell coordinate t to the cell at (unwrapped)
  /// index c; 0 inside it, for an axis searched whole, and beyond a non-periodic edge cell.
  KOKKOS_INLINE_FUNCTION double axisGap(int k, int c, double t, bool whole) const {
    if (whole) return 0.0;
    double g = 0.0;
    if (t < double(c) && (periodic[k] || c > 0)) g = double(c) - t;
    else if (t > double(c + 1) && (periodic[k] || c + 1 < ncell[k])) g = t - double(c + 1);
    return g * h[k];
  }
};

template <class Exec>
struct CellList {
  using execution_space = Exec;
  using memory_space = typename Exec::memory_space;
  template <class T> using View = Kokkos::View<T, memory_space>;

  int ncell[3] = {1, 1, 1};
  index_t n_cells = 1;
  index_t n_particles = 0;
  double lo[3] = {0, 0, 0};
  double inv_h[3] = {1, 1, 1};
  double len[3] = {1, 1, 1};
  bool periodic[3] = {false, false, false};
  /// Axes from the fastest- to the slowest-varying in the reorder's visiting order (visitRank):
  /// by ascending cell count, ties in axis order (x, y, z: the storage order for a cube).
  int visit_axes[3] = {0, 1, 2};
  View<index_t*> cell_offsets;    ///< [n_cells+1] cell c holds cell_particles(offsets(c)..offsets(c+1)-1)
  View<index_t*> cell_particles;  ///< [n] particle indices, cell-major, ascending inside a cell
  View<index_t*> cell_of;         ///< [n] cell of each particle
  View<index_t*> cell_count;      ///< [n_cells] scratch (zero between builds)

  /// Cell coordinate of x along axis k (device-callable; NaN goes to cell 0).
  KOKKOS_INLINE_FUNCTION int coord(int k, double xk) const {
    double t = (xk - lo[k]) * inv_h[k];  // in cell units
    const double nk = double(ncell[k]);
    if (periodic[k] && !(t >= 0.0 && t < nk)) {  // wrap; floor only for points far outside
      if (t < 0.0 && t >= -nk) t += nk;
      else if (t >= nk && t < 2.0 * nk) t -= nk;
      else t -= nk * math::floor(t / nk);
    }
    if (!(t >= 0.0)) return 0;
    return t >= nk ? ncell[k] - 1 : int(t);
  }
  KOKKOS_INLINE_FUNCTION index_t cellIndex(int ix, int iy, int iz) const {
    return ix + ncell[0] * (iy + ncell[1] * iz);
  }
  KOKKOS_INLINE_FUNCTION index_t cellOf(double x0, double x1, double x2) const {
    return cellIndex(coord(0, x0), coord(1, x1), coord(2, x2));
  }

  /// Rank of cell c in the order the reorder visits the cells (kernels/reorder.hpp): the axis
  /// with the most cells varies slowest. Contiguous blocks of particle indices, which is what each
  /// thread of a host backend takes in every pass, are then slabs across the longest dimension.
  /// In a drum of 4 cells depth, storage order (z slowest) made each thread's block a slab of the
  /// thin periodic depth, every particle next to the other thread's (docs/performance.md).
  KOKKOS_INLINE_FUNCTION index_t visitRank(index_t c) const {
    const int ci[3] = {int(c % ncell[0]), int((c / ncell[0]) % ncell[1]), int(c / (ncell[0] * ncell[1]))};
    const int a = visit_axes[0], b = visit_axes[1], d = visit_axes[2];
    return ci[a] + index_t(ncell[a]) * (ci[b] + index_t(ncell[b]) * ci[d]);
  }

  /// Calls f(c2) for each of the (up to) 27 cells around cell c, with periodic wrap; cells
  /// beyond a non-periodic edge are skipped. Order: dz, dy, dx from -1 to +1 (x fastest).
  template <class F>
  KOKKOS_INLINE_FUNCTION void forEachNeighborCell(index_t c, const F& f) const {
    const int cx = c % ncell[0], cy = (c / ncell[0]) % ncell[1], cz = c / (ncell[0] * ncell[1]);
    for (int dz = -1; dz <= 1; ++dz) {
      int z = cz + dz;
      if (!wrapOrSkip(2, z)) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int y = cy + dy;
        if (!wrapOrSkip(1, y)) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          int xx = cx + dx;
          if (!wrapOrSkip(0, xx)) continue;
          f(cellIndex(xx, y, z));
        }
      }
    }
  }

  /// The grid and its cell offsets as plain values, for a kernel's search loop (CellGrid).
  CellGrid grid() const {
    CellGrid g;
    for (int k = 0; k < 3; ++k) {
      g.ncell[k] = ncell[k];
      g.lo[k] = lo[k];
      g.inv_h[k] = inv_h[k];
      g.h[k] = len[k] / double(ncell[k]);
      g.periodic[k] = periodic[k];
    }
    g.offsets = cell_offsets.data();
    return g;
  }

  /// Bin x(0..n-1) in cells of about min_cell_size x fraction (fraction in (0, 1]: finer cells for
  /// forEachCellWithin; the 27-cell neighbourhoods need fraction 1). Throws std::runtime_error
  /// (host) for a periodic axis shorter than 3 x min_cell_size.
  void build(const View<double* [3]>& x, index_t n, const Domain& dom, double min_cell_size, double fraction = 1.0) {
    if (!(min_cell_size > 0)) throw std::runtime_error("dem::CellList: min_cell_size must be > 0");
    if (!(fraction > 0 && fraction <= 1)) throw std::runtime_error("dem::CellList: fraction must be in (0, 1]");
    const char* axis = "xyz";
    int nc_k[3];
    index_t total = 1;
    for (int k = 0; k < 3; ++k) {  // validate everything before touching any member
      const double L = dom.length(k);
      if (!(L > 0)) throw std::runtime_error(std::string("dem::CellList: box length along ") +
                                             axis[k] + " must be > 0");
      if (dom.periodic[k] && math::floor(L / (min_cell_size * (1.0 + 1e-10))) < 3)
        throw std::runtime_error(std::string("dem::CellList: periodic axis ") + axis[k] +
                                 " has length " + std::to_string(L) + " < 3 x cell size " +
                                 std::to_string(min_cell_size) +
                                 "; enlarge the periodic box or reduce the largest radius/skin");
      double nk = math::floor(L / (min_cell_size * fraction * (1.0 + 1e-10)));
      nk = nk < 1 ? 1 : (nk > 1024 ? 1024 : nk);  // cap keeps n_cells in index_t range
      nc_k[k] = int(nk);
      total *= nc_k[k];
    }
    // A sparse system in a big box (two impacting spheres, a drum with few particles) would
    // otherwise allocate a cell per (2 r_max + skin)^3 of empty space. Larger cells are always
    // correct (only more candidates), so coarsen the largest axis until cells <= 4 n + 64.
    const index_t cap = 4 * (n > 0 ? n : 1) + 64;
    while (total > cap) {
      int kmax = -1;
      for (int k = 0; k < 3; ++k) {
        const int floor_k = dom.periodic[k] ? 3 : 1;
        if (nc_k[k] > floor_k && (kmax < 0 || nc_k[k] > nc_k[kmax])) kmax = k;
      }
      if (kmax < 0) break;
      const int floor_k = dom.periodic[kmax] ? 3 : 1;
      total /= nc_k[kmax];
      nc_k[kmax] = nc_k[kmax] / 2 < floor_k ? floor_k : nc_k[kmax] / 2;
      total *= nc_k[kmax];
    }
    for (int k = 0; k < 3; ++k) {
      ncell[k] = nc_k[k];
      len[k] = dom.length(k);
      inv_h[k] = double(ncell[k]) / len[k];
      lo[k] = dom.lo[k];
      periodic[k] = dom.periodic[k];
    }
    n_cells = total;
    n_particles = n;
    for (int k = 0; k < 3; ++k) visit_axes[k] = k;
    for (int a = 1; a < 3; ++a)  // insertion sort by cell count: stable, so ties keep x, y, z
      for (int q = a; q > 0 && ncell[visit_axes[q - 1]] > ncell[visit_axes[q]]; --q) {
        const int t = visit_axes[q];
        visit_axes[q] = visit_axes[q - 1];
        visit_axes[q - 1] = t;
      }
    if (cell_count.extent(0) != size_t(n_cells)) {
      cell_count = View<index_t*>("dem::CellList::cell_count", n_cells);
      cell_offsets = View<index_t*>("dem::CellList::cell_offsets", n_cells + 1);
    }
    if (cell_of.extent(0) < size_t(n)) {
      cell_of = View<index_t*>(detail::noInit("dem::CellList::cell_of"), n);
      cell_particles = View<index_t*>(
          detail::noInit("dem::CellList::cell_particles"), n);
    }
    const CellList self = *this;  // device copy; never capture `this`
    const auto count = cell_count, offsets = cell_offsets, cof = cell_of, cp = cell_particles;
    const index_t nc = n_cells;
    using Range = Kokkos::RangePolicy<Exec>;
    const int chunk = 256;
    Kokkos::parallel_for("dem::CellList::build::count", Range(0, n).set_chunk_size(chunk),
                         KOKKOS_LAMBDA(const index_t i) {
                           const index_t c = self.cellOf(x(i, 0), x(i, 1), x(i, 2));
                           cof(i) = c;
                           Kokkos::atomic_add(&count(c), index_t(1));
                         });
    Kokkos::parallel_scan("dem::CellList::build::scan", Range(0, nc + 1),
                          KOKKOS_LAMBDA(const index_t c, index_t& upd, const bool final) {
                            const index_t v = c < nc ? count(c) : 0;
                            if (final) offsets(c) = upd;
                            upd += v;
                          });
    // Fill counts each cell back down to zero, leaving `count` ready for the next build.
    Kokkos::parallel_for("dem::CellList::build::fill", Range(0, n).set_chunk_size(chunk),
                         KOKKOS_LAMBDA(const index_t i) {
                           const index_t c = cof(i);
                           const index_t k = Kokkos::atomic_fetch_add(&count(c), index_t(-1)) - 1;
                           cp(offsets(c) + k) = i;
                         });
    Kokkos::parallel_for("dem::CellList::build::sort", Range(0, nc).set_chunk_size(chunk),
                         KOKKOS_LAMBDA(const index_t c) {
                           const index_t b = offsets(c), e = offsets(c + 1);
                           for (index_t a = b + 1; a < e; ++a) {  // insertion sort: cells are tiny
                             const index_t v = cp(a);
                             index_t q = a;
                             for (; q > b && cp(q - 1) > v; --q) cp(q) = cp(q - 1);
                             cp(q) = v;
                           }
                         });
    Exec().fence();
  }

 private:
  KOKKOS_INLINE_FUNCTION bool wrapOrSkip(int k, int& c) const {
    if (c >= 0 && c < ncell[k]) return true;
    if (!periodic[k]) return false;
    c = c < 0 ? c + ncell[k] : c - ncell[k];
    return true;
  }
};

}  // namespace dem
