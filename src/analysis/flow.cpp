// The flowing layer of a tumbler bed; see flow.hpp.
#include "analysis/flow.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {

FlowProfile flowProfileAbout(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& vx, const std::vector<double>& vy, double b,
                             double cx, double cy, double omega, double bin, double half_width) {
  if (!(bin > 0)) throw std::invalid_argument("flowProfile: bin must be > 0");
  if (!(half_width > 0)) throw std::invalid_argument("flowProfile: half_width must be > 0");
  if (y.size() != x.size() || vx.size() != x.size() || vy.size() != x.size())
    throw std::invalid_argument("flowProfile: x, y, vx, vy differ in length");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FlowProfile p;
  p.cx = cx;
  p.cy = cy;
  const double L = std::sqrt(1 + b * b);
  const double tx = 1 / L, ty = b / L;   // along the surface, towards +x
  const double mx = b / L, my = -1 / L;  // into the bed
  const double sgn = omega >= 0 ? -1.0 : 1.0;
  p.sx = sgn * tx;
  p.sy = sgn * ty;
  p.surface_velocity = p.thickness = nan;
  std::vector<double> su, sd;
  for (size_t i = 0; i < x.size(); ++i) {
    const double rx = x[i] - cx, ry = y[i] - cy;
    if (std::abs(rx * tx + ry * ty) > half_width) continue;
    const double d = rx * mx + ry * my;
    if (!(d >= 0)) continue;
    const size_t k = size_t(d / bin);
    if (k >= su.size()) {
      su.resize(k + 1, 0.0);
      sd.resize(k + 1, 0.0);
      p.count.resize(k + 1, 0);
    }
    su[k] += vx[i] * p.sx + vy[i] * p.sy;
    sd[k] += d;
    ++p.count[k];
  }
  if (su.empty()) return p;
  p.ok = true;
  for (size_t k = 0; k < su.size(); ++k) {
    p.u.push_back(p.count[k] > 0 ? su[k] / p.count[k] : nan);
    p.depth.push_back(p.count[k] > 0 ? sd[k] / p.count[k] : nan);
  }
  p.surface_velocity = p.u[0];
  if (!(p.u[0] > 0)) return p;
  size_t prev = 0;  // the last non-empty bin, flowing downhill
  for (size_t k = 1; k < p.u.size(); ++k) {
    if (p.count[k] == 0) continue;
    if (p.u[k] <= 0) {
      const double u0 = p.u[prev], u1 = p.u[k], d0 = p.depth[prev], d1 = p.depth[k];
      p.thickness = d0 + (d1 - d0) * u0 / (u0 - u1);
      return p;
    }
    prev = k;
  }
  return p;
}

FlowProfile flowProfile(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& vx,
                        const std::vector<double>& vy, const std::vector<double>& radius, double drum_radius,
                        double omega, double bin, double half_width) {
  const FreeSurface s = freeSurface(x, y, radius, drum_radius);
  if (!s.ok) {
    FlowProfile p;
    p.surface_velocity = p.thickness = std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  const double cx = 0.5 * (s.x_lo + s.x_hi);
  return flowProfileAbout(x, y, vx, vy, s.b, cx, s.a + s.b * cx, omega, bin, half_width);
}

}  // namespace dem
