// A scene's (normal, tangential) choice turned into a type, once, on the host; kernels never
// switch on a model id. The compiled models are generated from the registry
// (include/dem/laws/registry.hpp): Model<N, T> for every normal law N and every tangential law T
// that admits it. The cohesive effects are not part of the type (include/dem/cohesion_set.hpp),
// so the instantiations grow with normal x tangential laws, not with the subsets of effects; and only
// the Simulation is instantiated per model: the scene drivers are per backend (src/simulation_api.hpp).
#pragma once
#include <cstring>
#include <string>
#include <tuple>
#include <utility>

#include "dem/laws/registry.hpp"

namespace dem {

namespace detail {
template <class N, class T>
using MaybeModel = std::conditional_t<admits<N, T>(), std::tuple<Model<N, T>>, std::tuple<>>;
template <class N, class... T>
using ModelsWithNormal = decltype(std::tuple_cat(std::declval<MaybeModel<N, T>>()...));
template <class NL, class TL>
struct ModelProduct;
template <class... N, class... T>
struct ModelProduct<LawList<N...>, LawList<T...>> {
  using type = decltype(std::tuple_cat(std::declval<ModelsWithNormal<N, T...>>()...));
};
}  // namespace detail

/// Every compiled (normal, tangential) model.
using CompiledModels = typename detail::ModelProduct<NormalLaws, TangentialLaws>::type;

/// Call f(ModelType{}) for the compiled model with these law names; false if there is none.
template <class F>
bool withModel(const std::string& normal, const std::string& tangential, F&& f) {
  bool found = false;
  std::apply(
      [&](auto... m) {
        ((!found && normal == decltype(m)::normal_law::name && tangential == decltype(m)::tangential_law::name
              ? (f(m), found = true)
              : false),
         ...);
      },
      CompiledModels{});
  return found;
}

}  // namespace dem
