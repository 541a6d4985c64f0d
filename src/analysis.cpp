// Tumbler analysis; definitions, sources and conventions are in analysis.hpp.
#include "analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void checkSizes(std::size_t n, std::size_t a, std::size_t b, const char* who) {
  if (a != n || b != n) throw std::invalid_argument(std::string(who) + ": input arrays differ in length");
}
}  // namespace

double sphereMass(double radius, double density) { return 4.0 / 3.0 * kPi * radius * radius * radius * density; }

SegregationStats segregationStats(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<double>& radius, const std::vector<int>& species,
                                  double drum_radius, double cell_size, int min_particles) {
  checkSizes(x.size(), y.size(), radius.size(), "segregationStats");
  checkSizes(x.size(), species.size(), species.size(), "segregationStats");
  if (!(drum_radius > 0) || !(cell_size > 0))
    throw std::invalid_argument("segregationStats: drum_radius and cell_size must be > 0");
  // Grid: cell (i, j) covers [i c, (i+1) c) x [j c, (j+1) c), i, j in [-m, m).
  const int m = int(std::ceil(drum_radius / cell_size));
  const int side = 2 * m;
  struct Cell { double v0 = 0, v = 0, v2 = 0; int n = 0; };
  std::vector<Cell> cells(std::size_t(side) * side);
  for (std::size_t p = 0; p < x.size(); ++p) {
    const int i = int(std::floor(x[p] / cell_size)) + m, j = int(std::floor(y[p] / cell_size)) + m;
    if (i < 0 || j < 0 || i >= side || j >= side) continue;  // outside the drum: escaped
    const double vol = radius[p] * radius[p] * radius[p];
    Cell& c = cells[std::size_t(j) * side + i];
    c.v += vol;
    c.v2 += vol * vol;
    if (species[p] == 0) c.v0 += vol;
    ++c.n;
  }
  SegregationStats st;
  double sum_c = 0, sum_v0 = 0, sum_v = 0, sum_inv_neff = 0;
  long particles = 0;
  for (const Cell& c : cells)
    if (c.n >= min_particles && c.n > 0) {
      ++st.cells_used;
      sum_c += c.v0 / c.v;
      sum_v0 += c.v0;
      sum_v += c.v;
      sum_inv_neff += c.v2 / (c.v * c.v);
      particles += c.n;
    }
  const int N = st.cells_used;
  if (N < 2) {
    st.is = st.is_li = st.c_mean = st.c_global = st.random_floor = kNaN;
    return st;
  }
  st.c_mean = sum_c / N;
  st.c_global = sum_v0 / sum_v;
  st.mean_particles_per_cell = double(particles) / N;
  double ss_mean = 0, ss_global = 0;
  for (const Cell& c : cells)
    if (c.n >= min_particles && c.n > 0) {
      const double ci = c.v0 / c.v;
      ss_mean += (ci - st.c_mean) * (ci - st.c_mean);
      ss_global += (ci - st.c_global) * (ci - st.c_global);
    }
  st.is_li = std::sqrt(ss_global / (N - 1));  // eq. 6.11 verbatim
  const double denom = st.c_mean * (1 - st.c_mean);
  st.is = denom > 0 ? std::min(1.0, std::sqrt(ss_mean / N / denom)) : kNaN;
  st.random_floor = std::sqrt(sum_inv_neff / N);
  return st;
}

double intensityOfSegregation(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& radius, const std::vector<int>& species,
                              double drum_radius, double cell_size, int min_particles) {
  return segregationStats(x, y, radius, species, drum_radius, cell_size, min_particles).is;
}

FreeSurface freeSurface(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& radius, double drum_radius) {
  checkSizes(x.size(), y.size(), radius.size(), "freeSurface");
  FreeSurface out;
  const double R = drum_radius;
  double x_lo = 1e300, x_hi = -1e300, d_max = 0;
  for (std::size_t p = 0; p < x.size(); ++p)
    if (x[p] * x[p] + y[p] * y[p] <= R * R) {
      x_lo = std::min(x_lo, x[p]);
      x_hi = std::max(x_hi, x[p]);
      d_max = std::max(d_max, 2 * radius[p]);
    }
  if (!(x_hi > x_lo)) return out;

  double a = 0, b = 0;  // surface line y = a + b x
  auto fit = [&](double lo, double hi) {
    const double w = 0.6 * (hi - lo), start = lo + 0.2 * (hi - lo);
    const int nbins = int(std::min(15.0, std::floor(w / std::max(d_max, 1e-300))));
    if (nbins < 3) return false;
    std::vector<double> bx(nbins), by(nbins, -1e300);
    for (std::size_t p = 0; p < x.size(); ++p) {
      // Not a surface candidate: outside the drum, or in the layer on its wall (centre within 1.5
      // largest diameters of it), where cohesive beads coat the wall and ride round with it.
      const double r2 = x[p] * x[p] + y[p] * y[p], wall_layer = R - 1.5 * d_max;
      if (r2 > R * R || (wall_layer > 0 && r2 > wall_layer * wall_layer)) continue;
      const int k = int(std::floor((x[p] - start) / w * nbins));
      if (k < 0 || k >= nbins || y[p] + radius[p] <= by[k]) continue;
      by[k] = y[p] + radius[p];
      bx[k] = x[p];
    }
    std::vector<char> use(nbins);
    for (int k = 0; k < nbins; ++k) use[k] = by[k] > -1e299;
    for (int pass = 0; pass < 2; ++pass) {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (int k = 0; k < nbins; ++k)
        if (use[k]) n += 1, sx += bx[k], sy += by[k], sxx += bx[k] * bx[k], sxy += bx[k] * by[k];
      const double det = n * sxx - sx * sx;
      if (n < 3 || !(det > 0)) return false;
      b = (n * sxy - sx * sy) / det;
      a = (sy - b * sx) / n;
      for (int k = 0; k < nbins; ++k)  // drop outliers (saltating particles) for the second pass
        if (use[k] && std::abs(by[k] - (a + b * bx[k])) > 2 * d_max) use[k] = 0;
    }
    return true;
  };
  if (!fit(x_lo, x_hi)) return out;
  double chord_lo = x_lo, chord_hi = x_hi;
  // Chord of the fitted line in the drum: x^2 + (a + b x)^2 = R^2.
  const double qa = 1 + b * b, qb = 2 * a * b, qc = a * a - R * R, disc = qb * qb - 4 * qa * qc;
  if (disc > 0) {
    const double c_lo = (-qb - std::sqrt(disc)) / (2 * qa), c_hi = (-qb + std::sqrt(disc)) / (2 * qa);
    const double lo = std::max(x_lo, c_lo), hi = std::min(x_hi, c_hi);
    if (hi > lo) {
      const double a0 = a, b0 = b;
      if (!fit(lo, hi)) a = a0, b = b0;
      chord_lo = c_lo;
      chord_hi = c_hi;
    }
  }
  out.ok = true;
  out.a = a;
  out.b = b;
  out.x_lo = chord_lo;
  out.x_hi = chord_hi;
  return out;
}

double dynamicAngleOfRepose(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& radius, double drum_radius) {
  const FreeSurface s = freeSurface(x, y, radius, drum_radius);
  return s.ok ? std::atan(s.b) * 180.0 / kPi : kNaN;
}

}  // namespace dem
