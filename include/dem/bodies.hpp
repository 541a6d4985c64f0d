// Rigid bodies made of frozen particles (the shear cell's rough floor and lid): every particle of
// a body species moves with its body instead of being integrated from its own force. Two bodies
// exist: a fixed one (velocity 0) and the lid, which moves at a velocity the host integrates each
// step (prescribed streamwise, free vertically; Simulation::BodyParams). A small value type,
// captured by the integration kernels; species without a body are integrated as usual.
#pragma once
#include "dem/types.hpp"
#include "dem/vec3.hpp"

namespace dem {

enum BodyRole : int { kFree = 0, kFixedBody = 1, kLidBody = 2 };

struct BodyMotion {
  static constexpr int max_species = 8;
  int n_species = 0;               ///< species covered by `role` (others are free)
  int role[max_species] = {};      ///< BodyRole of each species
  real lid_v[3] = {0, 0, 0};       ///< the lid's velocity [m/s]

  bool any() const {
    for (int s = 0; s < n_species; ++s)
      if (role[s] != kFree) return true;
    return false;
  }
  KOKKOS_INLINE_FUNCTION int roleOf(int species) const {
    return species >= 0 && species < n_species ? role[species] : int(kFree);
  }
};

}  // namespace dem
