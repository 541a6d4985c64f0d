// The slab geometry of a decomposition into processes (src/parallel/slabs.hpp): weighted cuts,
// ownership and ghost ranks, checked against brute-force definitions, including a bed that fills
// a fraction of its box, more ranks than particles (empty slabs) and periodic wrap-around.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "parallel/slabs.hpp"

namespace t_slabs {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;

/// The owner by the definition: the slab [cut[r], cut[r+1]) that holds c (c inside [lo, hi)).
int ownerByDefinition(const Slabs& s, double c) {
  for (int r = 0; r < s.ranks(); ++r)
    if (s.cut[size_t(r)] <= c && c < s.cut[size_t(r) + 1]) return r;
  return -1;
}

std::vector<double> uniform(size_t n, double lo, double hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> c(n);
  for (double& x : c) x = u(rng);
  return c;
}

TEST(Slabs, EqualWeightsGiveEqualCountsAndOwnershipFollowsTheDefinition) {
  const auto c = uniform(1000, 0.0, 2.0, 1);
  for (const int R : {1, 2, 3, 7}) {
    const Slabs s = weightedSlabs(c, {}, R, 2, 0.0, 2.0, false);
    ASSERT_EQ(s.ranks(), R);
    EXPECT_EQ(s.cut.front(), 0.0);
    EXPECT_EQ(s.cut.back(), 2.0);
    EXPECT_TRUE(std::is_sorted(s.cut.begin(), s.cut.end()));
    std::vector<int> count(size_t(R), 0);
    for (const double x : c) {
      const int r = s.owner(x);
      EXPECT_EQ(r, ownerByDefinition(s, x)) << x;
      ++count[size_t(r)];
    }
    for (const int k : count) {  // 1000 / R, within one (no two coordinates coincide)
      EXPECT_GE(k, 1000 / R - 1) << "ranks " << R;
      EXPECT_LE(k, 1000 / R + 1) << "ranks " << R;
    }
  }
}

TEST(Slabs, WeightedCutsShareTheWorkOfABedThatFillsPartOfTheBox) {
  // A drum-like bed: every particle in the lower 30 % of the axis, the densest quarter of it
  // carrying 4x the work (more contacts). Each slab's weight must be within one particle's
  // weight of a third; the top slab reaches the top of the box.
  auto c = uniform(3000, 0.0, 0.3, 2);
  std::vector<double> w(c.size());
  for (size_t i = 0; i < c.size(); ++i) w[i] = c[i] < 0.075 ? 4.0 : 1.0;
  const Slabs s = weightedSlabs(c, w, 3, 0, 0.0, 1.0, false);
  double total = 0;
  std::vector<double> share(3, 0.0);
  for (size_t i = 0; i < c.size(); ++i) {
    share[size_t(s.owner(c[i]))] += w[i];
    total += w[i];
  }
  for (const double x : share) EXPECT_NEAR(x, total / 3, 4.0 + 1e-9);
  EXPECT_LT(s.cut[1], 0.075);  // the heavy quarter alone holds 4/7 of the work: the first cut falls inside it
  EXPECT_LT(s.cut[2], 0.3);
  EXPECT_EQ(s.owner(0.9), 2);  // the empty top of the box belongs to the last slab
}

TEST(Slabs, MoreRanksThanParticlesLeavesSlabsEmptyThatOwnNothing) {
  const std::vector<double> c = {0.25, 0.75};
  const Slabs s = weightedSlabs(c, {}, 5, 1, 0.0, 1.0, true);
  ASSERT_EQ(s.ranks(), 5);
  std::vector<int> used(5, 0);
  for (const double x : c) ++used[size_t(s.owner(x))];
  EXPECT_EQ(std::count(used.begin(), used.end(), 1), 2);  // the two particles on two different ranks
  // Every point of the axis has an owner whose slab is not empty.
  for (const double x : uniform(2000, 0.0, 1.0, 3)) {
    const int r = s.owner(x);
    EXPECT_LT(s.cut[size_t(r)], s.cut[size_t(r) + 1]) << x;
    EXPECT_EQ(r, ownerByDefinition(s, x)) << x;
  }
  // No weight at all: equal widths.
  const Slabs e = weightedSlabs({}, {}, 4, 0, -1.0, 1.0, false);
  EXPECT_EQ(e.cut, (std::vector<double>{-1.0, -0.5, 0.0, 0.5, 1.0}));
}

TEST(Slabs, GhostRanksWrapOnAPeriodicAxisAndReachPastAThinSlab) {
  Slabs s;
  s.axis = 2;
  s.cut = {0.0, 0.4, 0.7, 1.0};
  s.periodic = true;
  EXPECT_EQ(s.owner(0.99), 2);
  EXPECT_EQ(s.ghostRanks(0.99, 0.05), (std::vector<int>{0}));  // 0.01 from slab 0 across the wrap
  EXPECT_EQ(s.ghostRanks(0.02, 0.05), (std::vector<int>{2}));
  EXPECT_EQ(s.ghostRanks(0.55, 0.05), (std::vector<int>{}));
  EXPECT_EQ(s.owner(1.3), 0);   // positions outside [lo, hi) are wrapped first: 0.3
  EXPECT_EQ(s.owner(-0.2), 2);  // 0.8
  EXPECT_NEAR(s.distance(0.99, 0), 0.01, 1e-12);
  s.periodic = false;
  EXPECT_EQ(s.ghostRanks(0.99, 0.05), (std::vector<int>{}));
  EXPECT_EQ(s.owner(1.3), 2);   // clamped to the last slab
  EXPECT_EQ(s.owner(-0.2), 0);
  // A slab thinner than the halo: a particle just below it is a ghost on it and on the one above.
  s.cut = {0.0, 0.5, 0.52, 1.0};
  EXPECT_EQ(s.ghostRanks(0.49, 0.1), (std::vector<int>{1, 2}));
  // A particle that crossed several slabs since the last migration: its owner comes from its
  // position, not from the slab it left.
  EXPECT_EQ(s.owner(0.95), 2);
}

TEST(Slabs, BadInputIsRefusedWithTheReason) {
  EXPECT_THROW(weightedSlabs({0.5}, {}, 0, 0, 0, 1, false), std::invalid_argument);
  EXPECT_THROW(weightedSlabs({0.5}, {}, 2, 0, 1, 1, false), std::invalid_argument);
  EXPECT_THROW(weightedSlabs({0.5}, {1.0, 2.0}, 2, 0, 0, 1, false), std::invalid_argument);
  EXPECT_THROW(weightedSlabs({0.5}, {-1.0}, 2, 0, 0, 1, false), std::invalid_argument);
  EXPECT_THROW(weightedSlabs({0.5}, {}, 2, 3, 0, 1, false), std::invalid_argument);
  try {
    weightedSlabs({0.5, 0.6}, {1.0, std::nan("")}, 2, 0, 0, 1, false);
    FAIL() << "a NaN weight was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("weight 1"), std::string::npos) << e.what();
  }
}

}  // namespace

}  // namespace t_slabs
