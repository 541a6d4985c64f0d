// F(S) tables of the Laplace-Young bridge and the CapillaryBridge law builder.
#include "cohesion/bridge_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dem {
namespace cohesion {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Shape-preserving node slopes on a uniform grid (per unit index): harmonic mean of the adjacent
// secants inside (zero at local extrema), the three-point PCHIP formula at the ends.
std::vector<double> monotoneSlopes(const std::vector<double>& f) {
  const size_t n = f.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  if (n == 2) { d[0] = d[1] = f[1] - f[0]; return d; }
  for (size_t k = 1; k + 1 < n; ++k) {
    const double a = f[k] - f[k - 1], b = f[k + 1] - f[k];
    d[k] = (a * b > 0) ? 2 * a * b / (a + b) : 0.0;
  }
  auto end = [](double d0, double d1) {
    double s = 0.5 * (3 * d0 - d1);
    if (s * d0 <= 0) s = 0;
    else if (d0 * d1 <= 0 && std::fabs(s) > std::fabs(3 * d0)) s = 3 * d0;
    return s;
  };
  d[0] = end(f[1] - f[0], f[2] - f[1]);
  d[n - 1] = -end(f[n - 2] - f[n - 1], f[n - 3] - f[n - 2]);  // mirrored
  return d;
}
}  // namespace

double tableGap(double S_c, double eps, double q) {
  const double t = eps * (std::pow(1 + 1 / eps, q) - 1);
  return S_c * (1 - (1 - t) * (1 - t));
}

BridgeTable buildBridgeTable(const BridgeParams& p, int n, double eps) {
  if (n < 2 || !(eps > 0)) throw std::invalid_argument("buildBridgeTable: need n >= 2, eps > 0");
  BridgeTable t;
  t.eps = eps;
  LaplaceYoungSolver solver(p);
  t.S_c = solver.ruptureDistance();
  if (!(t.S_c > 0)) { t.S_c = 0; t.shots = solver.shots(); return t; }
  t.S.resize(n);
  t.F.resize(n);
  for (int k = 0; k < n; ++k) {
    const BridgeSolution s = k == n - 1 ? solver.atRupture() : solver.solve(tableGap(t.S_c, eps, double(k) / (n - 1)));
    if (!s.ok) throw std::runtime_error("buildBridgeTable: Laplace-Young solve failed at a node");
    t.S[k] = s.S;
    t.F[k] = s.F;
  }
  t.slope = monotoneSlopes(t.F);
  t.shots = solver.shots();
  return t;
}

double evalBridgeTable(const BridgeTable& t, double S) {
  const int n = static_cast<int>(t.F.size());
  if (n == 0 || !(t.S_c > 0)) return 0.0;
  const double sigma = std::min(std::max(S / t.S_c, 0.0), 1.0);
  const double tt = 1 - std::sqrt(1 - sigma);
  const double q = std::log(1 + tt / t.eps) / std::log(1 + 1 / t.eps);
  std::vector<real> f(t.F.begin(), t.F.end()), d(t.slope.begin(), t.slope.end());
  return hermiteLookup(f.data(), d.data(), n, real(q * (n - 1)));
}

CapillaryBridge buildCapillaryBridge(const CapillaryParams& p, long* shots) {
  const int ns = static_cast<int>(p.radius.size());
  if (ns == 0 || p.theta.size() != p.radius.size() || p.wet.size() != p.radius.size())
    throw std::invalid_argument("buildCapillaryBridge: radius, theta, wet must have one entry per species");
  if (p.n_nodes < 2) throw std::invalid_argument("buildCapillaryBridge: n_nodes >= 2");
  CapillaryBridge law;
  law.n_species = ns;
  law.n_nodes = p.n_nodes;
  const int nb = ns + 1, cols = CapillaryBridge::kHeader + 2 * p.n_nodes;
  law.table = decltype(law.table)("dem::CapillaryBridge::table", nb * nb, cols);
  auto host = Kokkos::create_mirror_view(law.table);
  Kokkos::deep_copy(host, real(0));
  const double thmax = 89.0 * kPi / 180;
  auto pairAngle = [&](double a, double b) {
    const double th = p.angle_rule == PairAngleRule::Max ? std::max(a, b) : 0.5 * (a + b);
    return std::min(std::max(th, 0.0), thmax);
  };
  const int nl = p.volume_levels;
  if (nl == 1 || nl < 0) throw std::invalid_argument("buildCapillaryBridge: volume_levels is 0 or >= 2");
  if (nl > 0 && !(p.min_bridge_fraction > 0 && p.min_bridge_fraction < 1))
    throw std::invalid_argument("buildCapillaryBridge: min_bridge_fraction in (0, 1)");
  const int lcols = 1 + 2 * p.n_nodes;
  if (nl > 0) {
    law.n_levels = nl;
    law.volume_fraction = real(p.volume_fraction);
    law.phi_min = real(p.min_bridge_fraction);
    law.inv_log_phi_min = real(1 / std::log(p.min_bridge_fraction));
    law.levels = decltype(law.levels)("dem::CapillaryBridge::levels", nb * nb * nl, lcols);
  }
  auto lhost = Kokkos::create_mirror_view(law.levels);
  Kokkos::deep_copy(lhost, real(0));
  long total = 0;
  for (int a = 0; a < ns; ++a) {
    for (int b = a; b <= ns; ++b) {
      const bool wall = b == ns;
      if (!p.wet[a] || (wall ? !p.wall_wet : !p.wet[b])) continue;
      BridgeParams bp;
      bp.R1 = p.radius[a];
      bp.R2 = wall ? 0.0 : p.radius[b];
      const double Rmax = wall ? bp.R1 : std::max(bp.R1, bp.R2);
      bp.V = p.volume_fraction * 4.0 / 3.0 * kPi * Rmax * Rmax * Rmax;
      bp.theta = pairAngle(p.theta[a], wall ? p.wall_theta : p.theta[b]);
      bp.gamma = p.gamma;
      const BridgeTable t = buildBridgeTable(bp, p.n_nodes, p.eps);
      total += t.shots;
      if (!(t.S_c > 0)) continue;  // no bridge found: the pair stays dry
      const double ell = wall ? bp.R1 : bp.R1 * bp.R2 / (bp.R1 + bp.R2);
      for (int r : {a * nb + b, b * nb + a}) {
        host(r, 0) = real(t.S_c / ell);
        host(r, 1) = real(t.eps);
        host(r, 2) = real(1 / std::log(1 + 1 / t.eps));
        for (int k = 0; k < p.n_nodes; ++k) {
          host(r, CapillaryBridge::kHeader + k) = real(t.F[k] / ell);
          host(r, CapillaryBridge::kHeader + p.n_nodes + k) = real(t.slope[k] / ell);
        }
      }
      for (int lv = 0; lv < nl; ++lv) {  // conserved liquid: the same pair at smaller volumes
        BridgeTable tl;
        if (lv == nl - 1) {
          tl = t;  // phi = 1: the fixed-volume table itself
        } else {
          BridgeParams bl = bp;
          bl.V = bp.V * std::pow(p.min_bridge_fraction, 1.0 - double(lv) / (nl - 1));
          tl = buildBridgeTable(bl, p.n_nodes, p.eps);
          total += tl.shots;
          if (!(tl.S_c > 0))
            throw std::runtime_error("buildCapillaryBridge: no Laplace-Young bridge at " + std::to_string(bl.V) +
                                     " m^3 (raise capillary.min_bridge_fraction)");
        }
        for (int r : {a * nb + b, b * nb + a}) {
          const int row = r * nl + lv;
          lhost(row, 0) = real(tl.S_c / ell);
          for (int k = 0; k < p.n_nodes; ++k) {
            lhost(row, 1 + k) = real(tl.F[k] / ell);
            lhost(row, 1 + p.n_nodes + k) = real(tl.slope[k] / ell);
          }
        }
      }
    }
  }
  Kokkos::deep_copy(law.table, host);
  Kokkos::deep_copy(law.levels, lhost);
  if (shots) *shots = total;
  return law;
}

}  // namespace cohesion
}  // namespace dem
