// The fused particle passes (SimulationParams::fuse_particle_passes): the rebuild test's
// displacement inside the first kick-drift (kernels/integrate.hpp kickDriftDisplacement), the
// second kick and the per-particle guard inside the force gather (kernels/forces.hpp GatherTail).
// They must give bitwise the same run as the separate passes, dry and wet in a drum (Serial) and
// in a periodic box (the threaded host backend), and the guard must stop the same step with the
// same message, for a blow-up and for a particle shot through a wall.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "analysis.hpp"
#include "checkpoint_compare.hpp"
#include "model_factory.hpp"
#include "scene.hpp"
#include "scene/shear_cell_setup.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"
#include "test_util.hpp"
#include "timestep.hpp"

namespace t_fused_step {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using TM = Model<ThorntonNormal, MindlinTangential>;
using HM = Model<HertzNormal, MindlinTangential>;

const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes/";
const std::vector<std::string> kSmall = {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35"};

using dem::test::firstDifference;
using dem::test::saved;

/// Runs `sc` with and without the fused tail for `steps`, checking every `every` steps.
template <class Exec, class M = TM>
void expectSameRun(const Scene& sc, long steps, long every) {
  const SceneSetup su = setupScene(sc);
  SimulationParams on = su.params, off = su.params;
  on.fuse_particle_passes = true;
  off.fuse_particle_passes = false;
  const Scene es = sc.kind == SceneKind::ShearCell ? withMoldSpecies(sc) : sc;  // the beads' species
  const int ns = int(es.species.size());
  Simulation<Exec, M> a(su.init, su.domain, su.walls, su.materials, ns, on, buildModel<M>(es), buildCohesion(es));
  Simulation<Exec, M> b(su.init, su.domain, su.walls, su.materials, ns, off, buildModel<M>(es), buildCohesion(es));
  for (long s = 0; s < steps; s += every) {
    a.run(every);
    b.run(every);
    const std::string d = firstDifference(saved(a), saved(b));
    ASSERT_EQ(d, "") << sc.source << ": fused and separate tails differ after step " << (s + every);
  }
  EXPECT_EQ(a.rebuilds(), b.rebuilds());
  EXPECT_GT(a.rebuilds(), 2) << "the fused rebuild test was not exercised";
  EXPECT_GT(a.contactCount(), 0);  // the comparison saw contacts, not free flight
}

TEST(FusedStep, DryDrumIsBitwiseTheSameAsSeparatePasses) {
  // The default tumbler, small: insertion, settling onto the drum wall, rotation; Thornton's
  // plastic history and Mindlin's tangential history at pairs and at the wall.
  expectSameRun<Kokkos::Serial>(loadScene(kScenes + "tumbler.toml", kSmall), 3000, 500);
}

TEST(FusedStep, WetDrumIsBitwiseTheSameAsSeparatePasses) {
  // Liquid bridges and lubrication at pairs and at the wall: the gather's effect branch.
  expectSameRun<Kokkos::Serial>(loadScene(kScenes + "tumbler_wet.toml", kSmall), 1500, 500);
}

TEST(FusedStep, PeriodicBoxIsBitwiseTheSameAsSeparatePasses) {
  // A compressed bed springing apart in a fully periodic box: the displacement test through the
  // minimum image, rebuilds and reorders every few dozen steps.
  // On the threaded host backend: the guard's and the displacement's reductions across threads.
  expectSameRun<Kokkos::DefaultHostExecutionSpace, HM>(loadScene(kScenes + "box_bed_example.toml", {"box.steps=400"}),
                                                     400, 100);
}

TEST(FusedStep, ShearCellIsBitwiseTheSameAsSeparatePasses) {
  // Rigid bodies (the floor's and the lid's beads): the guard inside the bodies' second kick.
  expectSameRun<Kokkos::Serial>(parseScene(dem::test::smallShearCell("", "", "planes"), "cell.toml"), 3000, 500);
}

TEST(FusedStep, ShearCellGuardStopsTheSameStepWithTheSameMessage) {
  // A bed particle shot down at 100 m/s goes through the floor's beads and plane within a step or
  // two; the guard in the bodies' kick must stop the run where the separate pass does, and say the
  // same.
  const Scene sc = parseScene(dem::test::smallShearCell("", "", "planes"), "cell.toml");
  SceneSetup su = setupScene(sc);
  const int shot = su.shear.n_bed / 2;  // a free bed particle
  su.init.v[size_t(3 * shot + 1)] = -100.0;
  const Scene es = withMoldSpecies(sc);
  const auto message = [&](bool fuse) -> std::string {
    SimulationParams prm = su.params;
    prm.fuse_particle_passes = fuse;
    Simulation<Kokkos::Serial, TM> sim(su.init, su.domain, su.walls, su.materials, int(es.species.size()), prm,
                                       buildModel<TM>(es), buildCohesion(es));
    try {
      sim.run(2000);
    } catch (const GuardError& e) {
      return e.what();
    }
    return "";
  };
  const std::string fused = message(true);
  ASSERT_FALSE(fused.empty()) << "the shot particle was not caught";
  EXPECT_NE(fused.find("particle id " + std::to_string(shot)), std::string::npos) << fused;
  EXPECT_EQ(fused, message(false));
}

/// The guard's message of a run that must fail within `steps`, fused or not ("" if none).
template <class M>
std::string guardMessage(const InitialState& init, const Domain& dom, const WallSet& walls,
                         const std::vector<PairMaterial>& table, SimulationParams prm, bool fuse, long steps) {
  prm.fuse_particle_passes = fuse;
  Simulation<Kokkos::Serial, M> sim(init, dom, walls, table, 1, prm);
  try {
    sim.run(steps);
  } catch (const GuardError& e) {
    return e.what();
  }
  return "";
}

InitialState spheres(const std::vector<std::array<double, 6>>& xv, double R, double rho) {
  InitialState s;
  for (const auto& b : xv) {
    for (int k = 0; k < 3; ++k) s.x.push_back(b[size_t(k)]);
    for (int k = 0; k < 3; ++k) s.v.push_back(b[size_t(3 + k)]);
    for (int k = 0; k < 3; ++k) s.w.push_back(0.0);
    s.radius.push_back(R);
    s.density.push_back(rho);
    s.species.push_back(0);
  }
  return s;
}

TEST(FusedStep, GuardStopsTheSameStepWithTheSameMessage) {
  const double R = 1e-3, rho = 2500;
  const BodyMaterial mat{1e8, 0.3, 0.3, 0};
  const std::vector<PairMaterial> table(4, combine(mat, mat));
  WallSet floor;
  floor.n_planes = 1;
  floor.planes[0] = PlaneWall{{0, 0, 0}, {0, 1, 0}, {0, 0, 0}};  // y = 0, normal up
  Domain dom;
  for (int k = 0; k < 3; ++k) { dom.lo[k] = -1; dom.hi[k] = 1; }
  // 1. A blow-up: two overlapping spheres above the floor, dt 100 x their collision time.
  SimulationParams prm;
  prm.dt = 100 * hertzCollisionTime(sphereMass(R, rho) / 2, R / 2, combine(mat, mat).E_star, 1.0);
  prm.skin = 0.2 * R;
  const InitialState pair = spheres({{{0, 3 * R, 0, 0, -1, 0}}, {{0.15 * R, 4.8 * R, 0, 0, -1, 0}}}, R, rho);
  const std::string a = guardMessage<HM>(pair, dom, floor, table, prm, true, 50);
  ASSERT_FALSE(a.empty()) << "the blow-up was not caught";
  EXPECT_EQ(a, guardMessage<HM>(pair, dom, floor, table, prm, false, 50));
  // 2. Through the wall: a sphere 1.5 R above the floor at 100 m/s down, dt 1e-4 s: 10 R per
  // step, inside the (large) domain, so only the wall part of the guard can catch it.
  prm.dt = 1e-4;
  const InitialState shot = spheres({{{0, 1.5 * R, 0, 0, -100, 0}}}, R, rho);
  const std::string b = guardMessage<HM>(shot, dom, floor, table, prm, true, 5);
  ASSERT_NE(b.find("left its walls"), std::string::npos) << b;
  EXPECT_NE(b.find("step 1 "), std::string::npos) << b;
  EXPECT_EQ(b, guardMessage<HM>(shot, dom, floor, table, prm, false, 5));
  // 3. No guard, no stop: the same shot with the guards off runs its steps.
  prm.guards = false;
  EXPECT_EQ(guardMessage<HM>(shot, dom, floor, table, prm, true, 5), "");
}

}  // namespace

}  // namespace t_fused_step
