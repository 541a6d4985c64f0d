// Host-side translation of a validated Scene into what a Simulation is built from: the pair
// material table, the domain, the walls, the parameters and (for impacts) the initial state.
#pragma once
#include <string>
#include <vector>

#include "dem/domain.hpp"
#include "dem/materials.hpp"
#include "dem/walls.hpp"
#include "scene.hpp"
#include "scene/shear_cell_setup.hpp"
#include "simulation.hpp"
#include "timestep.hpp"

namespace dem {

/// (n_species+1)^2 row-major table; index n_species is the wall.
std::vector<PairMaterial> materialTable(const Scene& s);

struct SceneSetup {
  Domain domain;
  WallSet walls;
  InitialState init;
  SimulationParams params;
  TimeStepReport timestep;
  std::vector<PairMaterial> materials;
  double drum_radius = 0;  ///< tumbler
  double omega = 0;        ///< tumbler drum angular velocity [rad/s]
  double end_time = 0;     ///< simulated time to run [s]
  long long steps = 0;     ///< box: steps to run
  /// LAMMPS atom id of each particle by gid (from initial.lammps_data; empty: id = gid + 1).
  std::vector<long long> ids;
  /// What the load found and did, one line each, for the driver to print before step 0: the
  /// largest particle-particle and particle-wall overlaps accepted, the relaxation's figures.
  std::vector<std::string> notes;
  ShearLayout shear;       ///< shear cell: where the bed, beads and lid are
};

/// Everything but the Simulation itself; throws SceneError for impossible set-ups: among them an
/// initial state (tumbler, box) whose largest particle-particle overlap, or a particle-wall
/// overlap, exceeds params.max_overlap_fraction (unless initial.relax_overlaps relaxes it first),
/// or a data-file particle whose centre is outside the drum or box.
SceneSetup setupScene(const Scene& s);

/// The LAMMPS data file of a state (types = species + 1, ids from `ids` by gid or gid + 1,
/// densities from `density` by gid), sorted by id; host arrays in the Particles' current order.
struct FinalState {
  int n = 0;
  const double* x = nullptr;  ///< n*3
  std::vector<double> v, w;   ///< n*3 (converted to double by the caller)
  std::vector<double> radius;
  const int* species = nullptr;
  std::vector<long long> gid;
};
void writeFinalData(const std::string& path, const FinalState& st, const SceneSetup& su, int n_species,
                    const std::string& title);

}  // namespace dem
