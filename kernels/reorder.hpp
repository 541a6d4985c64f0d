// Spatial reorder: renumber particles cell by cell (cells in CellList::visitRank order, the axis
// with the most cells slowest; inside a cell by current index), so neighbours are close in memory
// and each thread's contiguous block of indices is a slab across the longest dimension.
// perm(new) = old index.
// Every Particles View is permuted row-wise through a reused scratch buffer and copied back, so
// Views held elsewhere stay valid. The cell list is patched in place (positions are unchanged),
// so a detection can follow without re-binning. Other per-particle arrays (wall history, ...)
// are permuted by the caller with permuteRows(view, reorderer.perm, n, scratch).
#pragma once
#include <Kokkos_Core.hpp>
#include <stdexcept>

#include "dem/particles.hpp"
#include "kernels/cell_list.hpp"

namespace dem {

/// v(new row k) <- v(old row perm(k)) for k < n; v is a 1-D, [n][3] or [n][k] View. scratch is
/// grown to v's shape as needed and reused.
template <class Exec, class V>
void permuteRows(V& v, const Kokkos::View<index_t*, typename Exec::memory_space>& perm, index_t n, V& scratch) {
  static_assert(V::rank == 1 || V::rank == 2, "dem::permuteRows: 1-D or 2-D Views only");
  using Range = Kokkos::RangePolicy<Exec>;
  if (n == 0) return;
  if (v.extent(0) < size_t(n) || perm.extent(0) < size_t(n))
    throw std::runtime_error("dem::permuteRows: View or permutation shorter than n");
  if constexpr (V::rank == 1) {
    if (scratch.extent(0) < size_t(n)) scratch = V(detail::noInit("dem::permuteRows::scratch"), n);
  } else if constexpr (V::rank_dynamic == 2) {
    if (scratch.extent(0) < size_t(n) || scratch.extent(1) != v.extent(1))
      scratch = V(detail::noInit("dem::permuteRows::scratch"), n, v.extent(1));
  } else {
    if (scratch.extent(0) < size_t(n)) scratch = V(detail::noInit("dem::permuteRows::scratch"), n);
  }
  const auto s = scratch;
  const auto d = v;
  Kokkos::parallel_for("dem::permuteRows::gather", Range(0, n).set_chunk_size(256), KOKKOS_LAMBDA(const index_t k) {
    if constexpr (V::rank == 1) {
      s(k) = d(perm(k));
    } else {
      for (size_t c = 0; c < d.extent(1); ++c) s(k, c) = d(perm(k), c);
    }
  });
  Kokkos::parallel_for("dem::permuteRows::copy", Range(0, n).set_chunk_size(256), KOKKOS_LAMBDA(const index_t k) {
    if constexpr (V::rank == 1) {
      d(k) = s(k);
    } else {
      for (size_t c = 0; c < d.extent(1); ++c) d(k, c) = s(k, c);
    }
  });
}

template <class Exec>
struct Reorderer {
  using memory_space = typename Exec::memory_space;
  template <class T> using View = Kokkos::View<T, memory_space>;
  View<index_t*> perm;     ///< [n] new index -> old index
  View<index_t*> inverse;  ///< [n] old index -> new index
  View<double* [3]> s_x;   // scratch buffers, reused
  View<real* [3]> s_v3;
  View<real*> s_r;
  View<int*> s_i;
  View<gid_t*> s_g;
  View<index_t*> s_c;
  View<index_t*> by_rank;  ///< [n_cells] cell visited at rank r
  View<index_t*> start;    ///< [n_cells + 1] first new index of each cell's particles

  /// perm: the cells' particles (ascending index inside a cell), the cells visited in
  /// CellList::visitRank order (the axis with the most cells slowest).
  void compute(const CellList<Exec>& cells) {
    const index_t n = cells.n_particles, nc = cells.n_cells;
    if (perm.extent(0) != size_t(n)) {
      perm = View<index_t*>(detail::noInit("dem::Reorderer::perm"), n);
      inverse = View<index_t*>(detail::noInit("dem::Reorderer::inverse"), n);
    }
    if (by_rank.extent(0) != size_t(nc)) {
      by_rank = View<index_t*>(detail::noInit("dem::Reorderer::by_rank"), nc);
      start = View<index_t*>(detail::noInit("dem::Reorderer::start"), nc + 1);
    }
    using Range = Kokkos::RangePolicy<Exec>;
    const auto p = perm, inv = inverse, cp = cells.cell_particles, off = cells.cell_offsets;
    const auto br = by_rank, st = start;
    const CellList<Exec> cl = cells;
    Kokkos::parallel_for("dem::Reorderer::rank", Range(0, nc).set_chunk_size(256),
                         KOKKOS_LAMBDA(const index_t c) { br(cl.visitRank(c)) = c; });
    Kokkos::parallel_scan("dem::Reorderer::start", Range(0, nc),
                          KOKKOS_LAMBDA(const index_t r, index_t& upd, const bool final) {
                            const index_t c = br(r);
                            if (final) st(c) = upd;
                            upd += off(c + 1) - off(c);
                          });
    Kokkos::parallel_for("dem::Reorderer::compute", Range(0, nc).set_chunk_size(64),
                         KOKKOS_LAMBDA(const index_t c) {
                           for (index_t q = off(c); q < off(c + 1); ++q) {
                             const index_t k = st(c) + (q - off(c));
                             p(k) = cp(q);
                             inv(cp(q)) = k;
                           }
                         });
  }

  /// Permute every View of p by perm.
  void apply(Particles<memory_space>& p) {
    const index_t n = p.n;
    permuteRows<Exec>(p.x, perm, n, s_x);
    permuteRows<Exec>(p.v, perm, n, s_v3);
    permuteRows<Exec>(p.w, perm, n, s_v3);
    permuteRows<Exec>(p.f, perm, n, s_v3);
    permuteRows<Exec>(p.t, perm, n, s_v3);
    permuteRows<Exec>(p.radius, perm, n, s_r);
    permuteRows<Exec>(p.mass, perm, n, s_r);
    permuteRows<Exec>(p.inertia, perm, n, s_r);
    permuteRows<Exec>(p.species, perm, n, s_i);
    permuteRows<Exec>(p.gid, perm, n, s_g);
    Exec().fence();
  }

  /// Renumber the cell list to the new indices (each cell's particles keep their ascending order).
  void patchCells(CellList<Exec>& cells) {
    const index_t n = cells.n_particles;
    permuteRows<Exec>(cells.cell_of, perm, n, s_c);
    const auto cp = cells.cell_particles;
    const auto inv = inverse;
    Kokkos::parallel_for("dem::Reorderer::patchCells", Kokkos::RangePolicy<Exec>(0, n).set_chunk_size(256),
                         KOKKOS_LAMBDA(const index_t q) { cp(q) = inv(cp(q)); });
    Exec().fence();
  }

  /// compute + apply + patchCells: reorder p by the cells binned from its current x.
  void reorder(CellList<Exec>& cells, Particles<memory_space>& p) {
    compute(cells);
    apply(p);
    patchCells(cells);
  }
};

}  // namespace dem
