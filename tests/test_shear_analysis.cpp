// The shear cell's measurements and figures (src/analysis/shear.hpp, src/output/shear_figures.hpp)
// on synthetic states whose answers are known exactly: simple-cubic lattices of spheres, a linear
// and a step velocity field, a layered and a random binary bed, with floor and lid beads that the
// mask must keep out.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cairo.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/shear.hpp"
#include "output/images.hpp"
#include "output/shear_figures.hpp"

namespace t_shear_analysis {  // one namespace per file: the tests compile in unity batches

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Spheres of radius r on a simple-cubic lattice of spacing a, centres at x0 + (i + 1/2) a (and so on)
/// for every centre inside [x0, x1) x [y0, y1) x [z0, z1); vx(y) gives the streamwise velocity.
void addLattice(dem::ShearState& s, double a, double r, double x0, double x1, double y0, double y1, double z0,
                double z1, const std::function<int(double, double)>& species, bool bed,
                const std::function<double(double)>& vx) {
  for (int j = 0; y0 + (j + 0.5) * a < y1; ++j)
    for (int i = 0; x0 + (i + 0.5) * a < x1; ++i)
      for (int k = 0; z0 + (k + 0.5) * a < z1; ++k) {
        const double x = x0 + (i + 0.5) * a, y = y0 + (j + 0.5) * a;
        s.x.push_back(x);
        s.y.push_back(y);
        s.z.push_back(z0 + (k + 0.5) * a);
        s.vx.push_back(vx(y));
        s.radius.push_back(r);
        s.species.push_back(species(x, y));
        s.bed.push_back(bed);
      }
}

/// A rough floor just above y = 0 and a rough lid just below y = H, species 2 and 3, bed = 0, with
/// absurd velocities: inside the bins, so any leak through the mask shows.
void addWallBeads(dem::ShearState& s, const dem::ShearCellGeometry& g, double r) {
  addLattice(s, 2 * r, r, 0, g.length, 0.2 - r, 0.2 + r, 0, g.width, [](double, double) { return 2; }, false,
             [](double) { return 1e3; });
  addLattice(s, 2 * r, r, 0, g.length, g.height - 0.2 - r, g.height - 0.2 + r, 0, g.width,
             [](double, double) { return 3; }, false, [](double) { return -1e3; });
}

/// The layered bed: large (species 0, r = 1) below y = 8, small (species 1, r = 1/2) above, in a
/// cell L = 24, W = 8, H = 24. Each layer fills its part of the cell at the simple-cubic pi/6, so
/// the small species' volume fraction is 16/24 = 2/3.
dem::ShearState layered(const dem::ShearCellGeometry& g, bool with_walls) {
  dem::ShearState s;
  addLattice(s, 2.0, 1.0, 0, g.length, 0, 8, 0, g.width, [](double, double) { return 0; }, true, [](double) { return 0.0; });
  addLattice(s, 1.0, 0.5, 0, g.length, 8, g.height, 0, g.width, [](double, double) { return 1; }, true,
             [](double) { return 0.0; });
  if (with_walls) addWallBeads(s, g, 0.5);
  return s;
}

template <class F>
std::string invalidArgumentOf(F&& f) {
  return dem::test::errorOf<std::invalid_argument>(f);
}

}  // namespace

TEST(ShearAnalysis, LinearVelocityGivesSlopeUOverHAndBandPoint8H) {
  const dem::ShearCellGeometry g{10.0, 4.0, 20.0, 2.0};
  const double U = g.lid_speed, H = g.height;
  dem::ShearState s;
  addLattice(s, 1.0, 0.5, 0, g.length, 0, H, 0, g.width, [](double x, double) { return int(x) % 2; }, true,
             [&](double y) { return U * y / H; });
  const dem::ShearState bare = s;
  addWallBeads(s, g, 0.5);
  const int bins = 16;  // dy = 1.25 a: the bins do not line up with the lattice planes
  const auto p = dem::shearProfiles(s, g, bins, 1);
  const auto r = dem::shearRate(p);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.fallback);
  EXPECT_GE(r.bins_used, 3);
  EXPECT_NEAR(r.slope, U / H, 1e-9);
  EXPECT_LT(r.slope_se, 1e-9);
  // The fitted bins are those with 0.1 <= u/U <= 0.9, i.e. mean heights in [0.1 H, 0.9 H].
  EXPECT_GE(r.y_from, 0.1 * H - 1e-12);
  EXPECT_LE(r.y_to, 0.9 * H + 1e-12);
  const double dy = H / bins;
  EXPECT_NEAR(r.band_thickness, 0.8 * H, dy);    // the brief: within one bin
  EXPECT_NEAR(r.band_thickness, 0.8 * H, 1e-9);  // piecewise-linear through exact points: exact
  EXPECT_NEAR(r.y10, 0.1 * H, 1e-9);
  EXPECT_NEAR(r.y90, 0.9 * H, 1e-9);
  for (int k = 0; k < bins; ++k) EXPECT_NEAR(p.u_norm[k], p.y_mean[k] / H, 1e-12) << k;
  EXPECT_EQ(p.outside, 0);

  // The floor and lid beads, inside the bins with velocities of +-1000, change nothing.
  const auto q = dem::shearProfiles(bare, g, bins, 1);
  for (int k = 0; k < bins; ++k) {
    EXPECT_EQ(p.count[k], q.count[k]);
    EXPECT_DOUBLE_EQ(p.u[k], q.u[k]);
    EXPECT_DOUBLE_EQ(p.solid_fraction[k], q.solid_fraction[k]);
  }
}

TEST(ShearAnalysis, StepProfileFallsBackToTheCentralHalf) {
  // u = 0 below H/2, U above, bins of two lattice planes: no bin has 0.1 <= u/U <= 0.9.
  const dem::ShearCellGeometry g{10.0, 4.0, 20.0, 3.0};
  dem::ShearState s;
  addLattice(s, 1.0, 0.5, 0, g.length, 0, g.height, 0, g.width, [](double, double) { return 0; }, true,
             [&](double y) { return y < 10 ? 0.0 : g.lid_speed; });
  const auto r = dem::shearRate(dem::shearProfiles(s, g, 10, 0));
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.fallback);
  // Bins with centres in [H/4, 3H/4]: centres 5, 7, ..., 15, mean heights the same; u = 0,0,0,U,U,U.
  // Least squares: sum (y - 10)(u - U/2) / sum (y - 10)^2 = 9 U / 70.
  EXPECT_EQ(r.bins_used, 6);
  EXPECT_NEAR(r.slope, 9 * g.lid_speed / 70, 1e-12);
  EXPECT_NEAR(r.y_from, 5, 1e-12);
  EXPECT_NEAR(r.y_to, 15, 1e-12);
  // The band: the line from (9, 0) to (11, U) crosses 0.1 U at 9.2 and 0.9 U at 10.8.
  EXPECT_NEAR(r.y10, 9.2, 1e-12);
  EXPECT_NEAR(r.y90, 10.8, 1e-12);
  EXPECT_NEAR(r.band_thickness, 1.6, 1e-12);

  // A resting lid: the fallback rule, no band.
  dem::ShearCellGeometry rest = g;
  rest.lid_speed = 0;
  const auto r0 = dem::shearRate(dem::shearProfiles(s, rest, 10, 0));
  EXPECT_TRUE(r0.fallback);
  EXPECT_TRUE(std::isnan(r0.band_thickness));
}

TEST(ShearAnalysis, SolidFractionOfSimpleCubicLattice) {
  // Spacing a, radius a/2: pi/6. Centre binning: a bin of height dy holds m planes, m = floor or
  // ceil of dy/a, each of volume (L/a)(W/a) pi a^3/6, so phi = (m a/dy) pi/6 and
  // |phi - pi/6| <= (pi/6) a/dy; exact when dy is a multiple of a; the bins' mean is exact always.
  const dem::ShearCellGeometry g{10.0, 4.0, 20.0, 1.0};
  dem::ShearState s;
  addLattice(s, 1.0, 0.5, 0, g.length, 0, g.height, 0, g.width, [](double, double) { return 0; }, true,
             [](double) { return 0.0; });
  addWallBeads(s, g, 0.5);
  const auto exact = dem::shearProfiles(s, g, 4, 0);  // dy = 5 a
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(exact.solid_fraction[k], kPi / 6, 1e-12) << k;
  const int bins = 3;  // dy = 6.67 a
  const auto p = dem::shearProfiles(s, g, bins, 0);
  const double dy = g.height / bins, bound = kPi / 6 * 1.0 / dy;
  double mean = 0;
  bool some_off = false;
  for (int k = 0; k < bins; ++k) {
    EXPECT_LE(std::abs(p.solid_fraction[k] - kPi / 6), bound + 1e-12) << k;
    some_off |= std::abs(p.solid_fraction[k] - kPi / 6) > 1e-6;
    mean += p.solid_fraction[k] / bins;
  }
  EXPECT_TRUE(some_off);  // the bound is not vacuous here: centre binning does show the planes
  EXPECT_NEAR(mean, kPi / 6, 1e-12);
}

TEST(ShearAnalysis, LayeredBedSmallOnTop) {
  const dem::ShearCellGeometry g{24.0, 8.0, 24.0, 1.0};
  const auto s = layered(g, true);
  const auto p = dem::shearProfiles(s, g, 6, 1);  // dy = 4: the interface y = 8 is a bin edge
  EXPECT_NEAR(p.c_overall, 2.0 / 3.0, 1e-12);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(p.y_norm[k], (k + 0.5) / 6, 1e-12);
    EXPECT_NEAR(p.c_norm[k], k < 2 ? 0.0 : 1.5, 1e-12) << k;
    EXPECT_NEAR(p.solid_fraction[k], kPi / 6, 1e-12) << k;
  }

  // Cells of side 4 (two large diameters): every cell is pure, N = 36, 12 of them large.
  const auto a = dem::shearSegregation(s, g, 1, 4.0);
  EXPECT_EQ(a.columns, 6);
  EXPECT_EQ(a.rows, 6);
  ASSERT_EQ(a.cells.cells_used, 36);
  EXPECT_NEAR(a.cells.is, 1.0, 1e-12);
  // Li's eq. 6.11 with pure cells of equal volume: sum (C_i - c)^2 = N c (1 - c), so
  // is_li = sqrt(N/(N - 1)) sqrt(c(1 - c)): sqrt(c(1-c)) up to the N - 1 of the formula.
  const double c = a.cells.c_global, N = a.cells.cells_used;
  EXPECT_NEAR(c, 1.0 / 3.0, 1e-12);  // species 0 (the large one)
  EXPECT_NEAR(a.cells.is_li, std::sqrt(N / (N - 1) * c * (1 - c)), 1e-12);
  EXPECT_GE(a.cells.is_li, std::sqrt(c * (1 - c)));
  EXPECT_LE(a.cells.is_li, std::sqrt(c * (1 - c)) * std::sqrt(N / (N - 1)) + 1e-12);
  // Centres of mass: small at (8.5 + 23.5)/2 = 16, large at (1 + 3 + 5 + 7)/4 = 4.
  EXPECT_NEAR(a.y_com_small, 16.0, 1e-12);
  EXPECT_NEAR(a.y_com_large, 4.0, 1e-12);
  EXPECT_NEAR(a.com_ratio, 4.0, 1e-12);

  // Cells of side 6 (three large diameters): the row [6, 12) straddles the interface. With C_i in
  // [0, 1], N Cbar(1 - Cbar) - sum (C_i - Cbar)^2 = sum C_i (1 - C_i) <= n_mixed / 4, hence
  // IS >= sqrt(1 - n_mixed / (4 N Cbar (1 - Cbar))): the cell-edge effect, one row of 4 cells.
  // Here each mixed cell holds 12 large (volume 12) and 192 small (volume 24): C = 1/3, so
  // IS^2 = 1 - 4 (2/9) / (16 (2/9)) = 3/4 exactly.
  const auto b = dem::shearSegregation(s, g, 1, 6.0);
  ASSERT_EQ(b.cells.cells_used, 16);
  const double cb = b.cells.c_mean;
  EXPECT_GE(b.cells.is, std::sqrt(1 - 4 / (4 * 16 * cb * (1 - cb))) - 1e-12);
  EXPECT_LT(b.cells.is, 1.0);
  EXPECT_NEAR(b.cells.is, std::sqrt(0.75), 1e-12);
  // is_li = sqrt(N/(N-1)) IS sqrt(c(1-c)) when C_avg = Cbar (equal cell volumes, as here).
  const double cg = b.cells.c_global;
  EXPECT_NEAR(cg, cb, 1e-12);
  EXPECT_NEAR(b.cells.is_li, std::sqrt(16.0 / 15.0) * b.cells.is * std::sqrt(cg * (1 - cg)), 1e-12);
  EXPECT_GT(b.cells.random_floor, 0.0);
  EXPECT_LT(b.cells.random_floor, 0.2);

  // Which species is called small does not change IS; it inverts the centre-of-mass ratio.
  const auto swapped = dem::shearSegregation(s, g, 0, 4.0);
  EXPECT_NEAR(swapped.cells.is, a.cells.is, 1e-12);
  EXPECT_NEAR(swapped.com_ratio, 0.25, 1e-12);
}

TEST(ShearAnalysis, RandomMixtureSitsAtItsRandomFloor) {
  const dem::ShearCellGeometry g{60.0, 6.0, 30.0, 1.0};
  std::mt19937 rng(20050);
  dem::ShearState s;
  addLattice(s, 1.0, 0.5, 0, g.length, 0, g.height, 0, g.width, [&](double, double) { return int(rng() & 1u); }, true,
             [](double) { return 0.0; });
  addWallBeads(s, g, 0.5);
  const auto a = dem::shearSegregation(s, g, 1, 3.0);  // 20 x 10 cells of 3 x 3 x 6 = 54 spheres
  ASSERT_EQ(a.cells.cells_used, 200);
  EXPECT_NEAR(a.cells.mean_particles_per_cell, 54.0, 1e-12);
  EXPECT_NEAR(a.cells.random_floor, std::sqrt(1.0 / 54), 1e-12);  // equal volumes: Kish n_eff = n
  // IS^2 of a binomial mixture: a mean of N = 200 squared deviations, each ~ chi^2_1 scaled, so
  // sd(IS^2) / IS^2 ~ sqrt(2/N) = 0.1 and sd(IS) / IS ~ 0.05: 15 % is three standard deviations.
  EXPECT_NEAR(a.cells.is / a.cells.random_floor, 1.0, 0.15);
  EXPECT_NEAR(a.com_ratio, 1.0, 0.05);

  // x is periodic: shifting every centre by -L or +2L (wrapped back) changes nothing.
  dem::ShearState shifted = s;
  for (std::size_t i = 0; i < shifted.x.size(); ++i) shifted.x[i] += (i % 2 ? -1.0 : 2.0) * g.length;
  const auto b = dem::shearSegregation(shifted, g, 1, 3.0);
  EXPECT_EQ(b.cells.cells_used, a.cells.cells_used);
  EXPECT_NEAR(b.cells.is, a.cells.is, 1e-12);
}

TEST(ShearAnalysis, AverageOfProfilesSkipsEmptyBins) {
  const dem::ShearCellGeometry g{10.0, 4.0, 20.0, 2.0};
  dem::ShearState s;
  addLattice(s, 1.0, 0.5, 0, g.length, 0, g.height, 0, g.width, [](double x, double) { return int(x) % 2; }, true,
             [&](double y) { return g.lid_speed * y / g.height; });
  const auto p = dem::shearProfiles(s, g, 10, 1);
  dem::ShearState fast = s;  // twice the velocity, and the top half empty
  fast.x.clear(), fast.y.clear(), fast.z.clear(), fast.vx.clear(), fast.radius.clear(), fast.species.clear(),
      fast.bed.clear();
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (s.y[i] < 10) {
      fast.x.push_back(s.x[i]), fast.y.push_back(s.y[i]), fast.z.push_back(s.z[i]);
      fast.vx.push_back(2 * s.vx[i]), fast.radius.push_back(s.radius[i]), fast.species.push_back(s.species[i]);
      fast.bed.push_back(1);
    }
  const auto q = dem::shearProfiles(fast, g, 10, 1);
  const auto a = dem::averageShearProfiles({p, q});
  ASSERT_EQ(a.bins(), 10);
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(a.u[k], k < 5 ? 1.5 * p.u[k] : p.u[k], 1e-12) << k;  // the empty bins of q skipped
    EXPECT_NEAR(a.solid_fraction[k], k < 5 ? kPi / 6 : kPi / 12, 1e-12) << k;
    EXPECT_EQ(a.count[k], p.count[k] + q.count[k]);
  }
  EXPECT_NEAR(a.height, g.height, 1e-12);
  EXPECT_NE(invalidArgumentOf([&] { dem::averageShearProfiles({}); }).find("no profiles"), std::string::npos);
  EXPECT_NE(invalidArgumentOf([&] { dem::averageShearProfiles({p, dem::shearProfiles(s, g, 8, 1)}); }).find("bins"),
            std::string::npos);
}

TEST(ShearAnalysis, RejectsBadInputNamingTheArgument) {
  const dem::ShearCellGeometry g{24.0, 8.0, 24.0, 1.0};
  const auto s = layered(g, false);
  EXPECT_NE(invalidArgumentOf([&] { dem::shearProfiles(s, g, 0, 1); }).find("bins"), std::string::npos);
  dem::ShearCellGeometry flat = g;
  flat.height = 0;
  EXPECT_NE(invalidArgumentOf([&] { dem::shearProfiles(s, flat, 6, 1); }).find("height"), std::string::npos);
  EXPECT_NE(invalidArgumentOf([&] { dem::shearSegregation(s, flat, 1, 4.0); }).find("height"), std::string::npos);
  dem::ShearCellGeometry thin = g;
  thin.width = -1;
  EXPECT_NE(invalidArgumentOf([&] { dem::shearProfiles(s, thin, 6, 1); }).find("width"), std::string::npos);
  EXPECT_NE(invalidArgumentOf([&] { dem::shearProfiles(s, g, 6, 2); }).find("small_species"), std::string::npos);
  EXPECT_NE(invalidArgumentOf([&] { dem::shearSegregation(s, g, 1, 0.0); }).find("cell"), std::string::npos);
  EXPECT_NE(invalidArgumentOf([&] { dem::shearSegregation(s, g, 1, 4.0, 0); }).find("min_particles"),
            std::string::npos);
  dem::ShearState no_mask = s;
  no_mask.bed.clear();
  EXPECT_NE(invalidArgumentOf([&] { dem::shearProfiles(no_mask, g, 6, 1); }).find("bed"), std::string::npos);
  dem::ShearState no_v = s;
  no_v.vx.pop_back();
  EXPECT_NE(invalidArgumentOf([&] { dem::shearProfiles(no_v, g, 6, 1); }).find("vx"), std::string::npos);
  EXPECT_NO_THROW(dem::shearSegregation(no_v, g, 1, 4.0));  // vx is not needed there
  dem::ShearState third = s;
  third.species[0] = 2;  // a third species marked as bed
  EXPECT_NE(invalidArgumentOf([&] { dem::shearSegregation(third, g, 1, 4.0); }).find("species 2"), std::string::npos);
  third.bed[0] = 0;      // ... or a bead correctly masked out
  EXPECT_NO_THROW(dem::shearSegregation(third, g, 1, 4.0));
  const auto m = dem::bedMask({0, 1, 2, 3, -1}, 2);
  EXPECT_EQ(m, (std::vector<char>{1, 1, 0, 0, 0}));
}

namespace {

struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/dem_test_shear_XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// The file starts with the PNG signature, and cairo reads it back: its width and height.
std::pair<int, int> pngSize(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string head(8, '\0');
  f.read(&head[0], 8);
  EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_GT(std::filesystem::file_size(path), 1000u) << path;
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  const std::pair<int, int> wh{cairo_image_surface_get_width(png), cairo_image_surface_get_height(png)};
  cairo_surface_destroy(png);
  return wh;
}

/// Pixels in rows [row0, row1) (fractions of the height) of a PNG whose blue channel exceeds the
/// red one by more than 40 (sign = +1: speciesColour(0), blue, at any depth shade) or the red the
/// blue (sign = -1: speciesColour(1), orange). Grey beads, lines, text and background have r = g = b.
int countHue(const std::string& path, int sign, double row0, double row1) {
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  const int w = cairo_image_surface_get_width(png), h = cairo_image_surface_get_height(png);
  const int stride = cairo_image_surface_get_stride(png);
  const unsigned char* data = cairo_image_surface_get_data(png);
  int n = 0;
  for (int y = int(row0 * h); y < int(row1 * h) && data; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t p = reinterpret_cast<const std::uint32_t*>(data + y * stride)[x];
      const int r = (p >> 16) & 255, b = p & 255;
      n += sign * (b - r) > 40;
    }
  cairo_surface_destroy(png);
  return n;
}

}  // namespace

TEST(ShearFigures, SideViewAndProfilePlotsWritePngs) {
  TempDir tmp;
  const dem::ShearCellGeometry g{24.0, 8.0, 24.0, 1.0};
  const auto s = layered(g, true);
  const std::string side = tmp.path + "/side.png";
  dem::drawShearCellSideView(side, s, g, "layered, t = 0 s", 600);
  const auto [w, h] = pngSize(side);
  EXPECT_LE(std::max(w, h), 600);
  EXPECT_GT(h, w);  // one scale: a square cell plus the title band is taller than wide
  // The large species (0, blue) fills the bottom third of the cell (y < 8: the image's lowest
  // ~30 %), the small one (1, orange) the rest; the floor and lid beads are grey.
  const int blue = +1, orange = -1;
  EXPECT_GT(countHue(side, blue, 0.75, 0.95), 1000);
  EXPECT_EQ(countHue(side, blue, 0.1, 0.6), 0);
  EXPECT_GT(countHue(side, orange, 0.1, 0.6), 1000);
  EXPECT_EQ(countHue(side, orange, 0.8, 1.0), 0);

  dem::ShearState mixed;
  std::mt19937 rng(7);
  addLattice(mixed, 1.0, 0.5, 0, g.length, 0, g.height, 0, g.width, [&](double, double) { return int(rng() & 1u); },
             true, [&](double y) { return g.lid_speed * y / g.height; });
  const std::vector<dem::NamedShearProfile> named = {{"layered", dem::shearProfiles(s, g, 12, 1)},
                                                     {"mixed", dem::shearProfiles(mixed, g, 12, 1)}};
  const std::string conc = tmp.path + "/conc.png", vel = tmp.path + "/vel.png";
  dem::plotShearProfiles(conc, "small-bead concentration", named, dem::ShearProfileQuantity::Concentration);
  dem::plotShearProfiles(vel, "velocity", {named[1]}, dem::ShearProfileQuantity::Velocity);
  pngSize(conc);
  pngSize(vel);
  // Both panels in one PNG (the default): twice as wide as a panel; the temporary panels are gone.
  // A profile of a resting lid (u/U undefined) draws nothing in the velocity panel: not an error.
  dem::ShearCellGeometry rest = g;
  rest.lid_speed = 0;
  const std::string both = tmp.path + "/both.png";
  dem::plotShearProfiles(both, "shear cell", {{"start", dem::shearProfiles(s, rest, 12, 1)}, named[1]});
  const auto [bw, bh] = pngSize(both);
  EXPECT_EQ(bw, 2 * 640);
  EXPECT_GT(bh, 600);
  EXPECT_FALSE(std::filesystem::exists(both + ".tmp-c.png"));
  EXPECT_FALSE(std::filesystem::exists(both + ".tmp-u.png"));
}

TEST(ShearFigures, RejectBadInputNamingTheArgument) {
  TempDir tmp;
  const std::string out = tmp.path + "/x.png";
  dem::ShearCellGeometry g{24.0, 8.0, 24.0, 1.0};
  const auto s = layered(g, false);
  dem::ShearCellGeometry flat = g;
  flat.height = 0;
  EXPECT_NE(invalidArgumentOf([&] { dem::drawShearCellSideView(out, s, flat, "t"); }).find("height"),
            std::string::npos);
  dem::ShearCellGeometry none = g;
  none.length = -2;
  EXPECT_NE(invalidArgumentOf([&] { dem::drawShearCellSideView(out, s, none, "t"); }).find("length"),
            std::string::npos);
  dem::ShearState no_z = s;
  no_z.z.clear();
  EXPECT_NE(invalidArgumentOf([&] { dem::drawShearCellSideView(out, no_z, g, "t"); }).find("z has"), std::string::npos);

  EXPECT_NE(invalidArgumentOf([&] {
              dem::plotShearProfiles(out, "t", {}, dem::ShearProfileQuantity::Concentration);
            }).find("no profiles"),
            std::string::npos);
  dem::NamedShearProfile empty{"empty", {}};  // bins < 1
  empty.profile.height = 1;
  EXPECT_NE(invalidArgumentOf([&] {
              dem::plotShearProfiles(out, "t", {empty}, dem::ShearProfileQuantity::Concentration);
            }).find("bins"),
            std::string::npos);
  dem::NamedShearProfile low{"low", dem::shearProfiles(s, g, 6, 1)};
  low.profile.height = 0;
  EXPECT_NE(invalidArgumentOf([&] {
              dem::plotShearProfiles(out, "t", {low}, dem::ShearProfileQuantity::Concentration);
            }).find("height"),
            std::string::npos);
  dem::ShearCellGeometry rest = g;
  rest.lid_speed = 0;
  const dem::NamedShearProfile still{"still", dem::shearProfiles(s, rest, 6, 1)};
  EXPECT_NE(invalidArgumentOf([&] {
              dem::plotShearProfiles(out, "t", {still}, dem::ShearProfileQuantity::Velocity);
            }).find("lid_speed"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace t_shear_analysis
