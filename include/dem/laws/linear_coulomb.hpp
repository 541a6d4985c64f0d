// Linear tangential spring truncated by Coulomb friction: the simple knob of the accuracy-cost
// study (the Cundall-Strack spring + slider of the dissertation's fig. 8, with Mindlin's initial
// stiffness). Units: forces [N], displacements [m], stiffness [N/m].
//   k_t = 8 G* a,  a = sqrt(R* alpha)  (Mindlin 1949 initial tangential stiffness; G* as in
//   PairMaterial),   Ft <- R(Ft) - k_t ds,   |Ft| <= mu Fn (gross sliding keeps the direction).
// R(Ft) rotates the stored force onto the current tangent plane, keeping its magnitude, and
// ds = vt dt is the tangential slip of i relative to j in this step. The force on i opposes i's slip.
// mu Fn <= 0 or alpha <= 0 gives Ft = 0 and clears the history.
//
// The helpers in dem::detail are shared with the Mindlin law (mindlin.hpp).
#pragma once
#include "dem/contact.hpp"

namespace dem {
namespace detail {

/// Stored tangential force rotated onto the plane normal to n, magnitude kept (the contact plane
/// turns with the pair). Zero if F is zero or parallel to n.
KOKKOS_FORCEINLINE_FUNCTION Vec3 rotateOntoPlane(Vec3 F, Vec3 n) {
  const real T2 = norm2(F);
  if (!(T2 > real(0))) return zero3();
  const Vec3 P = tangential(F, n);
  const real P2 = norm2(P);
  if (!(P2 > real(0))) return zero3();
  return P * math::sqrt(T2 / P2);
}

/// Unit vector along v, robust to over/underflow of |v|^2; zero for v = 0.
KOKKOS_FORCEINLINE_FUNCTION Vec3 safeUnit(Vec3 v) {
  real s = math::max(math::abs(v.x), math::max(math::abs(v.y), math::abs(v.z)));
  if (!(s > real(0)) || !math::isfinite(s)) return zero3();
  // A subnormal s has no finite reciprocal (v / s multiplies by 1/s): scale by 2^64 first (exact).
  constexpr real kUp = real(18446744073709551616.0);
  if (s < real(1) / kUp) {
    v = v * kUp;
    s = s * kUp;
  }
  const Vec3 w = v / s;
  return w / norm(w);
}

/// The range of |v|^2 in which |v| = sqrt(|v|^2) is exact to rounding; outside it safeNorm()
/// rescales and normFast() declines (one pair of constants, so that the two agree on the border).
constexpr real kNorm2Lo = sizeof(real) == 8 ? real(1e-280) : real(1e-34);
constexpr real kNorm2Hi = sizeof(real) == 8 ? real(1e280) : real(1e34);

/// |v| without overflow or underflow of |v|^2 (the scaled path only runs for extreme values).
KOKKOS_FORCEINLINE_FUNCTION real safeNorm(Vec3 v) {
  const real n2 = norm2(v);
  if (n2 > kNorm2Lo && n2 < kNorm2Hi) return math::sqrt(n2);
  const real s = math::max(math::abs(v.x), math::max(math::abs(v.y), math::abs(v.z)));
  if (!(s > real(0)) || !math::isfinite(s)) return s;
  constexpr real kUp = real(18446744073709551616.0);  // 2^64: a subnormal s has no finite 1/s
  if (s < real(1) / kUp) return (s * kUp) * norm((v * kUp) / (s * kUp)) / kUp;
  return s * norm(v / s);
}

/// Coulomb truncation |F| <= muN keeping F's direction. If |F| overflowed (absurd slip
/// increments) the contact slides: F = -muN ds/|ds|.
KOKKOS_FORCEINLINE_FUNCTION Vec3 coulombCap(Vec3 F, real muN, Vec3 ds) {
  const real T = safeNorm(F);
  if (T <= muN) return F;
  if (math::isfinite(T)) return (F / T) * muN;  // (muN/T alone may underflow)
  return -muN * safeUnit(ds);
}

// Branch-free forms of the helpers above for the vectorised pair pass (forceFast of the laws):
// the same arithmetic, in the same order, with selects instead of branches. They clear `ok` where
// the reference takes its rescaled path for extreme magnitudes (|v|^2 outside [kNorm2Lo, kNorm2Hi]);
// the caller then re-evaluates with the reference law. Conditions are combined with & and |
// (not && and ||), so that they stay plain masks for the vectoriser.

/// rotateOntoPlane() without branches.
KOKKOS_FORCEINLINE_FUNCTION Vec3 rotateOntoPlaneFast(Vec3 F, Vec3 n) {
  const real T2 = norm2(F);
  const Vec3 P = tangential(F, n);
  const real P2 = norm2(P);
  const bool turn = (T2 > real(0)) & (P2 > real(0));
  const Vec3 R = P * math::sqrt(T2 / (turn ? P2 : real(1)));
  return {turn ? R.x : real(0), turn ? R.y : real(0), turn ? R.z : real(0)};
}

/// |v| = safeNorm(v) where |v|^2 is representable (or v = 0); otherwise counts a failure.
KOKKOS_FORCEINLINE_FUNCTION real normFast(Vec3 v, FastStatus& st) {
  const real n2 = norm2(v);
  const bool zero = (v.x == real(0)) & (v.y == real(0)) & (v.z == real(0));
  st.require(((n2 > kNorm2Lo) & (n2 < kNorm2Hi)) | zero);
  return math::sqrt(n2);
}

/// coulombCap() without branches (fails where the reference needs its overflow path).
KOKKOS_FORCEINLINE_FUNCTION Vec3 coulombCapFast(Vec3 F, real muN, FastStatus& st) {
  const real T = normFast(F, st);
  const bool cap = T > muN;
  const Vec3 C = (F / (cap ? T : real(1))) * muN;
  return {cap ? C.x : F.x, cap ? C.y : F.y, cap ? C.z : F.z};
}

/// Mindlin's initial tangential stiffness k_t0 = 8 G* sqrt(R* alpha) [N/m].
KOKKOS_FORCEINLINE_FUNCTION real mindlinStiffness(real G_star, real R_star, real alpha) {
  return real(8) * G_star * math::sqrt(math::max(R_star * alpha, real(0)));
}

}  // namespace detail

struct LinearCoulombTangential {
  static constexpr const char* name = "linear_coulomb";

  struct History {
    Vec3 Ft;  ///< tangential force on i [N]
    KOKKOS_FORCEINLINE_FUNCTION void flip() { Ft = -Ft; }
  };

  /// Tangential force on i [N]; Fn is the current normal force (only Fn > 0 carries friction).
  KOKKOS_FORCEINLINE_FUNCTION Vec3 force(const PairMaterial& m, const ContactState& c, real Fn,
                                    History& h) const {
    const real muN = m.mu * Fn;
    if (!(muN > real(0)) || !(c.overlap > real(0))) {
      h.Ft = zero3();
      return zero3();
    }
    const real kt = detail::mindlinStiffness(m.G_star, c.R_star, c.overlap);
    const Vec3 ds = tangential(c.vt, c.n) * c.dt;
    h.Ft = detail::coulombCap(detail::rotateOntoPlane(h.Ft, c.n) - kt * ds, muN, ds);
    return h.Ft;
  }
  /// force() without branches (see Model::evaluateFast); fails on overflowing forces.
  KOKKOS_FORCEINLINE_FUNCTION Vec3 forceFast(const PairMaterial& m, const ContactState& c, real Fn, History& h,
                                             FastStatus& st) const {
    const real muN = m.mu * Fn;
    const bool active = (muN > real(0)) & (c.overlap > real(0));
    const real kt = detail::mindlinStiffness(m.G_star, c.R_star, c.overlap);
    const Vec3 ds = tangential(c.vt, c.n) * c.dt;
    FastStatus local;
    const Vec3 F = detail::coulombCapFast(detail::rotateOntoPlaneFast(h.Ft, c.n) - kt * ds, muN, local);
    st.failed += active ? local.failed : real(0);
    h.Ft = {active ? F.x : real(0), active ? F.y : real(0), active ? F.z : real(0)};
    return h.Ft;
  }
};

}  // namespace dem
