// Radial concentration profile; see profile.hpp.
#include "analysis/profile.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis.hpp"

namespace dem {

RadialProfile radialProfile(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& radius, const std::vector<int>& species,
                            double drum_radius, int small_species, double bin) {
  if (!(bin > 0)) throw std::invalid_argument("radialProfile: bin must be > 0");
  if (species.size() != x.size()) throw std::invalid_argument("radialProfile: species and x differ in length");
  RadialProfile p;
  const FreeSurface s = freeSurface(x, y, radius, drum_radius);
  if (!s.ok) return p;
  p.ok = true;
  p.cx = 0.5 * (s.x_lo + s.x_hi);
  p.cy = s.a + s.b * p.cx;
  const int nb = int(std::ceil(2 * drum_radius / bin));
  std::vector<double> vs(size_t(nb), 0.0), va(size_t(nb), 0.0);
  p.count.assign(size_t(nb), 0);
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] * x[i] + y[i] * y[i] > drum_radius * drum_radius) continue;
    if (y[i] > s.a + s.b * x[i]) continue;  // above the surface line: saltating or in the air
    const double d = std::hypot(x[i] - p.cx, y[i] - p.cy);
    const int k = int(d / bin);
    if (k >= nb) continue;
    const double v = radius[i] * radius[i] * radius[i];
    va[size_t(k)] += v;
    if (species[i] == small_species) vs[size_t(k)] += v;
    ++p.count[size_t(k)];
  }
  for (int k = 0; k < nb; ++k) {
    p.r_mid.push_back((k + 0.5) * bin);
    p.c_small.push_back(va[size_t(k)] > 0 ? vs[size_t(k)] / va[size_t(k)] : std::numeric_limits<double>::quiet_NaN());
  }
  return p;
}

}  // namespace dem
