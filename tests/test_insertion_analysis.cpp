// Tumbler fill (insertion.hpp) and analysis (analysis.hpp): closed forms, brute-force checks,
// synthetic configurations with known answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "analysis.hpp"
#include "insertion.hpp"

namespace t_insertion_analysis {  // one namespace per file: the tests compile in unity batches

namespace {
constexpr double kPi = 3.14159265358979323846;
using dem::SpeciesSpec;
using dem::TumblerSpec;

SpeciesSpec sp(const char* name, double r, double fraction) {
  SpeciesSpec s;
  s.name = name;
  s.radius = r;
  s.density = 2500;
  s.fraction = fraction;
  return s;
}
TumblerSpec drum(double diameter, double depth, double fill, const char* initial) {
  TumblerSpec t;
  t.diameter = diameter;
  t.depth = depth;
  t.fill_fraction = fill;
  t.initial = initial;
  return t;
}
double vol(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Brute force over all pairs with the periodic minimum image along z: smallest surface gap.
double minPairGap(const dem::TumblerFill& f, double depth) {
  double g = 1e300;
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j) {
      double dz = f.z[i] - f.z[j];
      dz -= depth * std::round(dz / depth);
      const double d = std::sqrt((f.x[i] - f.x[j]) * (f.x[i] - f.x[j]) + (f.y[i] - f.y[j]) * (f.y[i] - f.y[j]) + dz * dz);
      g = std::min(g, d - f.radius[i] - f.radius[j]);
    }
  return g;
}
}  // namespace

TEST(TumblerFill, SegmentAreaMatchesIntegral) {
  const double R = 0.07;
  EXPECT_NEAR(dem::circularSegmentArea(R, 0), 0.5 * kPi * R * R, 1e-15);
  EXPECT_NEAR(dem::circularSegmentArea(R, -R), 0, 1e-15);
  EXPECT_NEAR(dem::circularSegmentArea(R, R), kPi * R * R, 1e-15);
  for (double h : {-0.6 * R, -0.1 * R, 0.35 * R}) {  // midpoint rule on 2 sqrt(R^2 - y^2), error << 1e-6
    double a = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double yy = -R + (i + 0.5) * (h + R) / n;
      a += 2 * std::sqrt(R * R - yy * yy) * (h + R) / n;
    }
    EXPECT_NEAR(dem::circularSegmentArea(R, h) / a, 1.0, 1e-6) << h;
    EXPECT_NEAR(dem::segmentHeightForFraction(R, a / (kPi * R * R)), h, 1e-6 * R);
  }
}

TEST(TumblerFill, NoOverlapInsideDrumCountsAndFractions) {
  // Small drums, brute-force pair check. Bidisperse ratios 1, 0.75, 0.5 in both initial modes.
  for (const char* initial : {"mixed", "segregated"})
    for (double ratio : {1.0, 0.75, 0.5}) {
      const double r1 = 1e-3, r0 = ratio * r1;
      const TumblerSpec t = drum(0.05, 0.0045, 0.5, initial);
      const std::vector<SpeciesSpec> s{sp("a", r0, 0.4), sp("b", r1, 0.6)};
      const dem::TumblerFill f = dem::fillTumbler(t, s, 7);
      const double R = 0.5 * t.diameter;
      // Required: gap >= 1e-3 r_min between particles (the fill promises kGapFraction r_min).
      EXPECT_GE(minPairGap(f, t.depth), 1e-3 * r0 * (1 - 1e-9)) << initial << ratio;
      std::vector<long> n(2, 0);
      std::vector<double> v(2, 0);
      for (std::size_t i = 0; i < f.size(); ++i) {
        EXPECT_LE(std::hypot(f.x[i], f.y[i]) + f.radius[i], R - f.wall_clearance * (1 - 1e-9));
        EXPECT_GE(f.z[i], 0.0);
        EXPECT_LT(f.z[i], t.depth);
        ++n[f.species[i]];
        v[f.species[i]] += vol(f.radius[i]);
      }
      // Count from the closed form: N_s = round(f_s 0.58 A(h) depth / v_s), A(h = 0) = pi R^2 / 2.
      const double solids = 0.58 * 0.5 * kPi * R * R * t.depth;
      EXPECT_EQ(n[0], std::lround(0.4 * solids / vol(r0)));
      EXPECT_EQ(n[1], std::lround(0.6 * solids / vol(r1)));
      // Volume share within one particle of the larger species.
      EXPECT_NEAR(v[0] / (v[0] + v[1]), 0.4, vol(r1) / (v[0] + v[1]));
      if (std::string(initial) == "segregated") {
        double max0 = -1e300, min1 = 1e300;
        for (std::size_t i = 0; i < f.size(); ++i)
          (f.species[i] == 0 ? max0 : min1) = f.species[i] == 0 ? std::max(max0, f.x[i] + f.radius[i])
                                                                 : std::min(min1, f.x[i] - f.radius[i]);
        EXPECT_LT(max0, min1);
        ASSERT_EQ(f.band_edges.size(), 1u);
        EXPECT_LE(max0, f.band_edges[0]);
        EXPECT_GE(min1, f.band_edges[0]);
      }
    }
}

TEST(TumblerFill, SegregatedSplitSharesSettledBedArea) {
  // Half-filled drum (h = 0): bed area left of X is the closed form
  // int_{-R}^{X} sqrt(R^2 - x^2) dx = [x sqrt(R^2-x^2) + R^2 asin(x/R)] / 2 + pi R^2 / 4.
  const double R = 0.03;
  for (double f0 : {0.5, 0.3}) {
    const dem::TumblerFill f = dem::fillTumbler(drum(2 * R, 0.004, 0.5, "segregated"),
                                                {sp("a", 1e-3, f0), sp("b", 1e-3, 1 - f0)}, 3);
    ASSERT_EQ(f.band_edges.size(), 1u);
    const double X = f.band_edges[0];
    const double area = 0.5 * (X * std::sqrt(R * R - X * X) + R * R * std::asin(X / R)) + 0.25 * kPi * R * R;
    EXPECT_NEAR(area / (0.5 * kPi * R * R), f0, 1e-4);  // midpoint rule + bisection, error ~1e-6
  }
}

TEST(TumblerFill, DeterministicPerSeed) {
  const TumblerSpec t = drum(0.06, 0.005, 0.45, "mixed");
  const std::vector<SpeciesSpec> s{sp("a", 0.8e-3, 0.5), sp("b", 1e-3, 0.5)};
  const dem::TumblerFill a = dem::fillTumbler(t, s, 42), b = dem::fillTumbler(t, s, 42), c = dem::fillTumbler(t, s, 43);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.species, b.species);
  ASSERT_EQ(a.size(), c.size());  // counts depend on the geometry only
  EXPECT_NE(a.x, c.x);
  EXPECT_NE(a.species, c.species);
}

TEST(TumblerFill, LargeFillCountsAndLargeRatioFits) {
  // ~1e5 particles (14 cm drum, 1 cm deep, 0.4 mm / 0.6 mm); no pair check, only counts. (Its speed is
  // not asserted: a timed test fails on a loaded machine; the fill time is printed for the record.)
  const TumblerSpec t = drum(0.14, 0.01, 0.5, "mixed");
  const std::vector<SpeciesSpec> s{sp("a", 0.4e-3, 0.5), sp("b", 0.6e-3, 0.5)};
  const auto t0 = std::chrono::steady_clock::now();
  const dem::TumblerFill f = dem::fillTumbler(t, s, 1);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<long> n = dem::tumblerSpeciesCounts(t, s);
  EXPECT_EQ(long(f.size()), n[0] + n[1]);
  EXPECT_GT(f.size(), 100000u);
  std::printf("[ fill     ] %zu particles in %.2f s\n", f.size(), sec);
  // Size ratio 0.25 (Li's experiment 6.5a) must also fit a half-filled drum.
  EXPECT_NO_THROW(dem::fillTumbler(drum(0.04, 0.005, 0.5, "mixed"), {sp("s", 0.25e-3, 0.5), sp("l", 1e-3, 0.5)}, 1));
}

TEST(TumblerFill, InitialStatesHaveTheExpectedSegregation) {
  // Equal halves, equal sizes. Segregated: band edge at x = 0 (a cell edge) -> every cell is pure,
  // IS = 1. Mixed: species drawn per particle -> IS at the random floor (~16 particles per cell,
  // floor ~0.25); over ~160 cells IS^2 spreads by ~sqrt(2/160) ~ 11 %, IS by ~6 %, so 1.2 is a
  // 3-sigma bound (a box-scale or layered interleaving would exceed it).
  const TumblerSpec seg = drum(0.1, 0.005, 0.5, "segregated"), mix = drum(0.1, 0.005, 0.5, "mixed");
  const std::vector<SpeciesSpec> s{sp("a", 1e-3, 0.5), sp("b", 1e-3, 0.5)};
  const dem::TumblerFill a = dem::fillTumbler(seg, s, 11), b = dem::fillTumbler(mix, s, 11);
  EXPECT_NEAR(dem::intensityOfSegregation(a.x, a.y, a.radius, a.species, 0.05, 0.006), 1.0, 1e-12);
  const dem::SegregationStats st = dem::segregationStats(b.x, b.y, b.radius, b.species, 0.05, 0.006);
  EXPECT_GT(st.cells_used, 100);
  EXPECT_LT(st.is, 1.2 * st.random_floor);
}

TEST(TumblerFill, RejectsImpossibleOrInvalid) {
  const std::vector<SpeciesSpec> s{sp("a", 1e-3, 0.5), sp("b", 1e-3, 0.5)};
  EXPECT_THROW(dem::fillTumbler(drum(0.05, 0.005, 0.95, "mixed"), s, 1), std::invalid_argument);  // too full
  EXPECT_THROW(dem::fillTumbler(drum(0.05, 0.001, 0.5, "mixed"), s, 1), std::invalid_argument);   // depth < d
  EXPECT_THROW(dem::fillTumbler(drum(0.05, 0.005, 0.5, "layered"), s, 1), std::invalid_argument);
  EXPECT_THROW(dem::fillTumbler(drum(0.05, 0.005, 0.5, "mixed"), {sp("a", 1e-3, 0.5), sp("b", 1e-3, 0.6)}, 1),
               std::invalid_argument);
}

// ------------------------------------------------------------------ intensity of segregation
namespace {
struct Synthetic { std::vector<double> x, y, r; std::vector<int> s; };
// n random points in the lower half disk of radius R (equal radii).
Synthetic randomHalfDisk(int n, double R, double r, unsigned seed) {
  std::mt19937_64 g(seed);
  auto u = [&] { return double(g() >> 11) * 0x1.0p-53; };
  Synthetic c;
  while (int(c.x.size()) < n) {
    const double x = R * (2 * u() - 1), y = -R * u();
    if (x * x + y * y > R * R) continue;
    c.x.push_back(x), c.y.push_back(y), c.r.push_back(r), c.s.push_back(0);
  }
  return c;
}
}  // namespace

TEST(Segregation, PerfectlySegregatedIsOne) {
  const double R = 0.05;
  Synthetic c = randomHalfDisk(20000, R, 1e-4, 1);
  for (std::size_t i = 0; i < c.x.size(); ++i) c.s[i] = c.x[i] < 0 ? 0 : 1;  // x = 0 is a cell edge
  const dem::SegregationStats st = dem::segregationStats(c.x, c.y, c.r, c.s, R, R / 8);
  EXPECT_NEAR(st.is, 1.0, 1e-12);
  EXPECT_NEAR(dem::intensityOfSegregation(c.x, c.y, c.r, c.s, R, R / 8), 1.0, 1e-12);
}

TEST(Segregation, LiEquation611OnFourCells) {
  // Four pure cells, two of each species with equal volume: C_avg = 1/2, sum (C-C_avg)^2 = 1,
  // eq. 6.11 gives sqrt(1/3). One cell with 1/4 of species 0 added: hand-computed below.
  std::vector<double> x{0.5, 1.5, 0.5, 1.5}, y{0.5, 0.5, 1.5, 1.5}, r(4, 0.1);
  std::vector<int> s{0, 0, 1, 1};
  dem::SegregationStats st = dem::segregationStats(x, y, r, s, 2.0, 1.0, 1);
  EXPECT_EQ(st.cells_used, 4);
  EXPECT_NEAR(st.is_li, std::sqrt(1.0 / 3.0), 1e-14);
  EXPECT_NEAR(st.is, 1.0, 1e-14);
  // Fifth cell (-0.5, -0.5) with 1 of species 0 and 3 of species 1: C = (1, 1, 0, 0, 1/4),
  // C_avg (by volume over all 8 particles) = 3/8, Cbar = 9/20.
  for (int k = 0; k < 4; ++k) x.push_back(-0.5), y.push_back(-0.5), r.push_back(0.1), s.push_back(k == 0 ? 0 : 1);
  st = dem::segregationStats(x, y, r, s, 2.0, 1.0, 1);
  const std::vector<double> C{1, 1, 0, 0, 0.25};
  double ss_li = 0, ss = 0;
  for (double ci : C) ss_li += (ci - 0.375) * (ci - 0.375), ss += (ci - 0.45) * (ci - 0.45);
  EXPECT_NEAR(st.is_li, std::sqrt(ss_li / 4), 1e-14);
  EXPECT_NEAR(st.is, std::sqrt(ss / 5 / (0.45 * 0.55)), 1e-14);
}

TEST(Segregation, RandomMixtureSitsAtTheFiniteSampleFloor) {
  // 2e5 particles, species 0 with probability 1/2, cells of R/10: ~1000 particles per full cell.
  // A random mixture is not IS = 0: each cell's C has variance Cbar(1-Cbar)/n, so
  // IS ~ sqrt(mean 1/n) ~ 0.03-0.05 (the random_floor). With ~150 cells the estimate of IS^2 has
  // relative spread ~ sqrt(2/150) ~ 12 %, so |IS/floor - 1| < 0.2 is a ~3-sigma bound.
  const double R = 0.05;
  Synthetic c = randomHalfDisk(200000, R, 1e-4, 2);
  std::mt19937_64 g(5);
  for (int& s : c.s) s = int(g() >> 63);
  const dem::SegregationStats st = dem::segregationStats(c.x, c.y, c.r, c.s, R, R / 10, 50);
  EXPECT_LT(st.is, 0.1);
  EXPECT_NEAR(st.is / st.random_floor, 1.0, 0.2);
  EXPECT_GT(st.cells_used, 100);
}

TEST(Segregation, SymmetricUnderLabelSwap) {
  const double R = 0.05;
  Synthetic c = randomHalfDisk(50000, R, 1e-4, 3);
  std::mt19937_64 g(9);
  for (std::size_t i = 0; i < c.x.size(); ++i)  // partially segregated: P(species 0) rises with x
    c.s[i] = double(g() >> 11) * 0x1.0p-53 < 0.5 + 0.4 * c.x[i] / R ? 0 : 1;
  for (std::size_t i = 0; i < c.x.size(); i += 3) c.r[i] = 2e-4;  // unequal volumes too
  Synthetic w = c;
  for (int& s : w.s) s = 1 - s;
  const dem::SegregationStats a = dem::segregationStats(c.x, c.y, c.r, c.s, R, R / 8);
  const dem::SegregationStats b = dem::segregationStats(w.x, w.y, w.r, w.s, R, R / 8);
  EXPECT_GT(a.is, 0.2);
  EXPECT_LT(a.is, 0.9);
  EXPECT_NEAR(a.is, b.is, 1e-12);
  EXPECT_NEAR(a.is_li, b.is_li, 1e-12);
}

// ------------------------------------------------------------------ kinetic energy
TEST(Analysis, KineticEnergyClosedForm) {
  const double m0 = dem::sphereMass(1e-3, 2500), m1 = dem::sphereMass(2e-3, 1000);
  EXPECT_NEAR(m0, 4.0 / 3.0 * kPi * 1e-9 * 2500, 1e-18);
  const std::vector<double> m{m0, m1}, I{dem::sphereInertia(m0, 1e-3), dem::sphereInertia(m1, 2e-3)};
  const std::vector<double> v{1, 2, 3, 0, 0, -1}, w{0, 0, 10, 4, 0, 3};
  const dem::KineticEnergy e = dem::kineticEnergy(2, m.data(), I.data(), v.data(), w.data());
  EXPECT_NEAR(e.translational, 0.5 * m0 * 14 + 0.5 * m1 * 1, 1e-18);
  EXPECT_NEAR(e.rotational, 0.5 * 0.4 * m0 * 1e-6 * 100 + 0.5 * 0.4 * m1 * 4e-6 * 25, 1e-20);
  EXPECT_DOUBLE_EQ(e.total(), e.translational + e.rotational);
}

// ------------------------------------------------------------------ angle of repose
namespace {
// Hexagonal 2D lattice (spacing d) of particles inside the drum below the line y = c + tan(a) x.
Synthetic tiltedBed(double R, double d, double angle_deg, double c) {
  Synthetic b;
  const double t = std::tan(angle_deg * kPi / 180), dy = d * std::sqrt(3.0) / 2;
  for (int j = 0; -R + j * dy < R; ++j)
    for (int i = 0; -R + i * d < R + d; ++i) {
      const double x = -R + i * d + (j % 2) * 0.5 * d, y = -R + j * dy;
      if (std::hypot(x, y) > R - 0.5 * d || y + 0.5 * d > c + t * x) continue;
      b.x.push_back(x), b.y.push_back(y), b.r.push_back(0.5 * d), b.s.push_back(0);
    }
  return b;
}
}  // namespace

TEST(Analysis, AngleOfReposeRecoversTilt) {
  // The per-bin maxima lie within one lattice step (<= d) below the true line, so over a fitted
  // span >= 0.6 * chord ~ 60 d the slope error is below d / (0.3 * 60 d) ~ 3 deg at worst and far
  // less on average (the steps are quasi-random); 1 deg is the tolerance we ask for.
  const double R = 0.05, d = 1e-3;
  for (double angle : {30.0, -25.0, 10.0, 37.0})
    for (double c : {0.0, -0.2 * R, 0.25 * R}) {  // below, at and above half full
      Synthetic b = tiltedBed(R, d, angle, c);
      EXPECT_NEAR(dem::dynamicAngleOfRepose(b.x, b.y, b.r, R), angle, 1.0) << angle << " " << c;
    }
  // A few saltating particles well above the surface are rejected as outliers.
  Synthetic b = tiltedBed(R, d, 30, 0);
  for (double x : {-0.01, 0.0, 0.012}) b.x.push_back(x), b.y.push_back(std::tan(kPi / 6) * x + 8 * d), b.r.push_back(0.5 * d);
  EXPECT_NEAR(dem::dynamicAngleOfRepose(b.x, b.y, b.r, R), 30.0, 1.0);
}

TEST(Analysis, AngleOfReposeIgnoresBeadsCoatingTheWall) {
  // A wet bed coats the drum with beads that ride over its top (two layers on the wall from 10 to
  // 170 deg): they are the highest beads of every bin, yet not the bed's surface.
  const double R = 0.05, d = 1e-3;
  for (double angle : {30.0, -20.0}) {
    Synthetic b = tiltedBed(R, d, angle, 0.0);
    const std::size_t bed = b.x.size();
    for (double rho : {R - 0.5 * d, R - 1.4 * d})
      for (double phi = 10; phi <= 170; phi += 0.5)
        b.x.push_back(rho * std::cos(phi * kPi / 180)), b.y.push_back(rho * std::sin(phi * kPi / 180)), b.r.push_back(0.5 * d);
    ASSERT_GT(b.x.size(), bed + 500);
    EXPECT_NEAR(dem::dynamicAngleOfRepose(b.x, b.y, b.r, R), angle, 1.0) << angle;
  }
}

}  // namespace t_insertion_analysis
