// The model space: every contact law the engine knows, listed once. A scene picks one normal law,
// one tangential law the normal law admits, and any subset of the cohesive effects:
//   model.normal = "<name>", model.tangential = "<name>", model.cohesion = ["<name>", ...]
// where each name is the law's own `name`. Every such combination runs; a combination a law
// refuses (its `requires_normal` / `excludes_normal`) is refused with the law's reason.
//
// Adding a law: write its header (the contract: include/dem/law_contract.hpp), add it to one list
// below, document it (docs/scene-format.md, the law's own header). The dispatch
// (src/dispatch.hpp) compiles Model<Normal, Tangential> for every admitted pair of the first two
// lists; cohesive effects are not multiplied in: they run as a runtime set
// (include/dem/cohesion_set.hpp), so a new effect adds one instantiation, not a product.
#pragma once
#include "dem/law_contract.hpp"
#include "dem/laws/capillary.hpp"
#include "dem/laws/coulomb.hpp"
#include "dem/laws/hertz.hpp"
#include "dem/laws/linear_coulomb.hpp"
#include "dem/laws/lubrication.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/rolling.hpp"
#include "dem/laws/thornton.hpp"
#include "dem/laws/thornton_ning.hpp"
#include "dem/laws/van_der_waals.hpp"
#include "dem/model.hpp"

namespace dem {

template <class... L>
struct LawList {
  static constexpr int size = sizeof...(L);
};

#if defined(DEM_DRY_ONLY)  // -DDEM_DRY_ONLY=ON: the dry laws only, for the cost comparison
using NormalLaws = LawList<HertzNormal, ThorntonNormal>;
using TangentialLaws = LawList<MindlinTangential, LinearCoulombTangential, NoTangential>;
using CohesionLaws = CohesionList<>;
using RollingLaws = LawList<NoRolling>;
#else
using NormalLaws = LawList<HertzNormal, ThorntonNormal, ThorntonNingNormal>;
using TangentialLaws = LawList<MindlinTangential, LinearCoulombTangential, NoTangential, ThorntonYinTangential>;
using CohesionLaws = CohesionList<CapillaryBridge, Lubrication, VanDerWaals, Coulomb>;
/// model.rolling: one of these (a runtime choice, include/dem/rolling_set.hpp).
using RollingLaws = LawList<NoRolling, ConstantTorqueRolling, EpsdRolling>;
#endif

namespace detail {
template <class... L> constexpr bool checkNormals(LawList<L...>*) { return (contract::normalLaw<L>() && ... && true); }
template <class... L> constexpr bool checkTangentials(LawList<L...>*) { return (contract::tangentialLaw<L>() && ... && true); }
template <class... L> constexpr bool checkEffects(CohesionList<L...>*) { return (contract::cohesiveEffect<L>() && ... && true); }
}  // namespace detail
static_assert(detail::checkNormals(static_cast<NormalLaws*>(nullptr)), "normal laws");
static_assert(detail::checkTangentials(static_cast<TangentialLaws*>(nullptr)), "tangential laws");
static_assert(detail::checkEffects(static_cast<CohesionLaws*>(nullptr)), "cohesive effects");

/// Whether tangential law T admits normal law N (T's `requires_normal`, if any).
template <class N, class T>
constexpr bool admits() {
  constexpr const char* need = contract::RequiresNormal<T>::name;
  return need == nullptr || contract::sameName(need, N::name);
}

}  // namespace dem
