// Neighbour machinery: cell list, contact detection (vs an all-pairs oracle), transposed index,
// Serial-vs-OpenMP determinism, reorder, history remap and the displacement criterion.
// All comparisons are exact: the lists are integer data and history is copied, not computed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include "dem/contact.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/history_remap.hpp"
#include "kernels/reorder.hpp"

namespace t_neighbors {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using Mem = Kokkos::HostSpace;
using HostP = Particles<Mem>;
using gid_t = dem::gid_t;  // hides POSIX ::gid_t, which `using namespace dem` makes ambiguous

Domain makeDomain(bool px, bool py, bool pz) {
  Domain d;
  const double lo[3] = {-3.0, 0.0, 1.5}, len[3] = {20.0, 17.3, 21.7};
  const bool per[3] = {px, py, pz};
  for (int k = 0; k < 3; ++k) {
    d.lo[k] = lo[k];
    d.hi[k] = lo[k] + len[k];
    d.periodic[k] = per[k];
  }
  return d;
}

/// ~2000 random particles, radii uniform in [0.5, 1.0] (volume fraction ~0.5 incl. overlaps);
/// some exactly on lo/hi of each axis and within 1e-12 of it; on non-periodic axes a few lie
/// just outside the box (the cell list clamps them). Gids are a random permutation of 0..n-1.
HostP makePacking(const Domain& d, unsigned seed, index_t n = 2000) {
  HostP p(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<gid_t> g(n);
  std::iota(g.begin(), g.end(), gid_t(0));
  std::shuffle(g.begin(), g.end(), rng);
  for (index_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) p.x(i, k) = d.lo[k] + u(rng) * d.length(k);
    p.radius(i) = real(0.5 + 0.5 * u(rng));
    p.mass(i) = real(i + 1);
    p.inertia(i) = real(2 * i + 1);
    p.species(i) = int(i % 3);
    for (int k = 0; k < 3; ++k) p.v(i, k) = real(i * 3 + k);
    p.gid(i) = g[i];
  }
  for (index_t i = 0; i < std::min<index_t>(60, n); ++i) {  // boundary cases, cycling through axes and kinds
    const int k = i % 3;
    switch ((i / 3) % 5) {
      case 0: p.x(i, k) = d.lo[k]; break;
      case 1: p.x(i, k) = d.hi[k]; break;  // periodic: same point as lo
      case 2: p.x(i, k) = d.lo[k] + 1e-12; break;
      case 3: p.x(i, k) = d.hi[k] - 1e-12; break;
      case 4: p.x(i, k) = d.periodic[k] ? std::nextafter(d.hi[k], d.lo[k]) : d.hi[k] + 0.4; break;
    }
  }
  return p;
}

std::vector<index_t> toVec(const Kokkos::View<index_t*, Mem>& v, index_t n) {
  return std::vector<index_t>(v.data(), v.data() + n);
}

void expectSameList(const ContactList<Mem>& a, const ContactList<Mem>& b) {
  ASSERT_EQ(a.n_particles, b.n_particles);
  ASSERT_EQ(a.n_slots, b.n_slots);
  const index_t n = a.n_particles, s = a.n_slots;
  EXPECT_EQ(toVec(a.offsets, n + 1), toVec(b.offsets, n + 1));
  EXPECT_EQ(toVec(a.first, s), toVec(b.first, s));
  EXPECT_EQ(toVec(a.second, s), toVec(b.second, s));
  EXPECT_EQ(toVec(a.tr_offsets, n + 1), toVec(b.tr_offsets, n + 1));
  EXPECT_EQ(toVec(a.tr_slots, s), toVec(b.tr_slots, s));
}

/// Structural checks derived from the definition alone (not from the builder): each pair in the
/// row of its lower gid, rows by increasing partner gid, transposed segments by gid of `first`.
void expectConsistent(const ContactList<Mem>& L, const Kokkos::View<gid_t*, Mem>& gid) {
  const index_t n = L.n_particles, ns = L.n_slots;
  ASSERT_EQ(L.offsets(0), 0);
  ASSERT_EQ(L.offsets(n), ns);
  std::vector<int> seen(ns, 0);
  for (index_t i = 0; i < n; ++i)
    for (index_t s = L.offsets(i); s < L.offsets(i + 1); ++s) {
      EXPECT_EQ(L.first(s), i);
      EXPECT_GT(gid(L.second(s)), gid(i));
      if (s > L.offsets(i)) { EXPECT_GT(gid(L.second(s)), gid(L.second(s - 1))); }
    }
  ASSERT_EQ(L.tr_offsets(0), 0);
  ASSERT_EQ(L.tr_offsets(n), ns);
  for (index_t j = 0; j < n; ++j)
    for (index_t q = L.tr_offsets(j); q < L.tr_offsets(j + 1); ++q) {
      const index_t s = L.tr_slots(q);
      ASSERT_GE(s, 0);
      ASSERT_LT(s, ns);
      ++seen[s];
      EXPECT_EQ(L.second(s), j);
      if (q > L.tr_offsets(j)) { EXPECT_GT(gid(L.first(s)), gid(L.first(L.tr_slots(q - 1)))); }
    }
  for (index_t s = 0; s < ns; ++s) EXPECT_EQ(seen[s], 1) << "slot " << s;
}

const Domain kDomains[] = {makeDomain(true, true, true), makeDomain(false, false, false),
                           makeDomain(true, false, true)};

template <class Exec>
class Neighbors : public ::testing::Test {};
using Spaces = ::testing::Types<Kokkos::Serial, Kokkos::DefaultHostExecutionSpace>;
TYPED_TEST_SUITE(Neighbors, Spaces);

TYPED_TEST(Neighbors, CellListBinsEveryParticleOnceInItsCell) {
  using Exec = TypeParam;
  for (const Domain& d : kDomains) {
    HostP p = makePacking(d, 7);
    CellList<Exec> cl;
    cl.build(p.x, p.n, d, 2.1);
    std::vector<int> seen(p.n, 0);
    for (index_t c = 0; c < cl.n_cells; ++c)
      for (index_t q = cl.cell_offsets(c); q < cl.cell_offsets(c + 1); ++q) {
        const index_t i = cl.cell_particles(q);
        ++seen[i];
        EXPECT_EQ(cl.cell_of(i), c);
        if (q > cl.cell_offsets(c)) { EXPECT_LT(cl.cell_particles(q - 1), i); }
        // Independent check: the (wrapped, clamped) coordinate lies in the cell's slab.
        const int ic[3] = {c % cl.ncell[0], (c / cl.ncell[0]) % cl.ncell[1], c / (cl.ncell[0] * cl.ncell[1])};
        for (int k = 0; k < 3; ++k) {
          const double h = d.length(k) / cl.ncell[k];
          EXPECT_GE(h, 2.1);
          double xk = d.periodic[k] ? d.wrap(k, p.x(i, k)) : p.x(i, k);
          xk = std::min(std::max(xk, d.lo[k]), d.hi[k]);
          const double tol = 1e-9;  // rounding of the cell coordinate (|x| ~ 20, eps ~ 1e-16)
          EXPECT_GE(xk, d.lo[k] + ic[k] * h - tol);
          EXPECT_LE(xk, d.lo[k] + (ic[k] + 1) * h + tol);
        }
      }
    for (index_t i = 0; i < p.n; ++i) EXPECT_EQ(seen[i], 1);
  }
}

TYPED_TEST(Neighbors, PeriodicAxisWithFewerThanThreeCellsThrows) {
  using Exec = TypeParam;
  Domain d = makeDomain(true, true, true);
  HostP p = makePacking(d, 3, 50);
  CellList<Exec> cl;
  // 6.5 gives 3 x 2 x 3 cells (lengths 20, 17.3, 21.7): y is periodic with only 2.
  EXPECT_THROW(cl.build(p.x, p.n, d, 6.5), std::runtime_error);
  d.periodic[1] = false;
  EXPECT_NO_THROW(cl.build(p.x, p.n, d, 6.5));  // non-periodic axes may have 1-2 cells
  EXPECT_EQ(cl.ncell[1], 2);
}

TYPED_TEST(Neighbors, CellListDetectionEqualsBruteForce) {
  using Exec = TypeParam;
  for (const Domain& d : kDomains) {
    HostP p = makePacking(d, 11);
    const double skin = 0.1;
    ContactDetector<Exec> det(skin);
    det.build(p, d);
    const auto ref = bruteForceContactList<Mem>(p.x, p.radius, p.gid, p.n, d, skin);
    EXPECT_GT(ref.n_slots, 2 * p.n);  // a meaningful packing: several contacts per particle
    expectConsistent(det.list(), p.gid);
    expectSameList(det.list(), ref);
    // Rebuild into the other buffer and then back into the first (capacity reuse path).
    det.build(p, d);
    det.build(p, d);
    expectSameList(det.list(), ref);
  }
}

// Rows longer than the sweep's scratch capacity (16 at the first build, at most 64 later): a few
// big spheres (radius 4) among 3000 small ones (radius 0.5) have 100+ partners each, and have
// the lowest gids so that every partner is in their row. The first build overflows and
// re-sweeps those rows; the later builds use the grown capacity (64) and still overflow. Both must
// equal brute force.
TYPED_TEST(Neighbors, LongRowsBeyondTheScratchCapacityEqualBruteForce) {
  using Exec = TypeParam;
  const Domain d = makeDomain(false, false, false);  // cells of 8.2: too few for periodic axes
  HostP p = makePacking(d, 23, 3000);
  for (index_t i = 0; i < p.n; ++i) p.radius(i) = real(i < 5 ? 4.0 : 0.5);
  for (index_t i = 0; i < 5; ++i)  // the big ones get gids 0..4 (swapped with their holders)
    for (index_t k = 0; k < p.n; ++k)
      if (p.gid(k) == gid_t(i)) std::swap(p.gid(k), p.gid(i));
  const double skin = 0.2;
  ContactDetector<Exec> det(skin);
  det.build(p, d);
  const auto ref = bruteForceContactList<Mem>(p.x, p.radius, p.gid, p.n, d, skin);
  index_t longest = 0;
  for (index_t i = 0; i < p.n; ++i) longest = std::max(longest, ref.offsets(i + 1) - ref.offsets(i));
  EXPECT_GT(longest, 64);  // the case is meaningful: some rows exceed even the largest capacity
  expectConsistent(det.list(), p.gid);
  expectSameList(det.list(), ref);
  det.build(p, d);
  det.build(p, d);
  expectSameList(det.list(), ref);
}

// The search visits, each once, every cell that can hold a particle within its reach: for every
// point of the packing (outliers beyond non-periodic edges and points on periodic edges included),
// reaches from a fraction of a cell to more than the box, and cells from a third of the cutoff to
// the whole cutoff, every particle within the reach (minimum image) is among the visited ones and
// no particle is visited twice. Independent of the detection: distances by brute force.
TYPED_TEST(Neighbors, CellSearchCoversTheReachOnceForAnyCellSize) {
  using Exec = TypeParam;
  for (const Domain& d : kDomains) {
    HostP p = makePacking(d, 31, 700);
    // Clusters of outliers beyond both edges of each non-periodic axis (the cell list clamps them
    // into the edge cells, which the search must treat as reaching to infinity).
    for (index_t i = 60; i < 120; ++i) {
      const int k = int(i % 3);
      if (!d.periodic[k]) p.x(i, k) = i < 90 ? d.lo[k] - 0.6 - 0.01 * double(i - 60) : d.hi[k] + 0.6 + 0.01 * double(i - 90);
    }
    const MinImage img(d);
    for (const double fraction : {1.0, 0.5, 0.3}) {
      CellList<Exec> cl;
      cl.build(p.x, p.n, d, 5.5, fraction);
      for (const double reach : {0.7, 2.3, 5.5, 40.0}) {
        index_t visited_total = 0;
        for (index_t i = 0; i < p.n; ++i) {
          const double xi[3] = {p.x(i, 0), p.x(i, 1), p.x(i, 2)};
          std::vector<int> seen(size_t(p.n), 0);
          cl.grid().forEachCellWithin(xi, reach, [&](index_t q0, index_t q1) {
            for (index_t q = q0; q < q1; ++q) ++seen[size_t(cl.cell_particles(q))];
          });
          for (index_t j = 0; j < p.n; ++j) {
            double d2 = 0;
            for (int k = 0; k < 3; ++k) d2 += std::pow(img(k, p.x(j, k) - xi[k]), 2);
            ASSERT_LE(seen[size_t(j)], 1) << "particle " << j << " visited twice from " << i;
            if (d2 <= reach * reach) {
              ASSERT_EQ(seen[size_t(j)], 1) << "particle " << j << " within " << reach << " of " << i
                                            << " not visited (fraction " << fraction << ")";
            }
            visited_total += seen[size_t(j)];
          }
        }
        // The search prunes: a small reach in fine cells visits far fewer than all particles.
        if (reach == 0.7 && fraction < 1.0) { EXPECT_LT(visited_total, p.n * p.n / 20); }
      }
    }
  }
}

// Each species pair listed to its own allowance (skin + its range): equal to the oracle with the
// same per-pair allowances, and fewer slots than listing every pair to the widest one.
TYPED_TEST(Neighbors, PerSpeciesRangesEqualBruteForce) {
  using Exec = TypeParam;
  const std::vector<double> range = {0.0, 0.4, 0.05, 0.4, 0.9, 0.1, 0.05, 0.1, 0.0};  // 3 species
  for (const Domain& d : kDomains) {
    HostP p = makePacking(d, 41);
    const double skin = 0.1;
    ContactDetector<Exec> det(skin);
    det.range = 0.9;
    det.setPairRanges(range, 3);
    det.build(p, d);
    std::vector<double> beyond(range.size());
    for (size_t k = 0; k < range.size(); ++k) beyond[k] = skin + range[k];
    const auto ref = bruteForceContactList<Mem>(p.x, p.radius, p.gid, p.n, d, skin, p.species, beyond, 3);
    const auto widest = bruteForceContactList<Mem>(p.x, p.radius, p.gid, p.n, d, skin + 0.9);
    EXPECT_LT(ref.n_slots, widest.n_slots * 3 / 4);
    expectConsistent(det.list(), p.gid);
    expectSameList(det.list(), ref);
  }
}

TYPED_TEST(Neighbors, DisplacementCriterionReturnsTrueMaxDisplacement) {
  using Exec = TypeParam;
  const Domain d = makeDomain(true, false, true);
  HostP p = makePacking(d, 5);
  const double skin = 0.1;
  ContactDetector<Exec> det(skin);
  det.build(p, d);
  EXPECT_FALSE(det.needsRebuild(p, d));
  EXPECT_EQ(det.maxDisplacement(p, d), 0.0);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 0.01);
  double expect = 0;
  for (index_t i = 0; i < p.n; ++i) {
    double dl[3], d2 = 0;
    for (int k = 0; k < 3; ++k) {
      dl[k] = g(rng);
      d2 += dl[k] * dl[k];
    }
    if (i == 4) {  // moved across the periodic x boundary (it sits at hi - 1e-12) and wrapped
      dl[0] = 0.041; dl[1] = dl[2] = 0; d2 = dl[0] * dl[0];
    }
    expect = std::max(expect, std::sqrt(d2));
    for (int k = 0; k < 3; ++k) p.x(i, k) = d.wrap(k, p.x(i, k) + dl[k]);
  }
  // Tolerance: wrapping adds/subtracts L ~ 20, rounding x to ~20 * 2.2e-16 per coordinate.
  EXPECT_NEAR(det.maxDisplacement(p, d), expect, 1e-12);
  EXPECT_EQ(det.needsRebuild(p, d), expect > 0.5 * skin);
  p.x(100, 1) += 0.06;  // > skin / 2 on a non-periodic axis
  EXPECT_TRUE(det.needsRebuild(p, d));
}

/// History keyed by gids so the test can tell where each value came from.
struct TestHist {
  Vec3 t;  ///< "as seen from first": negated by flip()
  real s;  ///< orientation-independent scalar
  KOKKOS_INLINE_FUNCTION void flip() { t = -t; }
};
TestHist histOf(gid_t ga, gid_t gb) {
  return {{real(ga + 0.25), real(-(gb + 0.5)), real(1.0 / (ga + gb + 1.0))}, real(ga * 1e4 + gb + 1.0 / 3.0)};
}

/// Old slots' histories keyed by (g_first, g_second), each histOf(g_first, g_second).
std::map<std::pair<gid_t, gid_t>, int> fillHistory(const ContactList<Mem>& L, const Kokkos::View<gid_t*, Mem>& gid,
                                                   HistoryStore<TestHist, Mem>& h) {
  h = HistoryStore<TestHist, Mem>("h0", L.n_slots);
  std::map<std::pair<gid_t, gid_t>, int> pairs;
  for (index_t s = 0; s < L.n_slots; ++s) {
    const gid_t ga = gid(L.first(s)), gb = gid(L.second(s));
    h.store(s, histOf(ga, gb));
    pairs[{ga, gb}] = 1;
  }
  return pairs;
}

/// Remaps h0 (on old_list, gids old_gid) onto det's list and checks every slot bit for bit;
/// returns {kept, flipped, fresh}.
template <class Exec>
std::array<int, 3> expectRemapped(const ContactList<Mem>& old_list, const HistoryStore<TestHist, Mem>& h0,
                                  const Kokkos::View<gid_t*, Mem>& old_gid,
                                  const std::map<std::pair<gid_t, gid_t>, int>& old_pairs,
                                  const ContactDetector<Exec>& det, const HostP& p) {
  HistoryStore<TestHist, Mem> h1;
  Kokkos::View<index_t*, Mem> inv;
  remapHistory<Exec, TestHist>(old_list, h0, old_gid, det.list(), det.gid(), h1, inv);
  const auto& L1 = det.list();
  EXPECT_EQ(h1.size(), L1.n_slots);
  std::array<int, 3> count{0, 0, 0};
  for (index_t s = 0; s < L1.n_slots && s < h1.size(); ++s) {
    const gid_t gi = p.gid(L1.first(s)), gj = p.gid(L1.second(s));
    TestHist e{};
    if (old_pairs.count({gi, gj})) {
      e = histOf(gi, gj);
      ++count[0];
    } else if (old_pairs.count({gj, gi})) {
      e = histOf(gj, gi);
      e.t = -e.t;
      ++count[1];
    } else {
      ++count[2];
    }
    const TestHist got = h1.load(s);
    EXPECT_EQ(got.t.x, e.t.x);
    EXPECT_EQ(got.t.y, e.t.y);
    EXPECT_EQ(got.t.z, e.t.z);
    EXPECT_EQ(got.s, e.s);
  }
  return count;
}

TYPED_TEST(Neighbors, RebuildReorderRemapCarriesHistoryBitForBit) {
  using Exec = TypeParam;
  for (const Domain& d : kDomains) {
    HostP p = makePacking(d, 21);
    const double skin = 0.1;
    ContactDetector<Exec> det(skin);
    det.build(p, d);
    const auto& L0 = det.list();
    HistoryStore<TestHist, Mem> h0, h0i;
    const auto old_pairs = fillHistory(L0, p.gid, h0);
    // The same pairs oriented and sorted by index, as lists were before 2026-12-18 (and as a
    // checkpoint written then restores them): the oracle with gid = index builds that list.
    Kokkos::View<gid_t*, Mem> by_index("by_index", p.n);
    for (index_t i = 0; i < p.n; ++i) by_index(i) = gid_t(i);
    const auto L0i = bruteForceContactList<Mem>(p.x, p.radius, by_index, p.n, d, skin);
    ASSERT_EQ(L0i.n_slots, L0.n_slots);
    const auto old_pairs_i = fillHistory(L0i, p.gid, h0i);
    // Perturb by up to ~0.25 (many contacts made and broken), then rebuild with a reorder.
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    for (index_t i = 0; i < p.n; ++i)
      for (int k = 0; k < 3; ++k) p.x(i, k) = d.wrap(k, p.x(i, k) + u(rng));
    HostP before(p.n);
    Kokkos::deep_copy(before.x, p.x);
    Kokkos::deep_copy(before.v, p.v);
    Kokkos::deep_copy(before.radius, p.radius);
    Kokkos::deep_copy(before.species, p.species);
    Kokkos::deep_copy(before.gid, p.gid);
    det.buildCells(p, d);
    Reorderer<Exec> reo;
    reo.reorder(det.cells, p);
    det.detect(p, d);
    // Reorder: rows moved by perm, and the new order visits the cells by visitRank.
    for (index_t k = 0; k < p.n; ++k) {
      const index_t o = reo.perm(k);
      EXPECT_EQ(reo.inverse(o), k);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(p.x(k, c), before.x(o, c));
      EXPECT_EQ(p.v(k, 2), before.v(o, 2));
      EXPECT_EQ(p.radius(k), before.radius(o));
      EXPECT_EQ(p.species(k), before.species(o));
      EXPECT_EQ(p.gid(k), before.gid(o));
      if (k > 0) { EXPECT_LE(det.cells.visitRank(det.cells.cell_of(k - 1)), det.cells.visitRank(det.cells.cell_of(k))); }
    }
    // The patched cell list gives the same contacts as a fresh oracle on the reordered state.
    expectSameList(det.list(), bruteForceContactList<Mem>(p.x, p.radius, p.gid, p.n, d, skin));

    // From a gid-oriented list: every surviving pair keeps its orientation whatever the reorder did.
    const auto a = expectRemapped(det.previousList(), h0, det.previousGid(), old_pairs, det, p);
    EXPECT_GT(a[0], 100);
    EXPECT_EQ(a[1], 0);
    EXPECT_GT(a[2], 10);
    EXPECT_LT(det.list().n_slots, L0.n_slots + a[2] + 1);  // some old contacts were broken, too
    // From an index-oriented list: about half the surviving pairs turn round, and flip().
    const auto b = expectRemapped(L0i, h0i, before.gid, old_pairs_i, det, p);
    EXPECT_GT(b[0], 100);
    EXPECT_GT(b[1], 100);
    EXPECT_EQ(b[0] + b[1], a[0]);
    EXPECT_EQ(b[2], a[2]);

    // Empty history: nothing allocated.
    HistoryStore<NoHistory, Mem> e0, e1;
    Kokkos::View<index_t*, Mem> inv2;
    remapHistory<Exec, NoHistory>(det.previousList(), e0, det.previousGid(), det.list(), det.gid(), e1, inv2);
    EXPECT_EQ(e1.data(), nullptr);
    EXPECT_EQ(e1.size(), 0);
    EXPECT_EQ(inv2.data(), nullptr);
  }
}

TYPED_TEST(Neighbors, WallHistoryFollowsReorder) {
  using Exec = TypeParam;
  const Domain d = makeDomain(true, true, false);
  HostP p = makePacking(d, 8);
  ContactDetector<Exec> det(0.1);
  det.buildCells(p, d);
  Reorderer<Exec> reo;
  reo.compute(det.cells);
  struct WH { double s; int on; };
  Kokkos::View<WH**, Mem> wh("wh", p.n, 2), scratch;
  for (index_t i = 0; i < p.n; ++i)
    for (int w = 0; w < 2; ++w) wh(i, w) = {double(p.gid(i)) + 0.5 * w, w};
  const auto gid_old = Kokkos::create_mirror(p.gid);
  Kokkos::deep_copy(gid_old, p.gid);
  reo.apply(p);
  remapWallHistory<Exec>(wh, reo.perm, p.n, scratch);
  for (index_t k = 0; k < p.n; ++k) {
    EXPECT_EQ(p.gid(k), gid_old(reo.perm(k)));
    for (int w = 0; w < 2; ++w) {
      EXPECT_EQ(wh(k, w).s, double(p.gid(k)) + 0.5 * w);
      EXPECT_EQ(wh(k, w).on, w);
    }
  }
}

TYPED_TEST(Neighbors, ReorderMakesSlabsAcrossTheLongestAxis) {
  // A drum-like box: long x and y, a thin periodic depth z of 3 cells. The reorder must number
  // the particles along the axis with the most cells (y: 11 cells against x's 9 and z's 3), so
  // that two contiguous halves of the indices (what two threads take in every pass) meet in one
  // plane across y, not in the thin depth where every particle borders the other half.
  using Exec = TypeParam;
  Domain d;
  const double len[3] = {20.0, 25.0, 6.5};
  for (int k = 0; k < 3; ++k) { d.lo[k] = 0; d.hi[k] = len[k]; }
  d.periodic[0] = d.periodic[2] = true;
  HostP p = makePacking(d, 17, 1500);
  ContactDetector<Exec> det(0.1);
  det.cell_fraction = 1.0;  // cells of the cutoff, as the geometry above counts them
  det.buildCells(p, d);
  const auto& c = det.cells;
  ASSERT_EQ(c.ncell[0], 9);
  ASSERT_EQ(c.ncell[1], 11);
  ASSERT_EQ(c.ncell[2], 3);
  EXPECT_EQ(c.visit_axes[0], 2);
  EXPECT_EQ(c.visit_axes[1], 0);
  EXPECT_EQ(c.visit_axes[2], 1);
  Reorderer<Exec> reo;
  reo.reorder(det.cells, p);
  int prev = 0, z_first_half[3] = {0, 0, 0};
  for (index_t k = 0; k < p.n; ++k) {
    const int cy = c.coord(1, p.x(k, 1));
    EXPECT_GE(cy, prev) << "index " << k;
    prev = cy;
    if (k < p.n / 2) ++z_first_half[c.coord(2, p.x(k, 2))];
  }
  for (int z = 0; z < 3; ++z) EXPECT_GT(z_first_half[z], p.n / 12) << "z cell " << z;  // both halves span the depth
  // The patched cell list still lists each cell's particles in ascending order, and detection
  // from it equals the oracle.
  for (index_t q = 0; q < c.n_cells; ++q)
    for (index_t a = c.cell_offsets(q) + 1; a < c.cell_offsets(q + 1); ++a)
      EXPECT_LT(c.cell_particles(a - 1), c.cell_particles(a));
  det.detect(p, d);
  expectSameList(det.list(), bruteForceContactList<Mem>(p.x, p.radius, p.gid, p.n, d, 0.1));
}

// Serial and OpenMP must give identical slot arrays (forces are gathered in slot order).
TEST(NeighborsDeterminism, SerialAndOpenMPListsAreIdentical) {
  using Omp = Kokkos::DefaultHostExecutionSpace;
  for (const Domain& d : kDomains) {
    HostP a = makePacking(d, 31), b = makePacking(d, 31);
    ContactDetector<Kokkos::Serial> ds(0.1);
    ContactDetector<Omp> dp(0.1);
    ds.buildCells(a, d);
    dp.buildCells(b, d);
    EXPECT_EQ(toVec(ds.cells.cell_particles, a.n), toVec(dp.cells.cell_particles, b.n));
    Reorderer<Kokkos::Serial> rs;
    Reorderer<Omp> rp;
    rs.reorder(ds.cells, a);
    rp.reorder(dp.cells, b);
    ds.detect(a, d);
    dp.detect(b, d);
    expectSameList(ds.list(), dp.list());
    for (index_t i = 0; i < a.n; ++i) EXPECT_EQ(a.gid(i), b.gid(i));
  }
}

}  // namespace

}  // namespace t_neighbors
