// Mixing measures and the asymptotic-state statistics (src/analysis/mixing.hpp, stationary.hpp),
// and the study figures' montage.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "analysis/mixing.hpp"
#include "analysis/stationary.hpp"
#include "output/images.hpp"
#include "output/montage.hpp"

namespace t_mixing_measures {  // one namespace per file: the tests compile in unity batches

namespace {

/// Equal spheres of two species on a square lattice filling a disc; `pick(x, y, rng)` chooses the species.
template <class F>
dem::SegregationStats disc(F pick, unsigned seed, int n_side = 60) {
  std::mt19937 rng(seed);
  std::vector<double> x, y, r;
  std::vector<int> s;
  const double R = 1.0, h = 2 * R / n_side;
  for (int i = 0; i < n_side; ++i)
    for (int j = 0; j < n_side; ++j) {
      const double px = -R + (i + 0.5) * h, py = -R + (j + 0.5) * h;
      if (px * px + py * py > 0.9 * R * R) continue;
      x.push_back(px);
      y.push_back(py);
      r.push_back(0.4 * h);
      s.push_back(pick(px, py, rng));
    }
  return dem::segregationStats(x, y, r, s, R, 0.2, 10);
}

}  // namespace

TEST(MixingMeasures, LaceyIsZeroSegregatedAndNearOneRandom) {
  const auto seg = disc([](double px, double, std::mt19937&) { return px < 0 ? 0 : 1; }, 1);
  // Cells straddling x = 0 are not pure (cell edges sit at x = 0, so none does): Lacey = 0 exactly.
  EXPECT_NEAR(dem::laceyIndex(seg), 0.0, 1e-9);
  // A random mixture: the cell variance is the binomial one, so M ~ 1 within its sampling error.
  double mean = 0;
  const int n = 20;
  for (int k = 0; k < n; ++k) {
    std::bernoulli_distribution b(0.5);
    mean += dem::laceyIndex(disc([&](double, double, std::mt19937& g) { return b(g) ? 1 : 0; }, 100 + k)) / n;
  }
  EXPECT_NEAR(mean, 1.0, 0.05);
}

TEST(MixingMeasures, WindowStatsBlockAverages) {
  // A constant: mean exact, stationary; a ramp is not stationary; Gaussian noise mostly is.
  std::vector<double> t, v, ramp;
  for (int i = 0; i < 400; ++i) {
    t.push_back(0.01 * i);
    v.push_back(0.3);
    ramp.push_back(0.1 * t.back());
  }
  const auto w = dem::windowStats(t, v, 2.0, 4);
  EXPECT_NEAR(w.mean, 0.3, 1e-12);
  EXPECT_TRUE(w.stationary);
  EXPECT_LT(w.sem, 1e-12);
  EXPECT_NEAR(w.samples, 200, 1);  // t in [1.99, 3.99]
  const auto wr = dem::windowStats(t, ramp, 2.0, 4);
  EXPECT_FALSE(wr.stationary);
  EXPECT_NEAR(wr.mean, 0.1 * 0.5 * (1.99 + 3.99), 1e-3);  // mean of the ramp over the window
  EXPECT_NEAR(wr.drift, 0.1 * 2.0 * 3.0 / 4.0 * 4.0 / 3.0, 0.01);  // ~ slope x window
  // Noise around a constant is stationary: a seeded Gaussian series, 20 draws, most pass a 2-sigma test.
  int pass = 0;
  for (unsigned k = 0; k < 20; ++k) {
    std::mt19937 g(k);
    std::normal_distribution<double> nd(0.4, 0.02);
    std::vector<double> noisy;
    for (size_t i = 0; i < t.size(); ++i) noisy.push_back(nd(g));
    pass += dem::windowStats(t, noisy, 2.0, 8).stationary;
  }
  EXPECT_GE(pass, 14);
  // Too short a series for the window: NaN statistics, not zeros.
  const auto ws = dem::windowStats({0.0, 0.1}, {1.0, 2.0}, 1.0, 4);
  EXPECT_TRUE(std::isnan(ws.mean));
  EXPECT_FALSE(ws.stationary);
  EXPECT_THROW(dem::windowStats(t, v, 2.0, 2), std::invalid_argument);
  EXPECT_THROW(dem::windowStats(t, v, 0.0, 4), std::invalid_argument);
}

TEST(MixingMeasures, MontageOfPngs) {
  const auto dir = std::filesystem::temp_directory_path() / "dem_montage_test";
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "a.png").string(), out = (dir / "m.png").string();
  dem::plotSeries(a, "t", "x", "y", {{"s", {0, 1}, {0, 1}}});
  std::filesystem::remove(out);
  dem::writeMontage(out, {{"one", a}, {"two", a}, {"three", a}}, 2, "title");
  EXPECT_GT(std::filesystem::file_size(out), std::filesystem::file_size(a));
  try {
    dem::writeMontage(out, {{"x", (dir / "missing.png").string()}}, 2);
    FAIL() << "no error for a missing PNG";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos);
  }
}

}  // namespace t_mixing_measures
