// Cohesion through the whole engine: a dry scene gives bit-identical results with the cohesive
// model compiled and selected but no species wet (cohesion costs a dry scene nothing in results);
// liquid bridges capture a slow wet pair that a dry pair would bounce off; bridges survive
// neighbour-list rebuilds (the detection range covers them).
#include <gtest/gtest.h>

#include <cstring>

#include "model_factory.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"

namespace t_cohesion_engine {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
using Exec = Kokkos::Serial;  // small systems: launch overhead, not work, would dominate OpenMP
using Dry = Model<ThorntonNormal, MindlinTangential>;
using Wet = Model<ThorntonNormal, MindlinTangential, CapillaryBridge, Lubrication>;

const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes/";
const std::vector<std::string> kSmall = {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35"};

template <class Sim>
std::vector<double> state(const Sim& sim) {
  Checkpoint c;
  sim.save(c);
  std::vector<double> s = c.f64["particles/x"];
  s.insert(s.end(), c.f64["particles/v"].begin(), c.f64["particles/v"].end());
  s.insert(s.end(), c.f64["particles/w"].begin(), c.f64["particles/w"].end());
  return s;
}

TEST(CohesionEngine, DrySceneIsBitIdenticalWithCohesionCompiledButNothingWet) {
  const Scene dry = loadScene(kScenes + "tumbler.toml", kSmall);
  auto o = kSmall;
  o.insert(o.end(), {"species.0.wet=false", "species.1.wet=false", "wall.wet=false"});
  const Scene wet = loadScene(kScenes + "tumbler_wet.toml", o);
  const SceneSetup a = setupScene(dry), b = setupScene(wet);
  ASSERT_EQ(a.init.x, b.init.x);
  Simulation<Exec, Dry> sd(a.init, a.domain, a.walls, a.materials, 2, a.params, buildModel<Dry>(dry));
  Simulation<Exec, Wet> sw(b.init, b.domain, b.walls, b.materials, 2, b.params, buildModel<Wet>(wet));
  sd.run(1200);
  sw.run(1200);
  const auto x = state(sd), y = state(sw);
  ASSERT_EQ(x.size(), y.size());
  EXPECT_EQ(0, std::memcmp(x.data(), y.data(), x.size() * sizeof(double)));
  EXPECT_EQ(sd.rebuilds(), sw.rebuilds());
}

/// Two spheres approach slowly head-on; return the separation speed after the run.
template <class M>
double pairOutcome(const Scene& sc, double v, long steps, double& final_gap) {
  const M model = buildModel<M>(sc);
  InitialState st;
  const double R = sc.species[0].radius;
  st.x = {0.0, 0.0, 0.0, 2 * R + 1e-7, 0.0, 0.0};
  st.v = {v, 0.0, 0.0, -v, 0.0, 0.0};
  st.w.assign(6, 0.0);
  st.radius = {R, R};
  st.density = {sc.species[0].density, sc.species[0].density};
  st.species = {0, 0};
  Domain d;
  for (int k = 0; k < 3; ++k) { d.lo[k] = -0.02; d.hi[k] = 0.02; }
  SimulationParams prm = setupScene(sc).params;
  prm.gravity = {0, 0, 0};
  Simulation<Exec, M> sim(st, d, WallSet{}, materialTable(sc), int(sc.species.size()), prm, model);
  sim.run(steps);
  Checkpoint c;
  sim.save(c);
  const auto& x = c.f64["particles/x"];
  const auto& vv = c.f64["particles/v"];
  const auto& id = c.i64["particles/id"];
  const int a = id[0] == 0 ? 0 : 1, b = 1 - a;
  final_gap = (x[3 * b] - x[3 * a]) - 2 * R;
  return vv[3 * b] - vv[3 * a];
}

TEST(CohesionEngine, LiquidBridgeCapturesASlowPairThatADryPairBouncesOff) {
  const Scene wet = loadScene(kScenes + "tumbler_wet.toml", kSmall);
  const Scene dry = loadScene(kScenes + "tumbler.toml", kSmall);
  const double v = 0.002;  // m/s: far below the capillary capture speed of mm beads in water
  double gap_dry = 0, gap_wet = 0;
  const long steps = 40000;
  const double sep_dry = pairOutcome<Dry>(dry, v, steps, gap_dry);
  const double sep_wet = pairOutcome<Wet>(wet, v, steps, gap_wet);
  EXPECT_GT(sep_dry, 0.5 * v);  // dry: rebounds (Hertz-elastic at this speed, e close to 1)
  EXPECT_GT(gap_dry, 0.0);
  // wet: the bridge holds them; they end within the bridge's reach, not flying apart
  EXPECT_LT(std::abs(sep_wet), 0.1 * v);
  EXPECT_LT(gap_wet, 1e-4);
}

}  // namespace

}  // namespace t_cohesion_engine
