// Shear-cell measurements; definitions and conventions are in shear.hpp.
#include "analysis/shear.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad(const char* who, const std::string& what) {
  throw std::invalid_argument(std::string(who) + ": " + what);
}

void checkGeometry(const ShearCellGeometry& g, const char* who) {
  const std::pair<const char*, double> dims[] = {{"length", g.length}, {"width", g.width}, {"height", g.height}};
  for (const auto& [name, v] : dims)
    if (!(v > 0) || !std::isfinite(v)) bad(who, std::string(name) + " must be finite and > 0 (got " + std::to_string(v) + ")");
  if (!std::isfinite(g.lid_speed)) bad(who, "lid_speed must be finite");
}

void checkSmall(int small_species, const char* who) {
  if (small_species != 0 && small_species != 1)
    bad(who, "small_species must be 0 or 1 (got " + std::to_string(small_species) + ")");
}

/// x, y, radius, species, bed (and vx when need_vx) of equal length; bed particles of species 0/1.
void checkState(const ShearState& s, bool need_vx, const char* who) {
  const std::size_t n = s.x.size();
  const std::pair<const char*, std::size_t> sizes[] = {{"y", s.y.size()},           {"radius", s.radius.size()},
                                                       {"species", s.species.size()}, {"bed", s.bed.size()},
                                                       {"vx", need_vx ? s.vx.size() : n}};
  for (const auto& [name, m] : sizes)
    if (m != n)
      bad(who, std::string(name) + " has " + std::to_string(m) + " entries but x has " + std::to_string(n) +
                   " (bed is a required mask, one entry per particle)");
  for (std::size_t i = 0; i < n; ++i)
    if (s.bed[i] && s.species[i] != 0 && s.species[i] != 1)
      bad(who, "bed particle " + std::to_string(i) + " has species " + std::to_string(s.species[i]) +
                   " (bed species must be 0 or 1; mark floor and lid beads bed = 0)");
}

}  // namespace

std::vector<char> bedMask(const std::vector<int>& species, int bed_species) {
  if (bed_species < 1) bad("bedMask", "bed_species must be >= 1 (got " + std::to_string(bed_species) + ")");
  std::vector<char> m(species.size());
  for (std::size_t i = 0; i < species.size(); ++i) m[i] = species[i] >= 0 && species[i] < bed_species;
  return m;
}

ShearProfiles shearProfiles(const ShearState& s, const ShearCellGeometry& g, int bins, int small_species) {
  const char* who = "shearProfiles";
  if (bins < 1) bad(who, "bins must be >= 1 (got " + std::to_string(bins) + ")");
  checkGeometry(g, who);
  checkSmall(small_species, who);
  checkState(s, true, who);
  const double H = g.height, dy = H / bins;
  std::vector<double> v(bins, 0.0), vs(bins, 0.0), vu(bins, 0.0), vy(bins, 0.0);
  ShearProfiles p;
  p.height = H;
  p.lid_speed = g.lid_speed;
  p.small_species = small_species;
  p.count.assign(bins, 0);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!s.bed[i]) continue;
    if (!(s.y[i] >= 0 && s.y[i] < H)) {
      ++p.outside;
      continue;
    }
    const int k = std::min(bins - 1, int(s.y[i] / dy));
    const double w = s.radius[i] * s.radius[i] * s.radius[i];
    v[k] += w;
    vu[k] += w * s.vx[i];
    vy[k] += w * s.y[i];
    if (s.species[i] == small_species) vs[k] += w;
    ++p.count[k];
  }
  double sum_v = 0, sum_vs = 0;
  for (int k = 0; k < bins; ++k) sum_v += v[k], sum_vs += vs[k];
  p.c_overall = sum_v > 0 ? sum_vs / sum_v : kNaN;
  const double bin_volume = g.length * g.width * dy;
  for (int k = 0; k < bins; ++k) {
    const bool any = v[k] > 0;
    p.y_mid.push_back((k + 0.5) * dy);
    p.y_norm.push_back((k + 0.5) / bins);
    p.y_mean.push_back(any ? vy[k] / v[k] : kNaN);
    p.u.push_back(any ? vu[k] / v[k] : kNaN);
    p.u_norm.push_back(any && g.lid_speed != 0 ? p.u.back() / g.lid_speed : kNaN);
    p.solid_fraction.push_back(4.0 / 3.0 * kPi * v[k] / bin_volume);
    p.c_small.push_back(any ? vs[k] / v[k] : kNaN);
    p.c_norm.push_back(any && p.c_overall > 0 ? p.c_small.back() / p.c_overall : kNaN);
  }
  return p;
}

ShearProfiles averageShearProfiles(const std::vector<ShearProfiles>& ps) {
  const char* who = "averageShearProfiles";
  if (ps.empty()) bad(who, "no profiles to average");
  const int nb = ps.front().bins();
  for (std::size_t j = 0; j < ps.size(); ++j) {
    const ShearProfiles& p = ps[j];
    const std::size_t n = std::size_t(p.bins());
    if (p.bins() != nb || p.small_species != ps.front().small_species)
      bad(who, "profile " + std::to_string(j) + " has " + std::to_string(p.bins()) + " bins and small species " +
                   std::to_string(p.small_species) + ", profile 0 " + std::to_string(nb) + " and " +
                   std::to_string(ps.front().small_species));
    for (std::size_t m : {p.y_mean.size(), p.count.size(), p.u.size(), p.u_norm.size(), p.solid_fraction.size(),
                          p.c_small.size(), p.c_norm.size()})
      if (m != n) bad(who, "profile " + std::to_string(j) + " has arrays of different lengths");
  }
  auto finiteMean = [&](std::vector<double> ShearProfiles::*field, int k) {
    double sum = 0;
    int n = 0;
    for (const ShearProfiles& p : ps)
      if (std::isfinite((p.*field)[k])) sum += (p.*field)[k], ++n;
    return n ? sum / n : kNaN;
  };
  ShearProfiles a;
  a.small_species = ps.front().small_species;
  double c_sum = 0;
  int c_n = 0;
  for (const ShearProfiles& p : ps) {
    a.height += p.height / double(ps.size());
    a.lid_speed += p.lid_speed / double(ps.size());
    if (std::isfinite(p.c_overall)) c_sum += p.c_overall, ++c_n;
    a.outside += p.outside;
  }
  a.c_overall = c_n ? c_sum / c_n : kNaN;
  for (int k = 0; k < nb; ++k) {
    a.y_mid.push_back((k + 0.5) * a.height / nb);
    a.y_norm.push_back((k + 0.5) / nb);
    a.y_mean.push_back(finiteMean(&ShearProfiles::y_mean, k));
    int count = 0;
    double phi = 0;
    for (const ShearProfiles& p : ps) count += p.count[k], phi += p.solid_fraction[k] / double(ps.size());
    a.count.push_back(count);
    a.u.push_back(finiteMean(&ShearProfiles::u, k));
    a.u_norm.push_back(finiteMean(&ShearProfiles::u_norm, k));
    a.solid_fraction.push_back(phi);
    a.c_small.push_back(finiteMean(&ShearProfiles::c_small, k));
    a.c_norm.push_back(finiteMean(&ShearProfiles::c_norm, k));
  }
  return a;
}

ShearRate shearRate(const ShearProfiles& p) {
  const int nb = p.bins();
  const std::size_t need = std::size_t(nb);
  if (p.y_mean.size() != need || p.u.size() != need || p.count.size() != need)
    bad("shearRate", "profile arrays differ in length");
  const double U = p.lid_speed, H = p.height;
  auto usable = [&](int k) { return p.count[k] > 0 && std::isfinite(p.u[k]) && std::isfinite(p.y_mean[k]); };
  ShearRate r;

  // Which bins to fit.
  std::vector<int> pick;
  if (U != 0)
    for (int k = 0; k < nb; ++k)
      if (usable(k) && p.u[k] / U >= 0.1 && p.u[k] / U <= 0.9) pick.push_back(k);
  if (pick.size() < 3) {
    r.fallback = true;
    pick.clear();
    for (int k = 0; k < nb; ++k)
      if (usable(k) && p.y_mid[k] >= 0.25 * H && p.y_mid[k] <= 0.75 * H) pick.push_back(k);
  }
  r.bins_used = int(pick.size());
  r.slope = r.slope_se = r.y_from = r.y_to = kNaN;
  if (pick.size() >= 3) {
    double sy = 0, su = 0;
    for (int k : pick) sy += p.y_mean[k], su += p.u[k];
    const double n = double(pick.size()), ybar = sy / n, ubar = su / n;
    double sxx = 0, sxy = 0;
    for (int k : pick) sxx += (p.y_mean[k] - ybar) * (p.y_mean[k] - ybar), sxy += (p.y_mean[k] - ybar) * (p.u[k] - ubar);
    if (sxx > 0) {
      r.ok = true;
      r.slope = sxy / sxx;
      double ssr = 0;
      for (int k : pick) {
        const double e = p.u[k] - (ubar + r.slope * (p.y_mean[k] - ybar));
        ssr += e * e;
      }
      r.slope_se = std::sqrt(ssr / (n - 2) / sxx);
      r.y_from = r.y_to = p.y_mean[pick.front()];
      for (int k : pick) r.y_from = std::min(r.y_from, p.y_mean[k]), r.y_to = std::max(r.y_to, p.y_mean[k]);
    }
  }

  // Shear band: first upward crossings of 0.1 and 0.9 of u / U.
  auto crossing = [&](double level) {
    if (U == 0) return kNaN;
    int prev = -1;
    for (int k = 0; k < nb; ++k) {
      if (!usable(k)) continue;
      const double f = p.u[k] / U;
      if (f >= level) {
        if (prev < 0) return f == level ? p.y_mean[k] : kNaN;  // already above it at the lowest bin
        const double f0 = p.u[prev] / U, t = (level - f0) / (f - f0);
        return p.y_mean[prev] + t * (p.y_mean[k] - p.y_mean[prev]);
      }
      prev = k;
    }
    return kNaN;
  };
  r.y10 = crossing(0.1);
  r.y90 = crossing(0.9);
  r.band_thickness = r.y90 - r.y10;
  return r;
}

ShearSegregation shearSegregation(const ShearState& s, const ShearCellGeometry& g, int small_species, double cell,
                                  int min_particles) {
  const char* who = "shearSegregation";
  if (!(cell > 0) || !std::isfinite(cell)) bad(who, "cell must be finite and > 0 (got " + std::to_string(cell) + ")");
  if (min_particles < 1) bad(who, "min_particles must be >= 1 (got " + std::to_string(min_particles) + ")");
  checkGeometry(g, who);
  checkSmall(small_species, who);
  checkState(s, false, who);
  const double L = g.length, H = g.height;
  ShearSegregation out;
  out.columns = std::max(1, int(std::lround(L / cell)));
  out.cell_side = L / out.columns;
  const double c = out.cell_side;
  out.rows = std::max(1, int(std::ceil(H / c - 1e-9)));

  // Each counted particle goes to the centre of its box cell; segregationStats then bins it there.
  std::vector<double> cx, cy, r;
  std::vector<int> sp;
  double ws[2] = {0, 0}, wy[2] = {0, 0};
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!s.bed[i] || !(s.y[i] >= 0 && s.y[i] <= H) || !std::isfinite(s.x[i])) continue;
    const double xw = s.x[i] - L * std::floor(s.x[i] / L);  // periodic image in [0, L]
    const int col = std::clamp(int(xw / c), 0, out.columns - 1), row = std::clamp(int(s.y[i] / c), 0, out.rows - 1);
    cx.push_back((col + 0.5) * c);
    cy.push_back((row + 0.5) * c);
    r.push_back(s.radius[i]);
    sp.push_back(s.species[i]);
    const double w = s.radius[i] * s.radius[i] * s.radius[i];
    const int which = s.species[i] == small_species ? 0 : 1;
    ws[which] += w;
    wy[which] += w * s.y[i];
  }
  const double cover = c * (std::max(out.columns, out.rows) + 1);  // the grid [-m c, m c)^2 holds the box
  out.cells = segregationStats(cx, cy, r, sp, cover, c, min_particles);
  out.y_com_small = ws[0] > 0 ? wy[0] / ws[0] : kNaN;
  out.y_com_large = ws[1] > 0 ? wy[1] / ws[1] : kNaN;
  out.com_ratio = out.y_com_small / out.y_com_large;
  return out;
}

}  // namespace dem
