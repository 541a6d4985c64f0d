// Runtime guards: cheap reductions that find the first particle whose state is non-finite or
// that has left its walls, and the first contact slot whose overlap exceeds a fraction of the
// smaller radius. They return an index (or -1); the host then reads that one particle or pair
// and writes a message that says what happened, where, and what to change. No physics here.
#pragma once
#include <Kokkos_Core.hpp>

#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dem {

/// The per-particle guard's test apart from the walls: every component of x, v, w, f and t is
/// finite and, on a non-periodic axis, x lies inside the domain. 0 * q is 0 for every finite q
/// and NaN for an infinite or NaN one, so one sum of such products tests all fifteen components
/// without a branch (no overflow: each term is 0).
KOKKOS_FORCEINLINE_FUNCTION bool finiteAndInBox(const double x[3], const Vec3 v, const Vec3 w, const Vec3 f,
                                                const Vec3 t, const Domain& dom) {
  double z = 0;
  bool in_box = true;
  const real vk[3] = {v.x, v.y, v.z}, wk[3] = {w.x, w.y, w.z}, fk[3] = {f.x, f.y, f.z}, tk[3] = {t.x, t.y, t.z};
  for (int k = 0; k < 3; ++k) {
    z += 0.0 * x[k] + 0.0 * double(vk[k]) + 0.0 * double(wk[k]) + 0.0 * double(fk[k]) + 0.0 * double(tk[k]);
    in_box = in_box & (dom.periodic[k] | ((x[k] >= dom.lo[k]) & (x[k] <= dom.hi[k])));
  }
  return (z == 0.0) & in_box;
}

/// The wall part of the per-particle guard: a particle of radius r whose overlap with a wall is
/// more than (1 + escape_fraction) r has its centre beyond the wall by escape_fraction r.
KOKKOS_FORCEINLINE_FUNCTION bool notThroughWall(real overlap, real r, real escape_fraction) {
  return overlap <= (real(1) + escape_fraction) * r;
}

/// The per-particle guard of particle i: finite, inside the box, not through a wall.
template <class P>
KOKKOS_FORCEINLINE_FUNCTION bool particleOk(const P& pt, index_t i, const Domain& dom, const WallSet& walls,
                                            real escape_fraction) {
  const double xi[3] = {pt.x(i, 0), pt.x(i, 1), pt.x(i, 2)};
  bool ok = finiteAndInBox(xi, load3(pt.v, i), load3(pt.w, i), load3(pt.f, i), load3(pt.t, i), dom);
  const int nw = walls.count();
  if (ok && nw > 0) {
    const real r = pt.radius(i);
    for (int w = 0; w < nw; ++w) ok = ok && notThroughWall(walls.contact(w, xi, r).overlap, r, escape_fraction);
  }
  return ok;
}

/// First particle (lowest index) with a non-finite x, v, w, f or t, or outside the domain on a
/// non-periodic axis, or beyond `escape_fraction` of its radius through a wall; -1 if none.
/// The same test runs fused into the force gather on ordinary steps (kernels/forces.hpp,
/// GatherTail) and into the bodies' second kick (kernels/integrate.hpp kickBodies); this pass
/// serves the separate passes and the tests.
template <class Exec>
index_t firstBadParticle(const Particles<typename Exec::memory_space>& p, const Domain& dom, const WallSet& walls,
                         real escape_fraction) {
  const auto pt = p;
  const index_t n = p.n;
  index_t bad = n;
  Kokkos::parallel_reduce(
      "dem::Guards::particles", Kokkos::RangePolicy<Exec>(0, n),
      KOKKOS_LAMBDA(const index_t i, index_t& m) {
        if (!particleOk(pt, i, dom, walls, escape_fraction) && i < m) m = i;
      },
      Kokkos::Min<index_t>(bad));
  return bad < n ? bad : -1;
}

/// First contact slot whose overlap exceeds `fraction` x min(r_i, r_j); -1 if none.
template <class Exec>
index_t firstDeepContact(const Particles<typename Exec::memory_space>& p,
                         const ContactList<typename Exec::memory_space>& cl, const Domain& dom, real fraction) {
  const auto pt = p;
  const auto first = cl.first, second = cl.second;
  const index_t ns = cl.n_slots;
  index_t bad = ns;
  Kokkos::parallel_reduce(
      "dem::Guards::overlaps", Kokkos::RangePolicy<Exec>(0, ns),
      KOKKOS_LAMBDA(const index_t s, index_t& m) {
        const index_t i = first(s), j = second(s);
        const double xi[3] = {pt.x(i, 0), pt.x(i, 1), pt.x(i, 2)};
        const double xj[3] = {pt.x(j, 0), pt.x(j, 1), pt.x(j, 2)};
        const real ri = pt.radius(i), rj = pt.radius(j);
        const real ov = ri + rj - norm(dom.separation(xi, xj));
        if (ov > fraction * math::min(ri, rj) && s < m) m = s;
      },
      Kokkos::Min<index_t>(bad));
  return bad < ns ? bad : -1;
}

/// Slots whose particles actually overlap (the contacts among the listed pairs), among the slots
/// [0, end) (end < 0: all).
template <class Exec>
index_t countContacts(const Particles<typename Exec::memory_space>& p,
                      const ContactList<typename Exec::memory_space>& cl, const Domain& dom, index_t end = -1) {
  const auto pt = p;
  const auto first = cl.first, second = cl.second;
  index_t cnt = 0;
  Kokkos::parallel_reduce(
      "dem::Diagnostics::countContacts", Kokkos::RangePolicy<Exec>(0, end < 0 ? cl.n_slots : end),
      KOKKOS_LAMBDA(const index_t s, index_t& acc) {
        const index_t i = first(s), j = second(s);
        const double xi[3] = {pt.x(i, 0), pt.x(i, 1), pt.x(i, 2)};
        const double xj[3] = {pt.x(j, 0), pt.x(j, 1), pt.x(j, 2)};
        if (norm2(dom.separation(xi, xj)) < math::sq(pt.radius(i) + pt.radius(j))) ++acc;
      },
      cnt);
  return cnt;
}

/// Number of listed pairs the model acts on: a non-zero pair force in the last force pass (`f`,
/// SlotForces::f, the force on the slot's first particle). Unlike countContacts, an adhesive neck
/// or a liquid bridge at a gap counts, and a contact unloaded to zero force at a positive overlap
/// (plastic memory) does not.
template <class Exec, class ForceView>
index_t countActingSlots(const ForceView& f, index_t n_slots) {
  index_t cnt = 0;
  Kokkos::parallel_reduce(
      "dem::Diagnostics::countActingSlots", Kokkos::RangePolicy<Exec>(0, n_slots),
      KOKKOS_LAMBDA(const index_t s, index_t& acc) {
        if (f(s, 0) != real(0) || f(s, 1) != real(0) || f(s, 2) != real(0)) ++acc;
      },
      cnt);
  return cnt;
}

}  // namespace dem
