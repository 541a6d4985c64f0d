// Velocity-Verlet (Stormer) integration of translation and rotation (eq. 4.1-4.2), split as
// kick-drift before the force evaluation and kick after it. Spheres: the inertia tensor is
// isotropic, so dw/dt = T / I.
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/bodies.hpp"
#include "dem/particles.hpp"

namespace dem {

template <class Exec>
void kickDrift(const Particles<typename Exec::memory_space>& p, real dt) {
  const auto pt = p;
  const real h = real(0.5) * dt;
  Kokkos::parallel_for(
      "dem::Integrate::kickDrift", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        const real im = real(1) / pt.mass(i), iI = real(1) / pt.inertia(i);
        for (int k = 0; k < 3; ++k) {
          pt.v(i, k) += h * pt.f(i, k) * im;
          pt.w(i, k) += h * pt.t(i, k) * iI;
          pt.x(i, k) += double(dt) * double(pt.v(i, k));
        }
      });
}

template <class Exec>
void kick(const Particles<typename Exec::memory_space>& p, real dt) {
  const auto pt = p;
  const real h = real(0.5) * dt;
  Kokkos::parallel_for(
      "dem::Integrate::kick", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        const real im = real(1) / pt.mass(i), iI = real(1) / pt.inertia(i);
        for (int k = 0; k < 3; ++k) {
          pt.v(i, k) += h * pt.f(i, k) * im;
          pt.w(i, k) += h * pt.t(i, k) * iI;
        }
      });
}

/// kickDrift (drift = true) or kick (drift = false) for a state with rigid bodies (BodyMotion):
/// free particles as kickDrift / kick; a body's particles take the body's velocity (0 for the
/// fixed body, lid_v for the lid) and no spin, and drift with it. Scenes without bodies use
/// kickDrift and kick and pay nothing for this branch.
template <class Exec>
void kickBodies(const Particles<typename Exec::memory_space>& p, real dt, const BodyMotion& bodies, bool drift) {
  const auto pt = p;
  const real h = real(0.5) * dt;
  const BodyMotion b = bodies;
  Kokkos::parallel_for(
      "dem::Integrate::kickBodies", Kokkos::RangePolicy<Exec>(0, p.n), KOKKOS_LAMBDA(const index_t i) {
        const int role = b.roleOf(pt.species(i));
        if (role == kFree) {
          const real im = real(1) / pt.mass(i), iI = real(1) / pt.inertia(i);
          for (int k = 0; k < 3; ++k) {
            pt.v(i, k) += h * pt.f(i, k) * im;
            pt.w(i, k) += h * pt.t(i, k) * iI;
          }
        } else {
          for (int k = 0; k < 3; ++k) {
            pt.v(i, k) = role == kLidBody ? b.lid_v[k] : real(0);
            pt.w(i, k) = real(0);
          }
        }
        if (drift)
          for (int k = 0; k < 3; ++k) pt.x(i, k) += double(dt) * double(pt.v(i, k));
      });
}

}  // namespace dem
