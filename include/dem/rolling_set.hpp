// The engine's rolling resistance: the rolling law a scene names (model.rolling, one of
// RollingLaws in include/dem/laws/registry.hpp), as a runtime choice like the cohesive effects
// (include/dem/cohesion_set.hpp): one type serves every (normal, tangential) model, and a scene
// with model.rolling = "none" runs no rolling code and stores no rolling history.
//
// What the engine gives the law (include/dem/laws/rolling.hpp, RollingState): the contact normal,
// w_i - w_j (a wall: w_i less the drum's rotation), the rolling radius, the normal law's force Fn
// (the one friction sees; cohesive forces do not load the rolling contact), the elastic normal
// stiffness dFn/dalpha = 2 E* sqrt(R* alpha) of the Hertz contact at the current overlap (EPSD's
// k_r; the same for the plastic laws, whose unloading stiffness is not the rolling spring's
// concern), the rolling inertia of Ai et al. (2011) and dt. The torque M acts on i, -M on j.
#pragma once
#include <string>

#include "dem/laws/registry.hpp"

namespace dem {

struct RollingSet {
  using History = typename EpsdRolling::History;  ///< the only rolling law that keeps one
  enum Kind : int { None = 0, Constant = 1, Epsd = 2 };

  int kind = None;
  ConstantTorqueRolling constant;
  EpsdRolling epsd;

  KOKKOS_FORCEINLINE_FUNCTION bool any() const { return kind != None; }
  KOKKOS_FORCEINLINE_FUNCTION bool keepsHistory() const { return kind == Epsd; }

  /// Rolling resistance torque on i [N m]; updates h (EPSD's spring torque).
  KOKKOS_FORCEINLINE_FUNCTION Vec3 torque(int si, int sj, const RollingState& s, History& h) const {
    if (kind == Epsd) return epsd.torque(si, sj, s, h);
    NoHistory none;
    return constant.torque(si, sj, s, none);
  }

  /// The rolling law's name ("none", "constant_torque", "epsd").
  std::string name() const {
    return kind == Epsd ? EpsdRolling::name : kind == Constant ? ConstantTorqueRolling::name : NoRolling::name;
  }
};

/// The rolling state of a contact from its geometry and the two bodies (j absent: a wall, with
/// angular velocity w_wall).
KOKKOS_FORCEINLINE_FUNCTION RollingState rollingState(const ContactState& c, real Fn, real E_star, Vec3 w_rel,
                                                      real Ri, real Rj, real Ji, real Jj) {
  RollingState s;
  s.n = c.n;
  s.w_rel = w_rel;
  s.R_star = detail::rollingRadius(Ri, Rj);
  s.Fn = Fn;
  s.kn = c.overlap > real(0) ? real(2) * E_star * math::sqrt(c.R_star * c.overlap) : real(0);
  s.I_r = detail::rollingInertia(Ji, Jj);
  s.dt = c.dt;
  return s;
}

}  // namespace dem
