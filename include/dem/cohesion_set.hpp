// The engine's cohesion: every cohesive effect of the model space (include/dem/laws/registry.hpp)
// with a runtime mask of the ones a scene names. The normal and tangential laws are composed at
// compile time (Model<Normal, Tangential>: their histories and branch-free forms shape the pair
// pass); the cohesive effects are additive forces that friction never sees, so they need no
// compile-time product: one CohesionSet type serves every dry model, and any subset of effects
// runs with any normal and tangential law.
//
// Cost: a scene that names no effect (mask 0) runs no cohesion code at all (the kernels test the
// mask once per launch), and allocates no cohesion history. A named effect costs its law per
// listed slot; an unnamed one costs nothing beyond one predictable branch per slot in a scene
// that names another. Parts are summed in the registry's order, so results are bitwise the same
// on every backend and thread count.
#pragma once
#include <string>

#include "dem/laws/registry.hpp"

namespace dem {

struct CohesionSet {
  using Parts = CohesionLaws;
  using History = typename Parts::History;  ///< joined histories of the parts that keep one

  Parts parts;
  unsigned mask = 0;  ///< bit k: the k-th effect of CohesionLaws is on

  /// Bit of effect L (a law of CohesionLaws).
  template <class L>
  static constexpr unsigned bit() {
    constexpr int k = Parts::template indexOf<L>();
    static_assert(k >= 0, "not a cohesive effect of the registry (CohesionLaws in include/dem/laws/registry.hpp)");
    return 1u << k;
  }
  template <class L> bool has() const { return (mask & bit<L>()) != 0; }
  /// Switch effect L on with these parameters.
  template <class L>
  void enable(const L& law) {
    parts.template get<L>() = law;
    mask |= bit<L>();
  }

  KOKKOS_FORCEINLINE_FUNCTION bool any() const { return mask != 0; }
  /// True when a named effect keeps a per-contact history (the engine then stores one).
  KOKKOS_FORCEINLINE_FUNCTION bool keepsHistory() const { return (mask & Parts::history_bits) != 0; }

  /// Sum of the named effects' forces on i for this pair; updates their part of `h`.
  KOKKOS_FORCEINLINE_FUNCTION ContactForce force(const PairInfo& p, const ContactState& c, History& h) const {
    return parts.forceMasked(mask, p, c, h);
  }
  /// Largest surface gap at which a named effect acts for this pair (0: none).
  KOKKOS_FORCEINLINE_FUNCTION real range(const PairInfo& p) const { return parts.rangeMasked(mask, p); }

  /// "capillary+lubrication" (empty for none), in the registry's order.
  std::string names() const { return Parts::namesMasked(mask); }

  /// The registry lists the capillary bridge first, so its history is the joined history's first
  /// part (none in a dry-only build).
  static constexpr bool kHasCapillary = Parts::template indexOf<CapillaryBridge>() == 0;
  static_assert(kHasCapillary || Parts::template indexOf<CapillaryBridge>() < 0,
                "CohesionSet: the capillary bridge must come first in CohesionLaws (its history is reached as first())");
  /// Whether the capillary effect is on with conserved liquid (kernels/liquid.hpp runs). (The
  /// member templates below only make their bodies dependent, so a dry-only build compiles them.)
  template <class S = CohesionSet>
  KOKKOS_FORCEINLINE_FUNCTION bool conservesLiquid() const {
    if constexpr (S::kHasCapillary) return (mask & 1u) != 0 && static_cast<const S*>(this)->parts.head.conserved();
    else return false;
  }
  /// The capillary law (a default one when the registry has none).
  template <class S = CohesionSet>
  CapillaryBridge capillary() const {
    if constexpr (S::kHasCapillary) return static_cast<const S*>(this)->parts.head;
    else return CapillaryBridge{};
  }
  /// The history a slot keeps once out of every named effect's range: the default one, except
  /// that a bridge holding conserved liquid ruptures (its volume is returned by the liquid pass).
  template <class HH = History>
  KOKKOS_FORCEINLINE_FUNCTION HH released(HH h) const {
    HH out{};
    if constexpr (kHasCapillary) {
      if (conservesLiquid() && h.first().formed == real(1)) {
        out.first().formed = CapillaryBridge::kRuptured;
        out.first().volume = h.first().volume;
      }
    }
    return out;
  }
};

/// f(law) for every effect of a list (host side: building a set from a scene).
template <class F>
void applyToEffects(CohesionList<>&, F&&) {}
template <class H, class... R, class F>
void applyToEffects(CohesionList<H, R...>& l, F&& f) {
  f(l.head);
  applyToEffects(l.rest, f);
}

/// The set of a compile-time model's cohesion parts (Model<N, T, C...>::cohesion), all on.
template <class... C>
CohesionSet cohesionSetOf(const CohesionList<C...>& parts) {
  CohesionSet s;
  (s.enable(parts.template get<C>()), ...);
  return s;
}

}  // namespace dem
