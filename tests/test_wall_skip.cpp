// The gather's skip of resting walls (kernels/forces.hpp `wall_live`, SimulationParams::
// skip_resting_walls): a wall a particle does not touch, its history there at rest, is neither
// evaluated nor read. It must be exact: the laws' promise it rests on (Model::rest_out_of_contact)
// for every compiled model, and whole runs bitwise the same with and without the skip: a drum
// (its curved wall, particles landing and leaving it), a shear cell (a moving lid, the wall
// loads recorded every step for the lid's motion) and a wet shear cell with dry walls (the
// gather's effects branch, where only the laws act at the walls).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "checkpoint_compare.hpp"
#include "dispatch.hpp"
#include "model_factory.hpp"
#include "scene.hpp"
#include "scene/shear_cell_setup.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"
#include "test_util.hpp"

namespace t_wall_skip {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using TM = Model<ThorntonNormal, MindlinTangential>;

const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes/";

using dem::test::firstDifference;
using dem::test::saved;
using dem::test::smallShearCell;

TEST(WallSkip, OutOfContactFromRestEveryModelWithoutRangeGivesNothingAndStaysAtRest) {
  // A wall contact (R* = r) out of contact or just touching, moving and spinning, from History{}.
  const BodyMaterial plastic{5e7, 0.3, 0.5, 1e6}, elastic{5e7, 0.3, 0.5, 0};
  int checked = 0, refused = 0;
  std::apply(
      [&](auto... models) {
        const auto one = [&](auto m) {
          using M = decltype(m);
          using H = typename M::History;
          if constexpr (!M::rest_out_of_contact) {
            // Only a normal law that acts beyond contact may decline the promise.
            EXPECT_TRUE(HasRange<typename M::normal_law>::value) << M::name();
            ++refused;
          } else {
            for (const BodyMaterial& b : {plastic, elastic})
              for (const real overlap : {real(0), real(-0.0), real(-1e-9), real(-2e-4)})
                for (const real vt : {real(0), real(0.3), real(-2)}) {
                  ContactState c;
                  c.n = {real(0), real(1), real(0)};
                  c.overlap = overlap;
                  c.overlap_rate = real(-0.5);
                  c.vt = {vt, real(0), real(0.1)};
                  c.R_star = real(1e-3);
                  c.m_star = real(1e-5);
                  c.dt = real(1e-6);
                  H h{};
                  const ContactForce f = m.evaluate(combine(b, b), c, PairInfo{0, 1, real(1e-3), real(0)}, h);
                  EXPECT_EQ(f.Fn, real(0)) << M::name() << " at overlap " << overlap;
                  EXPECT_EQ(norm(f.Ft), real(0)) << M::name() << " at overlap " << overlap;
                  EXPECT_TRUE(historyAtRest(h)) << M::name() << " leaves a history at overlap " << overlap;
                }
            ++checked;
          }
        };
        (one(models), ...);
      },
      CompiledModels{});
  EXPECT_GE(checked, 6);  // hertz and thornton with each tangential law
  EXPECT_EQ(checked + refused, int(std::tuple_size_v<CompiledModels>));
}

TEST(WallSkip, HistoryAtRestMeansEveryBitZero) {
  MindlinTangential::History h{};
  EXPECT_TRUE(historyAtRest(h));
  h.F_star = real(-0.0);  // a negative zero is a history in use as far as the bits go
  EXPECT_FALSE(historyAtRest(h));
  h = {};
  h.dir = real(1);
  EXPECT_FALSE(historyAtRest(h));
  EXPECT_TRUE(historyAtRest(NoHistory{}));
}

/// Runs `sc` with and without the skip for `steps`, comparing every `every` steps; returns the
/// (at rest, not at rest) flag counts of the run with the skip at its end.
template <class Exec, class M = TM>
std::pair<long, long> expectSameRun(const Scene& sc, long steps, long every) {
  const SceneSetup su = setupScene(sc);
  SimulationParams on = su.params, off = su.params;
  on.skip_resting_walls = true;
  off.skip_resting_walls = false;
  // A shear cell's floor and lid beads are species of their own (as in its driver).
  const Scene es = sc.kind == SceneKind::ShearCell ? withMoldSpecies(sc) : sc;
  const int ns = int(es.species.size());
  Simulation<Exec, M> a(su.init, su.domain, su.walls, su.materials, ns, on, buildModel<M>(es), buildCohesion(es));
  Simulation<Exec, M> b(su.init, su.domain, su.walls, su.materials, ns, off, buildModel<M>(es), buildCohesion(es));
  EXPECT_EQ(b.wallLive().extent(0), 0u) << "the skip is off, so no flags";
  int loads_compared = 0;
  for (long s = 0; s < steps; s += every) {
    // The last step of each stretch records the wall loads (as a drum's output steps do): rows
    // of walls skipped since the last record must not keep that record's values.
    for (Simulation<Exec, M>* sim : {&a, &b}) {
      sim->run(every - 1);
      sim->recordWallLoads(true);
      sim->run(1);
    }
    std::string d = firstDifference(saved(a), saved(b));
    if (d.empty() && a.wallLoadsRecorded()) {  // the loads on every wall (a shear cell's output)
      EXPECT_TRUE(b.wallLoadsRecorded());
      const std::vector<WallLoad> la = a.wallLoads(), lb = b.wallLoads();
      for (size_t k = 0; k < la.size() && d.empty(); ++k)
        if (std::memcmp(&la[k], &lb[k], sizeof(WallLoad)) != 0) d = "the load on wall " + std::to_string(k);
      ++loads_compared;
    }
    if (sc.kind != SceneKind::ShearCell)
      for (Simulation<Exec, M>* sim : {&a, &b}) sim->recordWallLoads(false);
    if (!d.empty()) {
      ADD_FAILURE() << sc.source << ": with and without the skip differ after step " << (s + every) << ": " << d;
      return {0, 0};
    }
  }
  EXPECT_GT(a.contactCount(), 0);
  EXPECT_EQ(loads_compared, steps / every);
  const auto live = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a.wallLive());
  long rest = 0, busy = 0;
  for (size_t i = 0; i < live.extent(0); ++i)
    for (size_t k = 0; k < live.extent(1); ++k) (live(i, k) == 0 ? rest : busy) += 1;
  return {rest, busy};
}

TEST(WallSkip, DrumIsBitwiseTheSameWithAndWithoutTheSkip) {
  // The default tumbler, small: particles rain onto the drum wall, settle, and the rotation
  // carries them up the wall and off it into the flowing layer.
  const auto [rest, busy] = expectSameRun<Kokkos::Serial>(
      loadScene(kScenes + "tumbler.toml", {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35"}), 3000, 500);
  EXPECT_GT(rest, busy) << "most particles of a drum are away from its wall: the skip was not exercised";
  EXPECT_GT(busy, 0) << "no particle on the wall at the end";
}

TEST(WallSkip, ShearCellIsBitwiseTheSameWithAndWithoutTheSkip) {
  // The lid's plane moves and the wall loads are recorded every step (the lid's motion is made
  // from them, the side walls' are output): a skipped wall writes its row of zeros. Side walls
  // as planes: beads come to them and leave them.
  const Scene sc = parseScene(smallShearCell("", "", "planes"), "cell.toml");
  const auto [rest, busy] = expectSameRun<Kokkos::Serial>(sc, 15000, 5000);
  EXPECT_GT(rest, 0);
  EXPECT_GT(busy, 0);
}

TEST(WallSkip, WetShearCellWithDryWallsIsBitwiseTheSame) {
  // Capillary bridges between the beads, none to the walls (wet = false there): the gather's
  // effects branch, where a particle's walls may be skipped when only the laws act at them.
  std::string text = smallShearCell("wet = true\ncontact_angle_deg = 30.0\n",
                              "cohesion = [\"capillary\"]\n[capillary]\nsurface_tension = 0.063\n"
                              "bridge_volume_fraction = 1.0e-3\n",
                              "periodic");
  text.replace(text.find("[wall]"), 6, "[wall]\nwet = false");
  const Scene sc = parseScene(text, "wet_cell.toml");
  ASSERT_TRUE(sc.cohesion.capillary);
  const auto [rest, busy] = expectSameRun<Kokkos::DefaultHostExecutionSpace>(sc, 6000, 1000);
  EXPECT_GT(rest, 0);
  EXPECT_GT(busy, 0);
}

}  // namespace

}  // namespace t_wall_skip
