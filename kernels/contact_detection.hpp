// Contact detection: a half list of every pair with
//     |x_j - x_i|_minimum-image < r_i + r_j + beyond(s_i, s_j)      (lengths in m)
// where beyond = skin + the interaction range of the species pair (ContactDetector::setPairRanges;
// a single `skin` for every pair without a table). A bidisperse wet bed lists each pair of small
// beads to its own bridge's rupture distance, not to that of the large ones (the shear cell 7.6c:
// 31 % fewer slots).
// listed once, in the row of the partner with the smaller global id (gid(i) < gid(j)), in CSR
// rows with partners by increasing gid, plus `first` per slot and the transposed index (for
// each j, the slots where it is `second`, by increasing gid of their `first`). Orientation and
// order depend on the gids alone, not on where the particles are stored: a pair's law is always
// evaluated from the same side, and each particle's force is summed in the order of its
// partners' gids, so a run is bitwise the same whatever the storage order (reorders, restarts,
// later a decomposition into processes: tests/test_storage_order.cpp). Until 2026-12-18 the
// list was oriented and sorted by current index, which made the sums follow the storage order.
//
// One sweep over the cells within each particle's reach (r_i + r_max + its widest allowance:
// CellGrid::forEachCellWithin, rows of contiguous cells in cells of half the largest cutoff; until
// 2026-12-25 the 27 cells of the largest cutoff); each pair's distance is tested once, by its
// lower-gid end:
//   sweep: each particle i writes its partners (gid(j) > gid(i)) into a fixed-capacity scratch
//          row and counts them (rows longer than the capacity are swept again in the fill; the
//          capacity follows the longest row seen, up to 64);
//   scan:  exclusive parallel_scan -> offsets;
//   fill:  particle i copies its row, sorted by partner gid (insertion sort, rows are short), and
//          counts each partner j's transposed entry with an atomic increment (an integer count,
//          so the result does not depend on the order);
//   transpose: scan of those counts -> tr_offsets; each slot s = (i, j) takes a place in j's
//          segment with an atomic cursor, then each segment is sorted by gid(first), so the final
//          transposed index is deterministic whatever order the atomics ran in.
// (Earlier versions tested every pair from both ends, in two sweeps: 596 ns per particle on the
// 1e5 bench bed, serial; one-sided tests 440; one sweep with row ranges: see docs/benchmarks.md.)
// Cost (measured, 200k random particles, radii 0.5-1, phi ~0.55, after a reorder, one core under
// load): cell binning ~22 ns/particle, detection ~1.1 us/particle (two 27-cell sweeps, ~78
// candidates each). Amortised over the 10-50 steps between rebuilds this is tens of ns/step.
// Every row is written by one thread in a fixed order, so the lists are identical for any
// backend and thread count. Slot arrays live in capacity buffers reused across rebuilds; the list
// exposes exact-size subviews. ContactDetector double-buffers, so the previous list (and the gids
// it was built with) stays valid for the history remap.
//
// Displacement criterion (Verlet skin): rebuild when max_i |x_i - x_ref_i| > skin/2, where x_ref
// is x at the last build; then no pair can have closed the skin unseen.
#pragma once
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/particles.hpp"
#include "kernels/cell_list.hpp"

namespace dem {

/// Minimum image along each axis: d -> d - L round(d / L) on periodic axes. The common case
/// (|d| < 1.5 L: both points near the box) is two compares, no floor (a libm call without SSE4.1);
/// it is an exact odd function of d, so the pair predicate below is symmetric in (a, b).
struct MinImage {
  double L[3] = {1, 1, 1}, invL[3] = {1, 1, 1};
  bool per[3] = {false, false, false};
  MinImage() = default;
  explicit MinImage(const Domain& dom) {
    for (int k = 0; k < 3; ++k) {
      L[k] = dom.hi[k] - dom.lo[k];
      invL[k] = 1.0 / L[k];
      per[k] = dom.periodic[k];
    }
  }
  KOKKOS_INLINE_FUNCTION double operator()(int k, double d) const {
    if (!per[k]) return d;
    const double h = 0.5 * L[k];
    if (d > h) {
      d -= L[k];
      if (d > h) d -= L[k] * math::floor(d * invL[k] + 0.5);
    } else if (d < -h) {
      d += L[k];
      if (d < -h) d -= L[k] * math::floor(d * invL[k] + 0.5);
    }
    return d;
  }
};

/// The detection predicate |x_b - x_a|^2 < (r_a + r_b + skin)^2 (minimum image, double), always
/// evaluated with the smaller gid as `a`, so builder and oracle agree bit for bit (it is also
/// symmetric in (a, b): MinImage is an exact odd function).
struct PairCutoff {
  MinImage img;
  double skin = 0;
  KOKKOS_INLINE_FUNCTION bool operator()(const double xa[3], double ra, const double xb[3], double rb) const {
    return within(xa, ra, xb, rb, skin);
  }
  /// The same with the gap allowance of this pair (`beyond`: PairReach).
  KOKKOS_INLINE_FUNCTION bool within(const double xa[3], double ra, const double xb[3], double rb,
                                     double beyond) const {
    const double d0 = img(0, xb[0] - xa[0]), d1 = img(1, xb[1] - xa[1]), d2 = img(2, xb[2] - xa[2]);
    const double c = ra + rb + beyond;
    return d0 * d0 + d1 * d1 + d2 * d2 < c * c;
  }
};

/// The gap up to which a pair is listed, per species pair: skin + the pair's interaction range
/// (row-major ns x ns). ns = 0: `skin` for every pair. Symmetric by construction.
template <class Mem>
struct PairReach {
  Kokkos::View<double*, Mem> beyond;  ///< [ns x ns]
  Kokkos::View<double*, Mem> widest;  ///< [ns]: the largest beyond(a, .) of each species a
  int ns = 0;
  double skin = 0;  ///< the allowance of every pair when ns = 0
  double rmax = 0;  ///< the largest radius: a search from particle i reaches r_i + rmax + widest(s_i)
};

/// Storage behind one ContactList: capacity buffers plus the state at build time.
template <class Mem>
struct ContactBuffers {
  template <class T> using View = Kokkos::View<T, Mem>;
  ContactList<Mem> list;
  View<index_t*> first_cap, second_cap, tr_cap;  ///< capacity >= list.n_slots
  View<index_t*> tr_cursor;                      ///< [n] fill cursors of the transpose (scratch)
  View<index_t*> row_scratch;                    ///< [n x row_capacity] partners found by the sweep
  index_t row_capacity = 16;                     ///< grows to the longest row seen (at most 64)
  View<gid_t*> gid;                              ///< gid of each index at this build
  View<double* [3]> x_ref;                       ///< positions at this build
  /// Make room for ns slots and point the list's slot arrays at exact-size subviews.
  void sizeSlots(index_t ns);
};

namespace detail {
template <class V> void ensureExtent(V& v, size_t n, const char* label) {
  if (v.extent(0) != n) v = V(detail::noInit(label), n);
}
template <class V> void ensureCapacity(V& v, size_t n, const char* label) {
  if (v.extent(0) < n) v = V(detail::noInit(label), n + n / 4 + 64);
}
template <class Exec>
index_t exclusiveScanInPlace(const char* label, const Kokkos::View<index_t*, typename Exec::memory_space>& a,
                             index_t n) {
  Kokkos::parallel_scan(label, Kokkos::RangePolicy<Exec>(0, n + 1),
                        KOKKOS_LAMBDA(const index_t i, index_t& upd, const bool final) {
                          const index_t v = i < n ? a(i) : 0;
                          if (final) a(i) = upd;
                          upd += v;
                        });
  index_t total = 0;
  Kokkos::deep_copy(total, Kokkos::subview(a, n));
  return total;
}
}  // namespace detail

template <class Mem>
void ContactBuffers<Mem>::sizeSlots(index_t ns) {
  list.n_slots = ns;
  detail::ensureCapacity(first_cap, ns, "dem::ContactList::first");
  detail::ensureCapacity(second_cap, ns, "dem::ContactList::second");
  detail::ensureCapacity(tr_cap, ns, "dem::ContactList::tr_slots");
  const auto sl = std::make_pair(index_t(0), ns);
  list.first = Kokkos::subview(first_cap, sl);
  list.second = Kokkos::subview(second_cap, sl);
  list.tr_slots = Kokkos::subview(tr_cap, sl);
}

/// The partners particle i lists (gid(j) > gid(i), within the pair's allowance, not two ghosts),
/// as plain pointers and values: a kernel copies it into a local, so its candidate loop reloads
/// nothing from the closure after each store (measured: the loop did, ~8 % of its time on one load).
template <class Mem>
struct PartnerSearch {
  CellGrid grid;
  PairCutoff cut;
  const index_t* cell_particles = nullptr;
  const double* x = nullptr;
  size_t xs0 = 3, xs1 = 1;  ///< x's strides (any layout)
  const real* radius = nullptr;
  const gid_t* gid = nullptr;
  const int* species = nullptr;
  const double* beyond = nullptr;  ///< [ns x ns] (PairReach; ns = 0: `all` for every pair)
  const double* widest = nullptr;
  int ns = 0;
  double all = 0, rmax = 0;
  index_t own = 0;

  template <class Exec>
  PartnerSearch(const CellList<Exec>& cells, const Kokkos::View<double* [3], Mem>& xv,
                const Kokkos::View<real*, Mem>& r, const Kokkos::View<gid_t*, Mem>& g,
                const Kokkos::View<int*, Mem>& sp, const Domain& dom, const PairReach<Mem>& reach, index_t owned)
      : grid(cells.grid()), cut{MinImage(dom), reach.skin}, cell_particles(cells.cell_particles.data()),
        x(xv.data()), xs0(xv.stride(0)), xs1(xv.stride(1)), radius(r.data()), gid(g.data()),
        species(reach.ns > 0 ? sp.data() : nullptr), beyond(reach.beyond.data()), widest(reach.widest.data()),
        ns(reach.ns), all(reach.skin), rmax(reach.rmax), own(owned) {}

  KOKKOS_INLINE_FUNCTION double pos(index_t j, int k) const { return x[size_t(j) * xs0 + size_t(k) * xs1]; }

  /// hit(j) for each partner of i, in the cells' order.
  template <class Hit>
  KOKKOS_INLINE_FUNCTION void forEachPartner(index_t i, const Hit& hit) const {
    const double xi[3] = {pos(i, 0), pos(i, 1), pos(i, 2)}, ri = radius[i];
    const gid_t gi = gid[i];
    const int si = ns > 0 ? species[i] : 0;
    const double* const bi = ns > 0 ? beyond + size_t(si) * size_t(ns) : nullptr;
    // The farthest partner centre, with a margin for the rounding of the cell coordinates.
    const double reach = (ri + rmax + (ns > 0 ? widest[si] : all)) * (1.0 + 1e-9);
    const bool ghost_i = i >= own;
    grid.forEachCellWithin(xi, reach, [&](const index_t q0, const index_t q1) {
      for (index_t q = q0; q < q1; ++q) {
        const index_t j = cell_particles[q];
        if (gid[j] <= gi) continue;  // each pair is tested once, by its lower gid
        if (ghost_i && j >= own) continue;
        const double xj[3] = {pos(j, 0), pos(j, 1), pos(j, 2)};
        if (cut.within(xi, ri, xj, radius[j], ns > 0 ? bi[species[j]] : all)) hit(j);
      }
    });
  }
};

/// Build buf.list from a cell list binned from the same x (any cell size); gid:
/// the particles' global ids (distinct), which orient and order the list.
template <class Exec>
void detectContacts(const CellList<Exec>& cells, const Kokkos::View<double* [3], typename Exec::memory_space>& x,
                    const Kokkos::View<real*, typename Exec::memory_space>& radius,
                    const Kokkos::View<gid_t*, typename Exec::memory_space>& gid, index_t n, const Domain& dom,
                    const PairReach<typename Exec::memory_space>& reach,
                    const Kokkos::View<int*, typename Exec::memory_space>& species,
                    ContactBuffers<typename Exec::memory_space>& buf, index_t owned = -1) {
  // owned >= 0: particles [owned, n) are another rank's ghosts, whose pairs among themselves that
  // rank lists; here only pairs with a particle below `owned`.
  const index_t own = owned < 0 ? n : owned;
  using Range = Kokkos::RangePolicy<Exec>;
  const int chunk = 64;
  auto& L = buf.list;
  L.n_particles = n;
  detail::ensureExtent(L.offsets, n + 1, "dem::ContactList::offsets");
  detail::ensureExtent(L.tr_offsets, n + 1, "dem::ContactList::tr_offsets");
  const auto off = L.offsets, troff = L.tr_offsets;
  const PartnerSearch<typename Exec::memory_space> search(cells, x, radius, gid, species, dom, reach, own);
  // One sweep: each row's partners go to a fixed-capacity scratch row as they are found (and are
  // counted beyond it); the fill then copies and sorts, re-sweeping only rows that overflowed.
  const index_t cap = buf.row_capacity;
  detail::ensureExtent(buf.row_scratch, size_t(n) * size_t(cap), "dem::ContactList::row_scratch");
  const auto scr = buf.row_scratch;
  index_t* const scr_p = scr.data();
  index_t longest = 0;
  Kokkos::parallel_reduce("dem::detectContacts::sweep", Range(0, n).set_chunk_size(chunk),
                          KOKKOS_LAMBDA(const index_t i, index_t& mx) {
                            const auto srch = search;  // locals: the loop reloads no closure member
                            index_t* const row = scr_p + size_t(i) * size_t(cap);
                            index_t up = 0;
                            srch.forEachPartner(i, [&](const index_t j) {
                              if (up < cap) row[up] = j;
                              ++up;
                            });
                            off(i) = up;
                            if (up > mx) mx = up;
                          },
                          Kokkos::Max<index_t>(longest));
  const index_t ns = detail::exclusiveScanInPlace<Exec>("dem::detectContacts::scan", off, n);
  buf.sizeSlots(ns);
  detail::ensureExtent(buf.tr_cursor, size_t(n), "dem::ContactList::tr_cursor");
  const auto first = L.first, second = L.second, tr = L.tr_slots, cur = buf.tr_cursor;
  Kokkos::deep_copy(Exec(), troff, index_t(0));
  Kokkos::deep_copy(Exec(), cur, index_t(0));
  Kokkos::parallel_for("dem::detectContacts::fill", Range(0, n).set_chunk_size(chunk),
                       KOKKOS_LAMBDA(const index_t i) {
                         const index_t u0 = off(i), u1 = off(i + 1);
                         if (u1 - u0 <= cap) {
                           const size_t row = size_t(i) * size_t(cap);
                           for (index_t a = u0; a < u1; ++a) second(a) = scr(row + size_t(a - u0));
                         } else {  // overflowed its scratch row: sweep again, writing directly
                           const auto srch = search;
                           index_t u = u0;
                           srch.forEachPartner(i, [&](const index_t j) { second(u++) = j; });
                         }
                         for (index_t a = u0; a < u1; ++a) {  // insertion sort by gid (rows are short)
                           first(a) = i;
                           const index_t v = second(a);
                           const gid_t gv = gid(v);
                           index_t b = a;
                           for (; b > u0 && gid(second(b - 1)) > gv; --b) second(b) = second(b - 1);
                           second(b) = v;
                           Kokkos::atomic_add(&troff(v), index_t(1));  // an integer count: order-free
                         }
                       });
  // Next build: room for the longest row seen (bounded, so that a few huge particles among many
  // small ones re-sweep their rows instead of inflating n x capacity).
  if (longest > cap) buf.row_capacity = longest < index_t(64) ? longest : index_t(64);
  const index_t nt = detail::exclusiveScanInPlace<Exec>("dem::detectContacts::tr_scan", troff, n);
  if (ns != nt) throw std::logic_error("dem::detectContacts: transposed count differs from the slot count");
  Kokkos::parallel_for("dem::detectContacts::transpose", Range(0, n).set_chunk_size(chunk),
                       KOKKOS_LAMBDA(const index_t i) {
                         for (index_t s = off(i); s < off(i + 1); ++s) {
                           const index_t j = second(s);
                           tr(troff(j) + Kokkos::atomic_fetch_add(&cur(j), index_t(1))) = s;
                         }
                       });
  Kokkos::parallel_for("dem::detectContacts::transpose_sort", Range(0, n).set_chunk_size(chunk),
                       KOKKOS_LAMBDA(const index_t j) {  // the atomics' order is arbitrary: sort by gid(first)
                         const index_t l0 = troff(j), l1 = troff(j + 1);
                         for (index_t a = l0 + 1; a < l1; ++a) {
                           const index_t v = tr(a);
                           const gid_t gv = gid(first(v));
                           index_t b = a;
                           for (; b > l0 && gid(first(tr(b - 1))) > gv; --b) tr(b) = tr(b - 1);
                           tr(b) = v;
                         }
                       });
  Exec().fence();
}

/// max_i |x_i - x_ref_i| (minimum image) [m].
template <class Exec>
double maxDisplacement(const Kokkos::View<double* [3], typename Exec::memory_space>& x,
                       const Kokkos::View<double* [3], typename Exec::memory_space>& x_ref, index_t n,
                       const Domain& dom) {
  double m2 = 0;
  const MinImage img(dom);
  Kokkos::parallel_reduce("dem::maxDisplacement", Kokkos::RangePolicy<Exec>(0, n).set_chunk_size(256),
                          KOKKOS_LAMBDA(const index_t i, double& m) {
                            double d2 = 0;
                            for (int k = 0; k < 3; ++k) {
                              const double d = img(k, x(i, k) - x_ref(i, k));
                              d2 += d * d;
                            }
                            if (d2 > m) m = d2;
                          },
                          Kokkos::Max<double>(m2));
  return std::sqrt(m2);
}

/// Cell list + double-buffered contact lists + displacement criterion.
/// Typical step: if (det.needsRebuild(p, dom)) { det.buildCells(p, dom); [reorder: apply a
/// Reorderer to det.cells and p]; det.detect(p, dom); remapHistory(det.previous()..., det.list()...); }
template <class Exec>
struct ContactDetector {
  using memory_space = typename Exec::memory_space;
  double skin = 0;        ///< skin distance [m]
  /// Interaction range beyond contact [m] (liquid bridges, van der Waals, JKR necks): pairs are
  /// listed up to r_i + r_j + range + skin, so a live non-contact interaction is never dropped.
  double range = 0;
  /// Per species pair: skin + that pair's range (setPairRanges); empty: skin + range for every pair.
  Kokkos::View<double*, memory_space> beyond, widest;
  int n_species = 0;
  /// Cells of (2 r_max + skin + range) x cell_fraction: the search visits the cells within each
  /// particle's reach (CellGrid::forEachCellWithin), so smaller cells mean fewer candidates, more
  /// cell ranges. (Measured on the shear cell, the settled bed and the tumbler: docs/performance.md.)
  double cell_fraction = 0.5;
  double rmax = 0;        ///< the largest radius at the last buildCells
  CellList<Exec> cells;
  ContactBuffers<memory_space> buf[2];
  int cur = 1;            ///< index of the current buffer
  long builds = 0;
  index_t owned = -1;     ///< >= 0: particles from here on are ghosts (pairs of two ghosts not listed)

  explicit ContactDetector(double skin_ = 0) : skin(skin_) {}

  /// List each species pair (a, b) up to its own gap skin + range_ab[a * ns + b] (host values, each
  /// <= range; symmetric) instead of skin + range for all: fewer slots where one pair of species
  /// reaches much farther than the others. Call after setting skin.
  void setPairRanges(const std::vector<double>& range_ab, int ns) {
    if (range_ab.size() != size_t(ns) * size_t(ns)) throw std::logic_error("setPairRanges: need ns x ns ranges");
    n_species = ns;
    beyond = Kokkos::View<double*, memory_space>("dem::ContactDetector::beyond", range_ab.size());
    widest = Kokkos::View<double*, memory_space>("dem::ContactDetector::widest", size_t(ns));
    auto h = Kokkos::create_mirror_view(beyond);
    auto w = Kokkos::create_mirror_view(widest);
    for (int a = 0; a < ns; ++a) {
      w(a) = skin;
      for (int b = 0; b < ns; ++b) {
        const size_t k = size_t(a) * size_t(ns) + size_t(b);
        h(k) = skin + range_ab[k];
        w(a) = h(k) > w(a) ? h(k) : w(a);
      }
    }
    Kokkos::deep_copy(beyond, h);
    Kokkos::deep_copy(widest, w);
  }
  PairReach<memory_space> reach() const { return {beyond, widest, n_species, skin + range, rmax}; }

  const ContactList<memory_space>& list() const { return buf[cur].list; }
  const Kokkos::View<gid_t*, memory_space>& gid() const { return buf[cur].gid; }
  /// The list before the last detect() (valid until the next detect()), with its gids.
  const ContactList<memory_space>& previousList() const { return buf[1 - cur].list; }
  const Kokkos::View<gid_t*, memory_space>& previousGid() const { return buf[1 - cur].gid; }
  /// Key the current list's particles by their storage index instead of their gid (the key the
  /// history remap matches old and new slots by, which must be dense 0..n-1). For a storage that
  /// holds a sparse subset of the gids and does not move between builds: a rank's part of a
  /// decomposed run (src/simulation_parallel.hpp).
  void keyByIndex(index_t n) {
    auto& g = buf[cur].gid;
    detail::ensureExtent(g, size_t(n), "dem::ContactDetector::gid");
    Kokkos::parallel_for("dem::ContactDetector::keyByIndex", Kokkos::RangePolicy<Exec>(0, n),
                         KOKKOS_LAMBDA(const index_t i) { g(i) = gid_t(i); });
    Exec().fence();
  }

  /// Bin particles in cells of (2 r_max + skin + range) x fraction (default: cell_fraction; the
  /// reorder bins in whole cutoffs, fraction 1: src/simulation.hpp rebuild()).
  void buildCells(const Particles<memory_space>& p, const Domain& dom, double fraction = 0) {
    double r_largest = 0;
    const auto r = p.radius;
    Kokkos::parallel_reduce("dem::ContactDetector::rmax", Kokkos::RangePolicy<Exec>(0, p.n),
                            KOKKOS_LAMBDA(const index_t i, double& m) { if (double(r(i)) > m) m = double(r(i)); },
                            Kokkos::Max<double>(r_largest));
    rmax = r_largest;
    double cut = 2 * rmax + skin + range;
    if (p.n == 0) {  // nothing to bin (an empty rank of a decomposed run): the coarsest valid grid
      cut = dom.length(0);
      for (int k = 1; k < 3; ++k) cut = cut < dom.length(k) ? cut : dom.length(k);
      cut /= 3.5;
    }
    cells.build(p.x, p.n, dom, cut > 0 ? cut : 1.0, fraction > 0 ? fraction : cell_fraction);
  }
  /// Detect contacts from `cells` (which must be binned from p's current x and indices).
  void detect(const Particles<memory_space>& p, const Domain& dom) {
    cur = 1 - cur;
    auto& b = buf[cur];
    detectContacts<Exec>(cells, p.x, p.radius, p.gid, p.n, dom, reach(), p.species, b, owned);
    detail::ensureExtent(b.gid, p.n, "dem::ContactDetector::gid");
    detail::ensureExtent(b.x_ref, p.n, "dem::ContactDetector::x_ref");
    Kokkos::deep_copy(Exec(), b.gid, p.gid);
    Kokkos::deep_copy(Exec(), b.x_ref, p.x);
    Exec().fence();
    ++builds;
  }
  void build(const Particles<memory_space>& p, const Domain& dom) {
    buildCells(p, dom);
    detect(p, dom);
  }
  /// Restore the current list exactly as saved (a checkpoint): CSR arrays, transposed index,
  /// the gids and positions at that build, and the build count. Host vectors in, device out.
  void restore(index_t n, const std::vector<index_t>& offsets, const std::vector<index_t>& first,
               const std::vector<index_t>& second, const std::vector<index_t>& tr_offsets,
               const std::vector<index_t>& tr_slots, const Kokkos::View<gid_t*, memory_space>& gid,
               const Kokkos::View<double* [3], memory_space>& x_ref, long n_builds) {
    auto& b = buf[cur];
    auto& L = b.list;
    const index_t ns = index_t(first.size());
    auto put = [](auto& view, const std::vector<index_t>& src, const char* label) {
      using V = std::decay_t<decltype(view)>;
      if (view.extent(0) < src.size()) view = V(detail::noInit(label), src.size());
      auto h = Kokkos::create_mirror_view(view);
      for (size_t k = 0; k < src.size(); ++k) h(k) = src[k];
      Kokkos::deep_copy(view, h);
    };
    L.n_particles = n;
    detail::ensureExtent(L.offsets, size_t(n) + 1, "dem::ContactList::offsets");
    detail::ensureExtent(L.tr_offsets, size_t(n) + 1, "dem::ContactList::tr_offsets");
    put(L.offsets, offsets, "dem::ContactList::offsets");
    put(L.tr_offsets, tr_offsets, "dem::ContactList::tr_offsets");
    b.sizeSlots(ns);
    put(L.first, first, "dem::ContactList::first");  // exact-size subviews: no reallocation
    put(L.second, second, "dem::ContactList::second");
    put(L.tr_slots, tr_slots, "dem::ContactList::tr_slots");
    detail::ensureExtent(b.gid, size_t(n), "dem::ContactDetector::gid");
    detail::ensureExtent(b.x_ref, size_t(n), "dem::ContactDetector::x_ref");
    Kokkos::deep_copy(b.gid, gid);
    Kokkos::deep_copy(b.x_ref, x_ref);
    builds = n_builds;
  }
  const Kokkos::View<double* [3], memory_space>& xRef() const { return buf[cur].x_ref; }
  double maxDisplacement(const Particles<memory_space>& p, const Domain& dom) const {
    return dem::maxDisplacement<Exec>(p.x, buf[cur].x_ref, p.n, dom);
  }
  bool needsRebuild(const Particles<memory_space>& p, const Domain& dom) const {
    return builds == 0 || p.n != buf[cur].list.n_particles || maxDisplacement(p, dom) > 0.5 * skin;
  }
  /// Whether the rebuild test can take a displacement measured elsewhere (kickDriftDisplacement
  /// in kernels/integrate.hpp): a list exists, for these n particles. Then needsRebuild(p, dom) is
  /// exactly needsRebuildAfter(maxDisplacement(p, dom)).
  bool tracks(const Particles<memory_space>& p) const {
    return builds > 0 && p.n == buf[cur].list.n_particles && buf[cur].x_ref.extent(0) >= size_t(p.n);
  }
  bool needsRebuildAfter(double max_displacement) const { return max_displacement > 0.5 * skin; }
};

/// Test oracle: all-pairs O(n^2) search on the host with the same predicate; same layout (each
/// pair in the row of its lower gid, rows and transposed segments by increasing partner gid).
/// With `beyond` (ns x ns, row-major) and species: the allowance of each species pair instead of skin.
template <class Mem>
ContactList<Mem> bruteForceContactList(const Kokkos::View<double* [3], Mem>& x, const Kokkos::View<real*, Mem>& radius,
                                       const Kokkos::View<gid_t*, Mem>& gid, index_t n, const Domain& dom,
                                       double skin, const Kokkos::View<int*, Mem>& species = {},
                                       const std::vector<double>& beyond = {}, int ns = 0) {
  auto hs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), species);
  const auto allowance = [&](index_t i, index_t j) { return ns > 0 ? beyond[size_t(hs(i) * ns + hs(j))] : skin; };
  auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), x);
  auto hr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), radius);
  auto hg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), gid);
  std::vector<index_t> off(n + 1, 0), first, second;
  std::vector<std::vector<index_t>> tr(n);
  const PairCutoff cut{MinImage(dom), skin};
  for (index_t i = 0; i < n; ++i) {
    std::vector<std::pair<gid_t, index_t>> row;
    const double xi[3] = {hx(i, 0), hx(i, 1), hx(i, 2)};
    for (index_t j = 0; j < n; ++j) {
      if (hg(j) <= hg(i)) continue;
      const double xj[3] = {hx(j, 0), hx(j, 1), hx(j, 2)};
      if (cut.within(xi, hr(i), xj, hr(j), allowance(i, j))) row.emplace_back(hg(j), j);
    }
    std::sort(row.begin(), row.end());
    for (const auto& [g, j] : row) {
      tr[j].push_back(index_t(second.size()));
      first.push_back(i);
      second.push_back(j);
    }
    off[i + 1] = index_t(second.size());
  }
  for (auto& t : tr)
    std::sort(t.begin(), t.end(), [&](index_t a, index_t b) { return hg(first[size_t(a)]) < hg(first[size_t(b)]); });
  ContactList<Mem> L;
  L.n_particles = n;
  L.n_slots = index_t(second.size());
  auto toView = [](const std::vector<index_t>& v, const char* label) {
    Kokkos::View<index_t*, Mem> d(std::string(label), v.size());
    auto h = Kokkos::create_mirror_view(d);
    for (size_t k = 0; k < v.size(); ++k) h(k) = v[k];
    Kokkos::deep_copy(d, h);
    return d;
  };
  std::vector<index_t> troff(n + 1, 0), trs;
  for (index_t j = 0; j < n; ++j) {
    trs.insert(trs.end(), tr[j].begin(), tr[j].end());
    troff[j + 1] = index_t(trs.size());
  }
  L.offsets = toView(off, "dem::bruteForce::offsets");
  L.first = toView(first, "dem::bruteForce::first");
  L.second = toView(second, "dem::bruteForce::second");
  L.tr_offsets = toView(troff, "dem::bruteForce::tr_offsets");
  L.tr_slots = toView(trs, "dem::bruteForce::tr_slots");
  return L;
}

}  // namespace dem
