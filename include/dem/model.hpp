// The model composer: a contact model is Model<Normal, Tangential, Cohesion...>, aggregated at
// compile time from small laws (include/dem/laws/). Its History is the join of the parts'
// histories, and an empty part adds nothing: a law without history costs no memory and no remap
// traffic, and a dry model (no cohesion parts) compiles to exactly the dry kernel.
#pragma once
#include <string>
#include <type_traits>

#include "dem/contact.hpp"

namespace dem {

/// Join two trivially copyable history parts; empty parts vanish.
template <class A, class B, bool AEmpty = std::is_empty_v<A>, bool BEmpty = std::is_empty_v<B>>
struct JoinHistory {
  A a;
  B b;
  KOKKOS_FORCEINLINE_FUNCTION A& first() { return a; }
  KOKKOS_FORCEINLINE_FUNCTION B& second() { return b; }
  KOKKOS_FORCEINLINE_FUNCTION void flip() { a.flip(); b.flip(); }
};
template <class A, class B>
struct JoinHistory<A, B, true, false> {
  B b;
  KOKKOS_FORCEINLINE_FUNCTION A first() { return A{}; }
  KOKKOS_FORCEINLINE_FUNCTION B& second() { return b; }
  KOKKOS_FORCEINLINE_FUNCTION void flip() { b.flip(); }
};
template <class A, class B>
struct JoinHistory<A, B, false, true> {
  A a;
  KOKKOS_FORCEINLINE_FUNCTION A& first() { return a; }
  KOKKOS_FORCEINLINE_FUNCTION B second() { return B{}; }
  KOKKOS_FORCEINLINE_FUNCTION void flip() { a.flip(); }
};
template <class A, class B>
struct JoinHistory<A, B, true, true> {
  KOKKOS_FORCEINLINE_FUNCTION A first() { return A{}; }
  KOKKOS_FORCEINLINE_FUNCTION B second() { return B{}; }
  KOKKOS_FORCEINLINE_FUNCTION void flip() {}
};

/// Force of a contact on particle i: normal magnitude along -n plus a tangential vector.
struct ContactForce {
  real Fn;
  Vec3 Ft;
};

/// Who the pair is (cohesive laws keep per-species-pair tables; sj = n_species is the wall).
struct PairInfo {
  int si, sj;
  real Ri, Rj;  ///< Rj = 0 for a wall
};

/// The cohesion parts, as a recursive list: head part + the rest. Empty list = dry.
/// Besides the all-parts force()/range() of a compile-time model, the list serves the engine's
/// runtime cohesion set (include/dem/cohesion_set.hpp): forceMasked()/rangeMasked() evaluate only
/// the parts whose bit is set in `mask` (bit k = the k-th part), and get<L>() reaches a part.
template <class... Parts>
struct CohesionList {
  using History = NoHistory;
  static constexpr bool empty = true;
  static constexpr int size = 0;
  static constexpr unsigned history_bits = 0;  ///< bits of the parts that keep a history
  KOKKOS_FORCEINLINE_FUNCTION ContactForce force(const PairInfo&, const ContactState&, History&) const {
    return {real(0), zero3()};
  }
  KOKKOS_FORCEINLINE_FUNCTION ContactForce forceMasked(unsigned, const PairInfo&, const ContactState&, History&) const {
    return {real(0), zero3()};
  }
  KOKKOS_FORCEINLINE_FUNCTION real range(const PairInfo&) const { return real(0); }
  KOKKOS_FORCEINLINE_FUNCTION real rangeMasked(unsigned, const PairInfo&) const { return real(0); }
  static std::string names() { return ""; }
  static std::string namesMasked(unsigned) { return ""; }
  template <class L> static constexpr int indexOf() { return -1; }
  template <class L> struct Absent : std::false_type {};
  template <class L>
  KOKKOS_FORCEINLINE_FUNCTION L& get() {
    static_assert(Absent<L>::value, "get<L>(): L is not a part of this cohesion list");
    return *static_cast<L*>(nullptr);
  }
};

template <class Head, class... Rest>
struct CohesionList<Head, Rest...> {
  using History = JoinHistory<typename Head::History, typename CohesionList<Rest...>::History>;
  static constexpr bool empty = false;
  Head head;
  CohesionList<Rest...> rest;

  KOKKOS_FORCEINLINE_FUNCTION ContactForce force(const PairInfo& p, const ContactState& c, History& h) const {
    auto hh = h.first();
    auto hr = h.second();
    const ContactForce a = head.force(p.si, p.sj, p.Ri, p.Rj, c, hh);
    const ContactForce b = rest.force(p, c, hr);
    if constexpr (!std::is_empty_v<typename Head::History>) h.first() = hh;
    if constexpr (!std::is_empty_v<typename CohesionList<Rest...>::History>) h.second() = hr;
    return {a.Fn + b.Fn, a.Ft + b.Ft};
  }
  KOKKOS_FORCEINLINE_FUNCTION real range(const PairInfo& p) const {
    const real a = head.range(p.si, p.sj, p.Ri, p.Rj), b = rest.range(p);
    return a > b ? a : b;
  }
  static std::string names() {
    const std::string r = CohesionList<Rest...>::names();
    return std::string(Head::name) + (r.empty() ? "" : "+" + r);
  }

  static constexpr int size = 1 + CohesionList<Rest...>::size;
  static constexpr unsigned history_bits =
      (std::is_empty_v<typename Head::History> ? 0u : 1u) | (CohesionList<Rest...>::history_bits << 1);
  /// The parts whose bit is set in `mask`, summed in list order; the others are not evaluated and
  /// their history is left as it is.
  KOKKOS_FORCEINLINE_FUNCTION ContactForce forceMasked(unsigned mask, const PairInfo& p, const ContactState& c,
                                                       History& h) const {
    ContactForce a{real(0), zero3()};
    if (mask & 1u) {
      auto hh = h.first();
      a = head.force(p.si, p.sj, p.Ri, p.Rj, c, hh);
      if constexpr (!std::is_empty_v<typename Head::History>) h.first() = hh;
    }
    if constexpr (sizeof...(Rest) > 0) {
      if (mask >> 1) {
        auto hr = h.second();
        const ContactForce b = rest.forceMasked(mask >> 1, p, c, hr);
        if constexpr (!std::is_empty_v<typename CohesionList<Rest...>::History>) h.second() = hr;
        a = {a.Fn + b.Fn, a.Ft + b.Ft};
      }
    }
    return a;
  }
  KOKKOS_FORCEINLINE_FUNCTION real rangeMasked(unsigned mask, const PairInfo& p) const {
    const real a = (mask & 1u) ? head.range(p.si, p.sj, p.Ri, p.Rj) : real(0);
    const real b = rest.rangeMasked(mask >> 1, p);
    return a > b ? a : b;
  }
  static std::string namesMasked(unsigned mask) {
    const std::string r = CohesionList<Rest...>::namesMasked(mask >> 1);
    if (!(mask & 1u)) return r;
    return std::string(Head::name) + (r.empty() ? "" : "+" + r);
  }
  /// Position of part L in the list (-1 if absent).
  template <class L>
  static constexpr int indexOf() {
    if constexpr (std::is_same_v<L, Head>) return 0;
    else {
      constexpr int k = CohesionList<Rest...>::template indexOf<L>();
      return k < 0 ? -1 : 1 + k;
    }
  }
  template <class L>
  KOKKOS_FORCEINLINE_FUNCTION L& get() {
    if constexpr (std::is_same_v<L, Head>) return head;
    else return rest.template get<L>();
  }
  template <class L>
  KOKKOS_FORCEINLINE_FUNCTION const L& get() const {
    if constexpr (std::is_same_v<L, Head>) return head;
    else return rest.template get<L>();
  }
};

/// A normal law may act beyond contact (adhesive JKR keeps the contact open to a negative
/// overlap); it says so with a `range(si, sj, Ri, Rj)` member. Dry laws have none: range 0.
template <class L, class = void>
struct HasRange : std::false_type {};
template <class L>
struct HasRange<L, std::void_t<decltype(std::declval<const L&>().range(0, 0, real(0), real(0)))>> : std::true_type {};

/// Laws with per-species-pair tables (adhesive JKR, Thornton-Yin) take the pair's species as
/// well; dry laws need only the pair material. Detected at compile time, resolved per model.
template <class L, class = void>
struct NormalTakesPair : std::false_type {};
template <class L>
struct NormalTakesPair<L, std::void_t<decltype(std::declval<const L&>().force(
                              0, 0, std::declval<const PairMaterial&>(), std::declval<const ContactState&>(),
                              std::declval<typename L::History&>()))>> : std::true_type {};
template <class L, class = void>
struct TangentialTakesPair : std::false_type {};
template <class L>
struct TangentialTakesPair<L, std::void_t<decltype(std::declval<const L&>().force(
                                  0, 0, std::declval<const PairMaterial&>(), std::declval<const ContactState&>(),
                                  real(0), std::declval<typename L::History&>()))>> : std::true_type {};

/// A law may also come in a branch-free form, `forceFast(..., FastStatus&)`: the same law written
/// with selects instead of branches, so that the pair pass over many slots vectorises. It may give
/// up on rare inputs (extreme magnitudes) by counting a failure in FastStatus; the caller then
/// evaluates that slot with the reference `force()` from its unchanged history.
template <class L, class = void>
struct HasFastNormal : std::false_type {};
template <class L>
struct HasFastNormal<L, std::void_t<decltype(std::declval<const L&>().forceFast(
                            std::declval<const PairMaterial&>(), std::declval<const ContactState&>(),
                            std::declval<typename L::History&>(), std::declval<FastStatus&>()))>> : std::true_type {};
template <class L, class = void>
struct HasFastTangential : std::false_type {};
template <class L>
struct HasFastTangential<L, std::void_t<decltype(std::declval<const L&>().forceFast(
                                std::declval<const PairMaterial&>(), std::declval<const ContactState&>(), real(0),
                                std::declval<typename L::History&>(), std::declval<FastStatus&>()))>> : std::true_type {};

template <class Normal, class Tangential, class... Cohesion>
struct Model {
  using normal_law = Normal;
  using tangential_law = Tangential;
  using cohesion_list = CohesionList<Cohesion...>;
  using History = JoinHistory<JoinHistory<typename Normal::History, typename Tangential::History>,
                              typename cohesion_list::History>;
  static constexpr bool has_history = !std::is_empty_v<History>;
  static constexpr bool is_dry = sizeof...(Cohesion) == 0;
  /// Models whose normal and tangential laws both have a branch-free form run the vectorised
  /// pair pass (cohesion parts, if any, are added per slot after it: evaluateCohesion).
  static constexpr bool has_fast_path = HasFastNormal<Normal>::value && HasFastTangential<Tangential>::value;
  /// Out of contact (overlap <= 0) and from a history at rest (History{}: every bit zero), the
  /// normal and tangential laws give no force and leave the history at rest: true of the laws
  /// that do not act beyond contact (no range(); include/dem/law_contract.hpp), checked for every
  /// model in tests/test_wall_skip.cpp. The gather then skips a wall a particle does not touch
  /// while its history there is at rest (kernels/forces.hpp).
  static constexpr bool rest_out_of_contact = !HasRange<Normal>::value;
  static_assert(std::is_trivially_copyable_v<History>, "contact history must be trivially copyable");
  static_assert(std::is_trivially_copyable_v<Normal> && std::is_trivially_copyable_v<Tangential>,
                "contact laws must be trivially copyable value types (captured by kernels)");

  Normal normal;
  Tangential tangential;
  cohesion_list cohesion;

  /// Evaluate the contact; `h` is this slot's history, updated in place.
  KOKKOS_FORCEINLINE_FUNCTION ContactForce evaluate(const PairMaterial& mat, const ContactState& c,
                                               const PairInfo& pair, History& h) const {
    auto hd = h.first();
    auto hn = hd.first();
    auto ht = hd.second();
    ContactForce f;
    if constexpr (NormalTakesPair<Normal>::value) f.Fn = normal.force(pair.si, pair.sj, mat, c, hn);
    else f.Fn = normal.force(mat, c, hn);
    if constexpr (TangentialTakesPair<Tangential>::value) f.Ft = tangential.force(pair.si, pair.sj, mat, c, f.Fn, ht);
    else f.Ft = tangential.force(mat, c, f.Fn, ht);
    if constexpr (!std::is_empty_v<typename Normal::History>) hd.first() = hn;
    if constexpr (!std::is_empty_v<typename Tangential::History>) hd.second() = ht;
    if constexpr (!std::is_empty_v<decltype(hd)>) h.first() = hd;
    if constexpr (!is_dry) {
      const ContactForce g = evaluateCohesion(pair, c, h);
      f.Fn += g.Fn;
      f.Ft += g.Ft;
    }
    (void)pair;
    return f;
  }

  /// The cohesion parts alone (what evaluate() adds to the normal and tangential laws' force;
  /// friction sees only the normal law's Fn). Updates the cohesion part of `h`.
  KOKKOS_FORCEINLINE_FUNCTION ContactForce evaluateCohesion(const PairInfo& pair, const ContactState& c, History& h) const {
    auto hc = h.second();
    const ContactForce g = cohesion.force(pair, c, hc);
    if constexpr (!std::is_empty_v<typename cohesion_list::History>) h.second() = hc;
    return g;
  }

  /// The normal and tangential laws of evaluate() through their branch-free forms
  /// (has_fast_path models only; cohesion is not included: evaluateCohesion). Where a law gave
  /// up (st.ok() false) `h` is not meaningful and the slot must be re-evaluated.
  KOKKOS_FORCEINLINE_FUNCTION ContactForce evaluateFast(const PairMaterial& mat, const ContactState& c,
                                                        History& h, FastStatus& st) const {
    static_assert(has_fast_path, "evaluateFast needs normal and tangential laws with forceFast");
    auto hd = h.first();
    auto hn = hd.first();
    auto ht = hd.second();
    ContactForce f;
    f.Fn = normal.forceFast(mat, c, hn, st);
    f.Ft = tangential.forceFast(mat, c, f.Fn, ht, st);
    if constexpr (!std::is_empty_v<typename Normal::History>) hd.first() = hn;
    if constexpr (!std::is_empty_v<typename Tangential::History>) hd.second() = ht;
    if constexpr (!std::is_empty_v<decltype(hd)>) h.first() = hd;
    return f;
  }

  /// Largest surface gap at which any part acts for this pair (0 for a dry model).
  KOKKOS_FORCEINLINE_FUNCTION real range(const PairInfo& p) const {
    real r = cohesion.range(p);
    if constexpr (HasRange<Normal>::value) {
      const real a = normal.range(p.si, p.sj, p.Ri, p.Rj);
      r = a > r ? a : r;
    }
    return r;
  }

  static std::string name() {
    const std::string c = cohesion_list::names();
    return std::string(Normal::name) + "+" + Tangential::name + (c.empty() ? "" : "+" + c);
  }
};

/// A law that contributes nothing (e.g. frictionless tangential).
struct NoTangential {
  using History = NoHistory;
  static constexpr const char* name = "none";
  KOKKOS_FORCEINLINE_FUNCTION Vec3 force(const PairMaterial&, const ContactState&, real, History&) const {
    return zero3();
  }
  KOKKOS_FORCEINLINE_FUNCTION Vec3 forceFast(const PairMaterial&, const ContactState&, real, History&, FastStatus&) const {
    return zero3();
  }
};

}  // namespace dem
