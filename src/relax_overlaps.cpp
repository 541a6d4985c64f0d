// Overlap diagnostics and push-apart relaxation; the method is described in relax_overlaps.hpp.
#include "relax_overlaps.hpp"

#include <algorithm>
#include <cmath>

namespace dem {
namespace {

/// Uniform cell grid over the particles (periodic axes: the domain, cells tile it exactly;
/// other axes: the particles' extent). CSR lists, particles in index order within a cell.
struct Grid {
  long n[3] = {1, 1, 1};
  double lo[3] = {0, 0, 0}, c[3] = {1, 1, 1}, L[3] = {0, 0, 0};
  bool per[3] = {false, false, false};
  std::vector<long> start, items, cell;

  long index(int k, double xk) const {
    long i = long(std::floor((xk - lo[k]) / c[k]));
    if (per[k]) {
      i %= n[k];
      if (i < 0) i += n[k];
    }
    return std::min(std::max(i, 0L), n[k] - 1);
  }

  void build(const std::vector<double>& x, std::size_t np, double size, const Domain& dom) {
    double ext_lo[3], ext_hi[3];
    for (int k = 0; k < 3; ++k) {
      ext_lo[k] = 1e300, ext_hi[k] = -1e300;
      per[k] = dom.periodic[k];
    }
    for (std::size_t i = 0; i < np; ++i)
      for (int k = 0; k < 3; ++k) ext_lo[k] = std::min(ext_lo[k], x[3 * i + k]), ext_hi[k] = std::max(ext_hi[k], x[3 * i + k]);
    // Enlarge the cells while there are far more cells than particles (a sparse box).
    for (;;) {
      double total = 1;
      for (int k = 0; k < 3; ++k) {
        if (per[k]) {
          lo[k] = dom.lo[k];
          L[k] = dom.hi[k] - dom.lo[k];
          n[k] = std::max(1L, long(std::floor(L[k] / size)));
          c[k] = L[k] / double(n[k]);
        } else {
          lo[k] = ext_lo[k];
          n[k] = std::max(1L, long(std::ceil((ext_hi[k] - ext_lo[k]) / size)));
          c[k] = size;
        }
        total *= double(n[k]);
      }
      if (total <= 4.0 * double(np) + 64) break;
      size *= 1.25;
    }
    const long nc = n[0] * n[1] * n[2];
    start.assign(std::size_t(nc + 1), 0);
    cell.resize(np);
    for (std::size_t i = 0; i < np; ++i) {
      const long ci = (index(0, x[3 * i]) * n[1] + index(1, x[3 * i + 1])) * n[2] + index(2, x[3 * i + 2]);
      cell[i] = ci;
      ++start[std::size_t(ci + 1)];
    }
    for (long q = 0; q < nc; ++q) start[std::size_t(q + 1)] += start[std::size_t(q)];
    items.resize(np);
    std::vector<long> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < np; ++i) items[std::size_t(fill[std::size_t(cell[i])]++)] = long(i);
  }

  /// Calls f(i, j, d[3]) for every pair i < j in neighbouring cells, d = minimum-image x_j - x_i.
  template <class F>
  void forPairs(const std::vector<double>& x, F&& f) const {
    const std::size_t np = cell.size();
    for (std::size_t i = 0; i < np; ++i) {
      const long ci = cell[i];
      const long c3[3] = {ci / (n[1] * n[2]), (ci / n[2]) % n[1], ci % n[2]};
      long nb[3][3];
      int cnt[3];
      for (int k = 0; k < 3; ++k) {  // distinct neighbour indices per axis
        cnt[k] = 0;
        for (long o = -1; o <= 1; ++o) {
          long q = c3[k] + o;
          if (per[k]) q = ((q % n[k]) + n[k]) % n[k];
          else if (q < 0 || q >= n[k]) continue;
          bool dup = false;
          for (int m = 0; m < cnt[k]; ++m) dup = dup || nb[k][m] == q;
          if (!dup) nb[k][cnt[k]++] = q;
        }
      }
      for (int a = 0; a < cnt[0]; ++a)
        for (int b = 0; b < cnt[1]; ++b)
          for (int e = 0; e < cnt[2]; ++e) {
            const long q = (nb[0][a] * n[1] + nb[1][b]) * n[2] + nb[2][e];
            for (long s = start[std::size_t(q)]; s < start[std::size_t(q + 1)]; ++s) {
              const std::size_t j = std::size_t(items[std::size_t(s)]);
              if (j <= i) continue;
              double d[3];
              for (int k = 0; k < 3; ++k) {
                d[k] = x[3 * j + k] - x[3 * i + k];
                if (per[k]) d[k] -= L[k] * std::nearbyint(d[k] / L[k]);
              }
              f(i, j, d);
            }
          }
    }
  }
};

double maxRadius(const std::vector<double>& radius) {
  double r = 0;
  for (double q : radius) r = std::max(r, q);
  return r;
}

/// Signed distance of centre x from wall w (positive inside), and the unit normal into the domain.
double wallDistance(const WallSet& walls, int w, const double* x, double nrm[3]) {
  if (w < walls.n_planes) {
    const PlaneWall& p = walls.planes[w];
    double s = 0;
    for (int k = 0; k < 3; ++k) nrm[k] = double(p.normal[k]), s += (x[k] - p.point[k]) * nrm[k];
    return s;
  }
  const double dx = x[0] - walls.drum.cx, dy = x[1] - walls.drum.cy, rho = std::sqrt(dx * dx + dy * dy);
  nrm[0] = rho > 0 ? -dx / rho : -1.0, nrm[1] = rho > 0 ? -dy / rho : 0.0, nrm[2] = 0;
  return walls.drum.radius - rho;
}

}  // namespace

PairOverlap largestPairOverlap(const std::vector<double>& x, const std::vector<double>& radius, const Domain& dom) {
  PairOverlap best;
  if (radius.size() < 2) return best;
  Grid g;
  g.build(x, radius.size(), 2 * maxRadius(radius) * (1 + 1e-9), dom);
  g.forPairs(x, [&](std::size_t i, std::size_t j, const double* d) {
    const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double ov = radius[i] + radius[j] - dist;
    if (ov <= 0) return;
    const double fr = ov / std::min(radius[i], radius[j]);
    if (fr > best.fraction) best = {ov, fr, long(i), long(j)};
  });
  return best;
}

RelaxResult relaxOverlaps(std::vector<double>& x, const std::vector<double>& radius, const Domain& dom,
                          const WallSet& walls, const RelaxSpec& spec) {
  RelaxResult res;
  const std::size_t np = radius.size();
  if (np == 0) {
    res.converged = true;
    return res;
  }
  const std::vector<double> x0 = x;
  double r_min = radius[0], r_max = 0;
  for (double r : radius) r_min = std::min(r_min, r), r_max = std::max(r_max, r);
  // Verlet list: pairs closer than r_i + r_j + 2 pad + skin at the build; rebuilt once a particle
  // has moved skin/2 since, so no pair that can reach push distance is ever missed.
  const double skin = 0.25 * (r_min + r_max) + 0.5 * spec.target * r_max;
  std::vector<double> disp(3 * np), vol(np), xref;
  for (std::size_t i = 0; i < np; ++i) vol[i] = radius[i] * radius[i] * radius[i];
  std::vector<std::size_t> pi, pj;
  // Positions stay wrapped into [lo, hi) along periodic axes, so one image shift suffices.
  const double L[3] = {dom.length(0), dom.length(1), dom.length(2)};
  auto shortest = [&](int k, double d) {
    if (dom.periodic[k]) {
      if (d > 0.5 * L[k]) d -= L[k];
      else if (d < -0.5 * L[k]) d += L[k];
    }
    return d;
  };
  for (std::size_t i = 0; i < np; ++i)
    for (int k = 0; k < 3; ++k) x[3 * i + k] = dom.wrap(k, x[3 * i + k]);
  auto minImage = [&](std::size_t i, std::size_t j, double* d) {
    for (int k = 0; k < 3; ++k) d[k] = shortest(k, x[3 * j + k] - x[3 * i + k]);
  };
  auto build = [&] {
    Grid g;
    g.build(x, np, (2 * r_max + 2 * spec.pad + 0.5 * spec.target * r_max + skin) * (1 + 1e-9), dom);
    pi.clear(), pj.clear();
    g.forPairs(x, [&](std::size_t i, std::size_t j, const double* d) {
      const double cut = radius[i] + radius[j] + 2 * spec.pad + 0.5 * spec.target * std::min(radius[i], radius[j]) + skin;
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cut * cut) pi.push_back(i), pj.push_back(j);
    });
    xref = x;
  };
  build();
  double nrm[3];
  // Active particles: moved in the last sweep or took part in a push. A pair of two inactive ones
  // was measured apart (>= push distance, or beyond the list) and has not moved since, so it is
  // skipped; so is the wall check of an inactive particle (it was inside, else projected = moved).
  std::vector<char> active(np, 1), next(np, 0);
  for (long it = 0;; ++it) {
    // Rebuild when some particle has moved more than skin/2 since the last build.
    double moved2 = 0;
    for (std::size_t i = 0; i < np && it > 0; ++i) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double d = shortest(k, x[3 * i + k] - xref[3 * i + k]);
        d2 += d * d;
      }
      moved2 = std::max(moved2, d2);
    }
    if (moved2 > 0.25 * skin * skin) build();
    // Measure (and, unless converged, push) on the current state.
    std::fill(disp.begin(), disp.end(), 0.0);
    double worst = 0;
    std::fill(next.begin(), next.end(), char(0));
    for (std::size_t q = 0; q < pi.size(); ++q) {
      const std::size_t i = pi[q], j = pj[q];
      if (!active[i] && !active[j]) continue;
      double d[3];
      minImage(i, j, d);
      const double push_to = radius[i] + radius[j] + 2 * spec.pad + 0.5 * spec.target * std::min(radius[i], radius[j]);
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (d2 >= push_to * push_to) continue;
      const double dist = std::sqrt(d2);
      worst = std::max(worst, (radius[i] + radius[j] + spec.pad - dist) / std::min(radius[i], radius[j]));
      const double u[3] = {dist > 0 ? d[0] / dist : 1.0, dist > 0 ? d[1] / dist : 0.0, dist > 0 ? d[2] / dist : 0.0};
      next[i] = next[j] = 1;
      const double delta = push_to - dist, wi = vol[j] / (vol[i] + vol[j]), wj = 1 - wi;
      for (int k = 0; k < 3; ++k) {
        disp[3 * i + k] -= delta * wi * u[k];
        disp[3 * j + k] += delta * wj * u[k];
      }
    }
    for (std::size_t i = 0; i < np; ++i)
      for (int w = 0; w < walls.count() && active[i]; ++w)
        worst = std::max(worst, (radius[i] + spec.wall_pad - wallDistance(walls, w, &x[3 * i], nrm)) / radius[i]);
    if (it == 0) res.initial_fraction = worst;
    res.final_fraction = worst;
    if (worst <= spec.target) {
      res.converged = true;
      break;
    }
    if (it >= spec.max_iterations) break;
    res.iterations = it + 1;
    for (std::size_t i = 0; i < np; ++i) {
      if (!next[i] && !active[i]) continue;  // no push and (inactive) known to be inside the walls
      double* xi = &x[3 * i];
      double* di = &disp[3 * i];
      const double before[3] = {xi[0], xi[1], xi[2]};
      const double m = kRelaxOmega * std::sqrt(di[0] * di[0] + di[1] * di[1] + di[2] * di[2]);
      const double cap = spec.step_cap * radius[i];
      const double scale = m > cap ? kRelaxOmega * cap / m : kRelaxOmega;
      for (int k = 0; k < 3; ++k) xi[k] += scale * di[k];
      for (int w = 0; w < walls.count(); ++w) {  // back inside every wall
        const double need = radius[i] + 1.5 * spec.wall_pad, s = wallDistance(walls, w, xi, nrm);
        if (s < need)
          for (int k = 0; k < 3; ++k) xi[k] += (need - s) * nrm[k];
      }
      for (int k = 0; k < 3; ++k) xi[k] = dom.wrap(k, xi[k]);
      if (xi[0] != before[0] || xi[1] != before[1] || xi[2] != before[2]) next[i] = 1;
    }
    active.swap(next);
  }
  for (std::size_t i = 0; i < np; ++i) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      double d = x[3 * i + k] - x0[3 * i + k];
      if (dom.periodic[k]) d -= dom.length(k) * std::nearbyint(d / dom.length(k));
      d2 += d * d;
    }
    res.largest_displacement = std::max(res.largest_displacement, std::sqrt(d2));
  }
  return res;
}

}  // namespace dem
