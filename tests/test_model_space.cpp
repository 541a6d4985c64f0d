// The model space (issue 13 part 1): every (normal, tangential, cohesive effects) combination the
// registry admits runs, the refused ones are refused with their reason, and the cohesive effects
// compose: in any subset, each effect adds exactly its own force at a pair and at a wall.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dispatch.hpp"
#include "io/lammps_data.hpp"
#include "model/model_space.hpp"
#include "model_factory.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"

namespace t_model_space {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;
using namespace dem;

namespace {

const double kR = 1e-3, kL = 20e-3;

std::string tmp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dem_model_space_" + name);
  fs::create_directories(p);
  return p.string();
}

/// Three spheres of radius kR (species 1, 2, 1): a touching pair A-B approaching and sliding, and
/// C touching the wall at x = 0, moving into it and spinning, 3.9 mm from A and 5.4 mm from B.
std::string writeData(const std::string& dir) {
  LammpsData d;
  d.n_types = 2;
  d.lo = {0, 0, 0};
  d.hi = {kL, kL, kL};
  d.id = {1, 2, 3};
  d.type = {1, 2, 1};
  d.radius = {kR, kR, kR};
  d.density = {2500, 2500, 2500};
  const double h = 0.5 * kL, ov = 1e-7, a = 4.5e-3;  // the pair's contact point at x = a
  d.x = {a - kR + 0.5 * ov, h, h, a + kR - 0.5 * ov, h, h, kR - ov, h, h - 3 * kR};
  d.v = {0.01, 0.02, 0, -0.01, -0.01, 0.005, -0.01, 0.01, 0};
  d.w = {0, 0, 5, 0, 0, -3, 2, 0, 4};
  const std::string path = dir + "/three.data";
  writeLammpsData(path, d);
  return path;
}

/// A box scene with every material key (each is accepted when its effect is off) and the tables
/// of the named effects only (a table of an unnamed effect is refused).
std::string sceneText(const std::string& data, const std::string& normal, const std::string& tangential,
                      const std::vector<std::string>& effects, long steps, const std::string& rolling = "none") {
  auto named = [&](const std::string& e) { return std::find(effects.begin(), effects.end(), e) != effects.end(); };
  std::string list;
  for (const auto& e : effects) list += (list.empty() ? "\"" : ", \"") + e + "\"";
  std::string s = "kind = \"box\"\n[initial]\nlammps_data = \"" + data + "\"\n[box]\nperiodic = [false, true, true]\n" +
                  "steps = " + std::to_string(steps) + "\n[run]\ngravity = [0.0, 0.0, 0.0]\nmax_impact_speed = 0.5\n";
  for (int k = 0; k < 2; ++k)
    s += "[[species]]\nname = \"s" + std::to_string(k) +
         "\"\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\nfriction = 0.4\nyield_stress = 5e6\n"
         "surface_energy = 0.05\nhamaker = 6.5e-20\ncontact_angle_deg = 10\nrolling_friction = 0.05\ncharge = " +
         std::string(k == 0 ? "2e-12" : "-1e-12") + "\n";
  s += "[wall]\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\nfriction = 0.4\nyield_stress = 5e6\n"
       "surface_energy = 0.05\nhamaker = 1e-19\nwet = true\nrolling_friction = 0.05\n";
  s += "[model]\nnormal = \"" + normal + "\"\ntangential = \"" + tangential + "\"\ncohesion = [" + list +
       "]\nrolling = \"" + rolling + "\"\n";
  if (named("capillary")) s += "[capillary]\nsurface_tension = 0.072\n";
  if (named("lubrication")) s += "[lubrication]\nviscosity = 0.05\n";
  if (named("van_der_waals")) s += "[van_der_waals]\ncutoff = 1e-5\n";
  if (named("coulomb")) s += "[coulomb]\ncutoff = 6e-3\n";
  return s;
}

std::vector<std::string> subset(unsigned mask) {
  std::vector<std::string> e;
  for (size_t k = 0; k < cohesiveEffects().size(); ++k)
    if (mask & (1u << k)) e.push_back(cohesiveEffects()[k].name);
  return e;
}
std::string joined(const std::vector<std::string>& e) {
  std::string s;
  for (const auto& x : e) s += "+" + x;
  return s;
}

}  // namespace

// Every admitted (normal, tangential) pair with every subset of the effects runs 30 steps of a
// three-sphere box (a pair in contact, a sphere on a wall) and reports its model by name, each
// with one of the rolling laws in turn; the refused combinations are refused by the parser with
// the law's reason, never by a list.
class EveryCombination : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryCombination, RunsAShortSceneOrIsRefusedWithItsReason) {
  const std::string normal = GetParam();
  const std::string dir = tmp("runs_" + normal);
  const std::string data = writeData(dir);
  int ran = 0, refused = 0;
  for (const LawInfo& t : tangentialLaws())
    for (unsigned mask = 0; mask < (1u << cohesiveEffects().size()); ++mask) {
      const std::vector<std::string> eff = subset(mask);
      const std::string rolling = rollingLaws()[(mask + size_t(ran)) % rollingLaws().size()].name;
      const std::string label =
          normal + "+" + t.name + joined(eff) + (rolling == "none" ? "" : "+rolling=" + rolling);
      SCOPED_TRACE(label);
      const std::string text = sceneText(data, normal, t.name, eff, 30, rolling);
      const std::string why = refusal(normal, t.name, eff);
      if (!why.empty()) {
        try {
          parseScene(text, label + ".toml");
          ADD_FAILURE() << "not refused";
        } catch (const SceneError& e) {
          EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("model."), std::string::npos) << e.what();  // the key
        }
        ++refused;
        continue;
      }
      const Scene sc = parseScene(text, label + ".toml");
      RunOptions opt;
      opt.out_dir = dir + "/" + std::to_string(mask) + "_" + t.name;
      opt.force = true;
      opt.quiet = true;
      opt.backend = defaultBackend();  // Serial in a Serial-only build
      ASSERT_NO_THROW(runScene(sc, opt));
      std::ifstream in(opt.out_dir + "/summary.json");
      const auto j = nlohmann::json::parse(in);
      EXPECT_EQ(j["model"].get<std::string>(), label);
      EXPECT_EQ(j["steps"].get<long>(), 30);
      ++ran;
    }
  EXPECT_GT(ran, 0);
  // thornton_yin admits thornton_ning only; van_der_waals does not run with thornton_ning.
  const int n_eff = 1 << cohesiveEffects().size();
  if (normal == "thornton_ning") EXPECT_EQ(refused, 4 * n_eff / 2);  // 4 tangential laws x the subsets with vdW
  else EXPECT_EQ(refused, n_eff);                                     // thornton_yin x every subset
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(ModelSpace, EveryCombination, ::testing::ValuesIn(lawNames(normalLaws())),
                         [](const auto& info) { return info.param; });

// The effects compose: with Thornton + Mindlin, the force and torque each effect adds alone (its
// set minus the empty set) add up, to rounding, to what any subset adds, on the pair A-B and on
// C at the wall; and every effect adds something where it acts (coulomb has no wall image).
TEST(ModelSpace, EffectsAddUpInEverySubsetAtAPairAndAtAWall) {
  using Exec = Kokkos::DefaultHostExecutionSpace;
  using M = Model<ThorntonNormal, MindlinTangential>;
  const std::string dir = tmp("additive");
  const unsigned all = (1u << cohesiveEffects().size()) - 1;
  const Scene sc = parseScene(sceneText(writeData(dir), "thornton", "mindlin", subset(all), 1), "additive.toml");
  const SceneSetup su = setupScene(sc);
  const CohesionSet full = buildCohesion(sc);
  ASSERT_EQ(full.mask, all);
  // Force and torque on each particle after the constructor's force pass, by gid.
  auto loads = [&](unsigned mask) {
    CohesionSet cs = full;
    cs.mask = mask;
    Simulation<Exec, M> sim(su.init, su.domain, su.walls, su.materials, 2, su.params, buildModel<M>(sc), cs);
    const auto& p = sim.particles();
    auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.f);
    auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.t);
    auto g = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
    std::vector<double> out(18);
    for (index_t i = 0; i < p.n; ++i)
      for (int d = 0; d < 3; ++d) {
        out[size_t(6 * g(i) + d)] = double(f(i, d));
        out[size_t(6 * g(i) + 3 + d)] = double(t(i, d));
      }
    return out;
  };
  const std::vector<double> dry = loads(0);
  std::vector<std::vector<double>> alone(cohesiveEffects().size());
  double scale = 0;
  for (size_t k = 0; k < alone.size(); ++k) {
    alone[k] = loads(1u << k);
    for (size_t q = 0; q < 18; ++q) {
      alone[k][q] -= dry[q];
      scale = std::max(scale, std::abs(alone[k][q]) + std::abs(dry[q]));
    }
    const std::string name = cohesiveEffects()[k].name;
    auto mag = [&](size_t first) { return std::hypot(alone[k][first], alone[k][first + 1], alone[k][first + 2]); };
    EXPECT_GT(mag(0), 0.0) << name << " adds nothing at the pair";
    // C: the wall for capillary, lubrication and van der Waals; coulomb has no wall image, and
    // acts on C through A and B (inside its 6 mm cut-off)
    EXPECT_GT(mag(12), 0.0) << name << " adds nothing on C";
  }
  for (unsigned mask = 1; mask <= all; ++mask) {
    const std::vector<double> got = loads(mask);
    for (size_t q = 0; q < 18; ++q) {
      double sum = dry[q];
      for (size_t k = 0; k < alone.size(); ++k)
        if (mask & (1u << k)) sum += alone[k][q];
      // rounding only: the parts are summed in another order (64 ulp of the force scale)
      EXPECT_NEAR(got[q], sum, 64 * double(std::numeric_limits<real>::epsilon()) * scale)
          << "subset " << joined(subset(mask)) << ", component " << q;
    }
  }
  fs::remove_all(dir);
}

// The contract the kernels' early exits rely on (include/dem/law_contract.hpp): out of contact
// beyond its range an effect gives nothing and leaves its default history, whatever the history
// was; with range 0 at a wall it gives nothing there even in contact. Every effect, every pair of
// the test scene's species and the wall, a bridge-like history filled with ones.
TEST(ModelSpace, BeyondItsRangeEveryEffectGivesNothingAndForgetsItsHistory) {
  const std::string dir = tmp("range");
  const unsigned all = (1u << cohesiveEffects().size()) - 1;
  const Scene sc = parseScene(sceneText(writeData(dir), "thornton", "mindlin", subset(all), 1), "range.toml");
  CohesionSet::Parts parts = buildCohesion(sc).parts;  // every effect with the scene's parameters
  const int n_species = int(sc.species.size());
  int checked = 0;
  applyToEffects(parts, [&](const auto& law) {
    using H = typename std::decay_t<decltype(law)>::History;
    int acting = 0;
    for (int si = 0; si < n_species; ++si)
      for (int sj = si; sj <= n_species; ++sj) {
        const bool wall = sj == n_species;
        const real Rj = wall ? real(0) : real(kR);
        const real range = law.range(si, sj, real(kR), Rj);
        ContactState c;
        c.n = {real(1), real(0), real(0)};
        c.overlap_rate = real(-0.01);
        c.vt = {real(0), real(0.01), real(0)};
        c.R_star = wall ? real(kR) : real(0.5 * kR);
        c.m_star = real(1e-5);
        c.dt = real(1e-6);
        std::vector<real> gaps{real(-1e-7), real(1e-9), real(1e-4)};  // range 0: never, not even in contact
        if (range > real(0)) {
          ++acting;
          gaps = {range * real(1.000002), range * real(1.5), real(3) * range + real(1e-6)};
        }
        for (const real S : gaps) {
          c.overlap = -S;
          H h{};
          std::memset(static_cast<void*>(&h), 0x3f, sizeof(H));  // a history in use (a formed bridge)
          const ContactForce f = law.force(si, sj, real(kR), Rj, c, h);
          EXPECT_EQ(f.Fn, real(0)) << law.name << " (" << si << ", " << sj << ") at S = " << S << ", range " << range;
          EXPECT_EQ(norm(f.Ft), real(0)) << law.name << " (" << si << ", " << sj << ") at S = " << S;
          if constexpr (!std::is_empty_v<H>) {
            const H d{};
            EXPECT_EQ(0, std::memcmp(static_cast<const void*>(&h), static_cast<const void*>(&d), sizeof(H)))
                << law.name << " (" << si << ", " << sj << ") keeps its history at S = " << S;
          }
        }
      }
    EXPECT_GT(acting, 0) << law.name << " has no range at any pair of the scene: the test would prove nothing";
    ++checked;
  });
  EXPECT_EQ(checked, int(cohesiveEffects().size()));
  fs::remove_all(dir);
}

// A Scene built in code (not through the parser) that names a refused combination is refused
// by runScene with the same reason, before any work.
TEST(ModelSpace, RunSceneRefusesWhatTheRegistryRefuses) {
  const std::string dir = tmp("refuse");
  Scene sc = parseScene(sceneText(writeData(dir), "hertz", "mindlin", {}, 1), "refuse.toml");
  sc.tangential = "thornton_yin";
  RunOptions opt;
  opt.out_dir = dir + "/out";
  opt.quiet = true;
  try {
    runScene(sc, opt);
    ADD_FAILURE() << "hertz + thornton_yin ran";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("requires model.normal = \"thornton_ning\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pull-off"), std::string::npos) << e.what();  // the law's reason
  }
  sc.normal = "thornton_ning";
  sc.tangential = "mindlin";
  sc.cohesion.van_der_waals = true;
  EXPECT_THROW(runScene(sc, opt), SceneError);
  fs::remove_all(dir);
}

// model.rolling: a name from the registry, and the rolling keys it needs, refused with file, key
// and what is allowed.
TEST(ModelSpace, RollingKeysAreCheckedLikeEveryOther) {
  const std::string dir = tmp("rolling_keys");
  const std::string data = writeData(dir);
  const std::string ok = sceneText(data, "hertz", "mindlin", {}, 1, "epsd");
  const Scene s = parseScene(ok, "ok.toml");
  EXPECT_EQ(s.rolling, "epsd");
  EXPECT_EQ(s.species[0].rolling_friction, 0.05);
  EXPECT_EQ(s.species[0].rolling_damping, 0.3);  // the default
  EXPECT_EQ(s.wall.rolling_friction, 0.05);
  auto refused = [&](const std::string& text, const std::vector<std::string>& words) {
    try {
      parseScene(text, "bad.toml");
      ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
      for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  std::string bad = ok;
  bad.replace(bad.find("rolling = \"epsd\""), 16, "rolling = \"viscous\"");
  refused(bad, {"bad.toml", "model.rolling", "\"none\"", "\"constant_torque\"", "\"epsd\""});
  bad = ok;
  while (bad.find("rolling_friction = 0.05\n") != std::string::npos)
    bad.erase(bad.find("rolling_friction = 0.05\n"), 24);
  refused(bad, {"rolling_friction", "model.rolling = \"epsd\""});
  bad = ok;
  bad.replace(bad.find("rolling_friction = 0.05"), 23, "rolling_friction = 1.5");
  refused(bad, {"rolling_friction", "1.5"});
  fs::remove_all(dir);
}

}  // namespace t_model_space
