// What the pair passes share: a pair's contact state from the particles (the minimum image, the
// branch-free image of the vectorised pass) and the write of a slot's outputs.
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/contact.hpp"
#include "dem/domain.hpp"
#include "dem/model.hpp"
#include "dem/particles.hpp"

namespace dem {

/// Slots per work item of the pair pass (one `omp simd` loop each).
constexpr index_t pair_chunk = 64;

#if defined(_OPENMP) || defined(DEM_OPENMP_SIMD)
#define DEM_SIMD _Pragma("omp simd")
#else
#define DEM_SIMD
#endif

/// Geometry and kinematics of the pair (i, j) as the laws see it, from the minimum-image
/// separation d = x_j - x_i. `ai`, `aj` are lever arms. Selects, no branches (it serves the
/// vectorised pair pass as well as the scalar one).
template <class P>
KOKKOS_FORCEINLINE_FUNCTION ContactState contactFromSeparation(const P& p, const Vec3 d, index_t i, index_t j,
                                                               real dt, real& ai, real& aj) {
  const real dist = norm(d);
  const real ri = p.radius(i), rj = p.radius(j);
  ContactState c;
  // Coincident centres: any direction is a valid normal; pick +x deterministically.
  const bool apart = dist > real(0);
  const Vec3 u = d / (apart ? dist : real(1));
  c.n = {apart ? u.x : real(1), apart ? u.y : real(0), apart ? u.z : real(0)};
  c.overlap = ri + rj - dist;
  ai = ri - real(0.5) * c.overlap;
  aj = rj - real(0.5) * c.overlap;
  const Vec3 vi = load3(p.v, i), vj = load3(p.v, j);
  const Vec3 wi = load3(p.w, i), wj = load3(p.w, j);
  const Vec3 vrel = (vi + cross(wi, ai * c.n)) - (vj + cross(wj, -aj * c.n));
  c.overlap_rate = dot(vi - vj, c.n);
  c.vt = tangential(vrel, c.n);
  c.R_star = ri * rj / (ri + rj);
  const real mi = p.mass(i), mj = p.mass(j);
  c.m_star = mi * mj / (mi + mj);
  c.dt = dt;
  return c;
}

/// contactFromSeparation() with the Domain's minimum image.
template <class P>
KOKKOS_FORCEINLINE_FUNCTION ContactState pairState(const P& p, const Domain& dom, index_t i, index_t j,
                                                   real dt, real& ai, real& aj) {
  const double xi[3] = {p.x(i, 0), p.x(i, 1), p.x(i, 2)};
  const double xj[3] = {p.x(j, 0), p.x(j, 1), p.x(j, 2)};
  return contactFromSeparation(p, dom.separation(xi, xj), i, j, dt, ai, aj);
}

/// The minimum image of Domain::separation without branches, for the vectorised pair pass: per
/// axis the period L and half-period hL, hL = inf on a non-periodic axis (no shift applies). One
/// shift is what the engine needs (positions are wrapped at every rebuild and move less than the
/// skin in between); a pair still farther than hL after it counts as a failure and the caller
/// evaluates it through Domain::separation.
struct PairImage {
  double L[3], hL[3];
  KOKKOS_FORCEINLINE_FUNCTION explicit PairImage(const Domain& dom) {
    for (int k = 0; k < 3; ++k) {
      L[k] = dom.periodic[k] ? dom.hi[k] - dom.lo[k] : 0.0;
      hL[k] = dom.periodic[k] ? 0.5 * (dom.hi[k] - dom.lo[k]) : __builtin_inf();
    }
  }
  KOKKOS_FORCEINLINE_FUNCTION Vec3 separation(const double a[3], const double b[3], FastStatus& st) const {
    double d[3];
    for (int k = 0; k < 3; ++k) {
      const double r = b[k] - a[k];
      const double r1 = r > hL[k] ? r - L[k] : (r < -hL[k] ? r + L[k] : r);
      st.require(!((r1 > hL[k]) | (r1 < -hL[k])));
      d[k] = r1;
    }
    return {real(d[0]), real(d[1]), real(d[2])};
  }
};

/// pairState() without branches (the vectorised pair pass): the one-shift PairImage.
template <class P>
KOKKOS_FORCEINLINE_FUNCTION ContactState pairStateFast(const P& p, const PairImage& img, index_t i, index_t j,
                                                       real dt, real& ai, real& aj, FastStatus& st) {
  const double xi[3] = {p.x(i, 0), p.x(i, 1), p.x(i, 2)};
  const double xj[3] = {p.x(j, 0), p.x(j, 1), p.x(j, 2)};
  return contactFromSeparation(p, img.separation(xi, xj, st), i, j, dt, ai, aj);
}

/// A slot's outputs: force on i, torques on i and j (lever arms ai, aj along n).
template <class FV>
KOKKOS_FORCEINLINE_FUNCTION void storeSlot(const FV& of, const FV& oti, const FV& otj, index_t s, Vec3 n,
                                           const ContactForce& cf, real ai, real aj) {
  const Vec3 nxFt = cross(n, cf.Ft);
  store3(of, s, cf.Ft - cf.Fn * n);
  store3(oti, s, ai * nxFt);
  store3(otj, s, aj * nxFt);
}

}  // namespace dem
