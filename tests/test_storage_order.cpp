// A run must not depend on where its particles are stored. The contact list is oriented and
// sorted by the particles' ids (kernels/contact_detection.hpp), so every pair's law is evaluated
// from the same side and every particle's force is summed in the order of its partners' ids.
// Runs of one scene that reorder at different rebuilds (every rebuild, every 20th, only at the
// start), or that resume from a checkpoint put in id order (io/id_order.hpp), must then agree
// bit for bit in id order: positions, velocities, spins, forces, every history word, the lists.
// This is the single-process half of a decomposition into processes whose results do not depend
// on the rank count (issue 16). On failure the message names the first array and element that
// differ, and after which step.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "checkpoint_compare.hpp"
#include "io/id_order.hpp"
#include "model_factory.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"

namespace t_storage_order {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using TM = Model<ThorntonNormal, MindlinTangential>;
using HM = Model<HertzNormal, MindlinTangential>;

const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes/";
const std::vector<std::string> kSmall = {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35"};

using dem::test::firstDifference;
using dem::test::saved;

/// Runs `sc` with reorders every rebuild, every 20th (the default) and only at the start, and
/// compares them in id order every `every` steps.
template <class Exec, class M>
void expectSameRunInAnyOrder(const Scene& sc, long steps, long every) {
  const SceneSetup su = setupScene(sc);
  const int ns = int(sc.species.size());
  std::vector<Simulation<Exec, M>> runs;
  runs.reserve(3);
  for (const int k : {20, 1, 0}) {
    SimulationParams prm = su.params;
    prm.reorder_every = k;
    runs.emplace_back(su.init, su.domain, su.walls, su.materials, ns, prm, buildModel<M>(sc), buildCohesion(sc));
  }
  bool orders_differ = false;
  for (long s = 0; s < steps; s += every) {
    for (auto& r : runs) r.run(every);
    const Checkpoint c0 = saved(runs[0]);
    const Checkpoint ref = inIdOrder(c0);
    for (size_t k = 1; k < runs.size(); ++k) {
      const Checkpoint ck = saved(runs[k]);
      orders_differ = orders_differ || ck.i64.at("particles/id") != c0.i64.at("particles/id");
      const Checkpoint ok = inIdOrder(ck);
      const std::string state = firstDifference(ref, ok, 1), lists = firstDifference(ref, ok, 2);
      ASSERT_TRUE(state.empty() && lists.empty())
          << sc.source << ": reorder_every " << (k == 1 ? 1 : 0) << " differs from 20 after step " << (s + every)
          << ": state " << (state.empty() ? "equal" : state) << ", lists " << (lists.empty() ? "equal" : lists);
    }
  }
  EXPECT_TRUE(orders_differ) << "the runs stored their particles alike: the test compared nothing";
  EXPECT_GT(runs[0].rebuilds(), 20) << "the default run never reordered after the start";
  EXPECT_GT(runs[0].contactCount(), 0);

  // Resume from the checkpoint in id order (storage = id) and run on: the same as not stopping.
  Simulation<Exec, M> resumed(su.init, su.domain, su.walls, su.materials, ns, su.params, buildModel<M>(sc),
                              buildCohesion(sc));
  resumed.restore(inIdOrder(saved(runs[0])));
  resumed.run(every);
  runs[0].run(every);
  EXPECT_EQ(firstDifference(inIdOrder(saved(runs[0])), inIdOrder(saved(resumed))), "")
      << sc.source << ": resumed from the id-ordered checkpoint";
}

TEST(StorageOrder, DryDrumIsTheSameInAnyParticleOrder) {
  // Insertion, settling onto the drum wall, rotation: Thornton's plastic history and Mindlin's
  // tangential history at pairs and at the wall.
  expectSameRunInAnyOrder<Kokkos::Serial, TM>(loadScene(kScenes + "tumbler.toml", kSmall), 4000, 1000);
}

TEST(StorageOrder, WetDrumIsTheSameInAnyParticleOrder) {
  // Liquid bridges (their own history) and lubrication, at pairs and at the wall.
  expectSameRunInAnyOrder<Kokkos::Serial, TM>(loadScene(kScenes + "tumbler_wet.toml", kSmall), 3000, 1000);
}

TEST(StorageOrder, DrumIsTheSameInAnyParticleOrderOnThreads) {
  // Hertz + Mindlin on the threaded host backend; the drum's depth is periodic (minimum image).
  // (The periodic box bed was tried first: its lattice particles never change cells, so every
  // reorder gives the same order and the comparison would be empty.)
  expectSameRunInAnyOrder<Kokkos::DefaultHostExecutionSpace, HM>(
      loadScene(kScenes + "tumbler.toml", {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35", "model.normal=\"hertz\""}),
      3000, 1000);
}

/// A hand-made checkpoint of 3 particles stored as ids (2, 0, 1) and three pairs, checked against
/// its id-ordered form written out by hand.
TEST(StorageOrder, InIdOrderPermutesParticlesAndSlotsAndRefusesUnknownKeys) {
  Checkpoint c;
  c.i64["particles/id"] = {2, 0, 1};
  c.i64["contacts/build_id"] = {2, 0, 1};
  c.i64["particles/species"] = {7, 5, 6};
  c.f64["particles/x"] = {20, 21, 22, 0, 1, 2, 10, 11, 12};
  c.f64["contacts/x_ref"] = {2, 0, 1};
  // Slots (storage indices, ids): 0 = (1, 0), ids (0, 2); 1 = (1, 2), ids (0, 1); 2 = (2, 0), ids (1, 2).
  c.i64["contacts/offsets"] = {0, 0, 2, 3};
  c.i64["contacts/first"] = {1, 1, 2};
  c.i64["contacts/second"] = {0, 2, 0};
  c.i64["contacts/tr_offsets"] = {0, 2, 2, 3};
  c.i64["contacts/tr_slots"] = {0, 2, 1};
  c.bytes["history/pairs"] = {'b', 'B', 'a', 'A', 'c', 'C'};  // 2 bytes per slot
  c.bytes["history/walls"] = {'z', 'x', 'y'};
  c.bytes["walls"] = {'w'};
  const Checkpoint o = inIdOrder(c);
  EXPECT_EQ(o.i64.at("particles/id"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(o.i64.at("particles/species"), (std::vector<std::int64_t>{5, 6, 7}));
  EXPECT_EQ(o.f64.at("particles/x"), (std::vector<double>{0, 1, 2, 10, 11, 12, 20, 21, 22}));
  EXPECT_EQ(o.f64.at("contacts/x_ref"), (std::vector<double>{0, 1, 2}));
  // By (first, second) id: (0, 1), (0, 2), (1, 2).
  EXPECT_EQ(o.i64.at("contacts/first"), (std::vector<std::int64_t>{0, 0, 1}));
  EXPECT_EQ(o.i64.at("contacts/second"), (std::vector<std::int64_t>{1, 2, 2}));
  EXPECT_EQ(o.i64.at("contacts/offsets"), (std::vector<std::int64_t>{0, 2, 3, 3}));
  EXPECT_EQ(o.i64.at("contacts/tr_offsets"), (std::vector<std::int64_t>{0, 0, 1, 3}));
  EXPECT_EQ(o.i64.at("contacts/tr_slots"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(o.bytes.at("history/pairs"), (std::vector<std::uint8_t>{'a', 'A', 'b', 'B', 'c', 'C'}));
  EXPECT_EQ(o.bytes.at("history/walls"), (std::vector<std::uint8_t>{'x', 'y', 'z'}));
  EXPECT_EQ(o.bytes.at("walls"), c.bytes.at("walls"));

  Checkpoint bad = c;
  bad.f64["mystery/array"] = {1, 2, 3};
  EXPECT_THROW(inIdOrder(bad), std::logic_error);
  bad = c;
  bad.i64["particles/id"] = {2, 0, 0};
  EXPECT_THROW(inIdOrder(bad), std::runtime_error);
  bad = c;
  bad.bytes["history/walls"] = {'z', 'x'};
  EXPECT_THROW(inIdOrder(bad), std::runtime_error);
  bad = c;
  bad.i64["contacts/second"] = {0, 3, 0};  // particle 3 of 3
  EXPECT_THROW(inIdOrder(bad), std::runtime_error);
}

}  // namespace

}  // namespace t_storage_order
