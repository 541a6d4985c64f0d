// The contract a contact law meets, stated once and checked at compile time for every law of the
// registry (include/dem/laws/registry.hpp): a law that breaks it fails to compile with one of the
// sentences below instead of a template backtrace from deep inside a kernel.
//
// Every law
//   * is a value type kernels capture by value: trivially copyable for the normal and tangential
//     laws (they are copied into the vectorised pair pass), copyable for a cohesive effect (its
//     tables are Views);
//   * has `static constexpr const char* name`: its scene key (model.normal = "<name>", ...),
//     the only place the name is spelled;
//   * has a trivially copyable `History` made of reals (an empty struct, e.g. NoHistory, when it
//     keeps none) with `void flip()`: the same history seen from the partner (negate what is "on i").
// A normal law has
//     real force(const PairMaterial&, const ContactState&, History&) const            or the
//     real force(int si, int sj, const PairMaterial&, const ContactState&, History&) const
//   per-species-pair form: the normal force on i along -n (repulsive > 0); optionally
//     real range(int si, int sj, real Ri, real Rj) const    (it acts beyond contact, e.g. JKR)
//     real forceFast(const PairMaterial&, const ContactState&, History&, FastStatus&) const
//   (the branch-free form: the same result with selects; it may give up by counting a failure),
//   and the traits `static constexpr bool plastic` (needs yield_stress), `adhesive` (surface_energy).
// A tangential law has
//     Vec3 force(const PairMaterial&, const ContactState&, real Fn, History&) const    or the
//     per-species-pair form with (int si, int sj, ...) first; optionally forceFast(..., FastStatus&)
//   and `requires_normal` / `requires_why` when it admits one normal law only.
//   A normal law without range() and every tangential law it admits, out of contact (overlap
//   <= 0) from History{}, give no force and leave History{} (Model::rest_out_of_contact: the
//   gather skips such walls; tests/test_wall_skip.cpp checks it).
// A cohesive effect has
//     ContactForce force(int si, int sj, real Ri, real Rj, const ContactState&, History&) const
//     real range(int si, int sj, real Ri, real Rj) const    (largest gap at which it acts; 0: none)
//   (Rj = 0 and sj = n_species: a wall) and optionally `excludes_normal` / `excludes_why`.
//   Out of contact at a gap beyond range() of a pair, force() gives zero and leaves History{}
//   (whatever the history was: a bridge ruptures), and with range() = 0 at a wall it never acts
//   there: the pair pass skips such slots and the gather such walls without calling the law
//   (kernels/effects.hpp). Not checkable at compile time; tests/test_model_space.cpp checks it.
//   One exception, opt-in: a capillary bridge holding conserved liquid ruptures into
//   CapillaryBridge::kRuptured with its volume kept, for the liquid pass to return it
//   (CohesionSet::released, kernels/liquid.hpp; tests/test_liquid.cpp).
#pragma once
#include <type_traits>
#include <utility>

#include "dem/model.hpp"

namespace dem {
namespace contract {

template <class L, class = void> struct HasName : std::false_type {};
template <class L>
struct HasName<L, std::enable_if_t<std::is_convertible_v<decltype(L::name), const char*>>> : std::true_type {};

template <class L, class = void> struct HasHistory : std::false_type {};
template <class L>
struct HasHistory<L, std::void_t<typename L::History, decltype(std::declval<typename L::History&>().flip())>>
    : std::true_type {};

template <class L, class = void> struct NormalForce : std::false_type {};
template <class L>
struct NormalForce<L, std::enable_if_t<std::is_convertible_v<
                          decltype(std::declval<const L&>().force(std::declval<const PairMaterial&>(),
                                                                  std::declval<const ContactState&>(),
                                                                  std::declval<typename L::History&>())),
                          real>>> : std::true_type {};
template <class L, class = void> struct NormalForcePair : std::false_type {};
template <class L>
struct NormalForcePair<L, std::enable_if_t<std::is_convertible_v<
                              decltype(std::declval<const L&>().force(0, 0, std::declval<const PairMaterial&>(),
                                                                      std::declval<const ContactState&>(),
                                                                      std::declval<typename L::History&>())),
                              real>>> : std::true_type {};

template <class L, class = void> struct TangentialForce : std::false_type {};
template <class L>
struct TangentialForce<L, std::enable_if_t<std::is_convertible_v<
                              decltype(std::declval<const L&>().force(std::declval<const PairMaterial&>(),
                                                                      std::declval<const ContactState&>(), real(0),
                                                                      std::declval<typename L::History&>())),
                              Vec3>>> : std::true_type {};
template <class L, class = void> struct TangentialForcePair : std::false_type {};
template <class L>
struct TangentialForcePair<L, std::enable_if_t<std::is_convertible_v<
                                  decltype(std::declval<const L&>().force(
                                      0, 0, std::declval<const PairMaterial&>(), std::declval<const ContactState&>(),
                                      real(0), std::declval<typename L::History&>())),
                                  Vec3>>> : std::true_type {};

template <class L, class = void> struct CohesionForce : std::false_type {};
template <class L>
struct CohesionForce<L, std::enable_if_t<std::is_convertible_v<
                            decltype(std::declval<const L&>().force(0, 0, real(0), real(0),
                                                                    std::declval<const ContactState&>(),
                                                                    std::declval<typename L::History&>())),
                            ContactForce>>> : std::true_type {};
template <class L, class = void> struct CohesionRange : std::false_type {};
template <class L>
struct CohesionRange<L, std::enable_if_t<std::is_convertible_v<
                            decltype(std::declval<const L&>().range(0, 0, real(0), real(0))), real>>>
    : std::true_type {};

/// History made of reals (the per-slot store keeps it as columns of reals).
template <class L, bool = HasHistory<L>::value>
struct GoodHistory : std::false_type {};
template <class L>
struct GoodHistory<L, true>
    : std::bool_constant<std::is_trivially_copyable_v<typename L::History> &&
                         (std::is_empty_v<typename L::History> || sizeof(typename L::History) % sizeof(real) == 0)> {};

/// The checks common to every law; `true` when they pass (each failure is a sentence).
template <class L>
constexpr bool lawBasics() {
  static_assert(HasName<L>::value, "a contact law needs `static constexpr const char* name = \"...\"`: its scene key");
  static_assert(std::is_copy_constructible_v<L>, "a contact law must be a copyable value type: kernels capture it by value");
  static_assert(HasHistory<L>::value,
                "a contact law needs a `History` type with `void flip()` (use NoHistory when it keeps none)");
  static_assert(GoodHistory<L>::value,
                "a law's History must be trivially copyable and made of reals (it is stored as columns of reals)");
  return true;
}

template <class L>
constexpr bool normalLaw() {
  static_assert(lawBasics<L>());
  static_assert(std::is_trivially_copyable_v<L>,
                "a normal law must be trivially copyable: the vectorised pair pass copies it into each work item");
  static_assert(NormalForce<L>::value || NormalForcePair<L>::value,
                "a normal law needs `real force(const PairMaterial&, const ContactState&, History&) const` "
                "(or the per-pair form with `int si, int sj` first)");
  return true;
}
template <class L>
constexpr bool tangentialLaw() {
  static_assert(lawBasics<L>());
  static_assert(std::is_trivially_copyable_v<L>,
                "a tangential law must be trivially copyable: the vectorised pair pass copies it into each work item");
  static_assert(TangentialForce<L>::value || TangentialForcePair<L>::value,
                "a tangential law needs `Vec3 force(const PairMaterial&, const ContactState&, real Fn, History&) const` "
                "(or the per-pair form with `int si, int sj` first)");
  return true;
}
template <class L>
constexpr bool cohesiveEffect() {
  static_assert(lawBasics<L>());
  static_assert(CohesionForce<L>::value,
                "a cohesive effect needs `ContactForce force(int si, int sj, real Ri, real Rj, const ContactState&, "
                "History&) const`");
  static_assert(CohesionRange<L>::value,
                "a cohesive effect needs `real range(int si, int sj, real Ri, real Rj) const` (0 where it does not act)");
  return true;
}

// Optional traits, false / null when a law does not declare them.
template <class L, class = void> struct Plastic : std::false_type {};
template <class L> struct Plastic<L, std::enable_if_t<L::plastic>> : std::true_type {};
template <class L, class = void> struct Adhesive : std::false_type {};
template <class L> struct Adhesive<L, std::enable_if_t<L::adhesive>> : std::true_type {};

template <class L, class = void> struct RequiresNormal {
  static constexpr const char* name = nullptr;
  static constexpr const char* why = nullptr;
};
template <class L> struct RequiresNormal<L, std::void_t<decltype(L::requires_normal)>> {
  static constexpr const char* name = L::requires_normal;
  static constexpr const char* why = L::requires_why;
};
template <class L, class = void> struct ExcludesNormal {
  static constexpr const char* name = nullptr;
  static constexpr const char* why = nullptr;
};
template <class L> struct ExcludesNormal<L, std::void_t<decltype(L::excludes_normal)>> {
  static constexpr const char* name = L::excludes_normal;
  static constexpr const char* why = L::excludes_why;
};

constexpr bool sameName(const char* a, const char* b) {
  if (!a || !b) return false;
  while (*a && *a == *b) { ++a; ++b; }
  return *a == *b;
}

}  // namespace contract
}  // namespace dem
