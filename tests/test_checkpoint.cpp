// Checkpoints: N+M steps straight and N steps, checkpoint to disk, restore into a fresh
// simulation, M steps give bitwise identical state (Serial and the default host backend, which
// is OpenMP when enabled). Corrupt and truncated checkpoint files are refused, never half-read.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "checkpoint.hpp"
#include "dem/laws/mindlin.hpp"
#include "dem/laws/thornton.hpp"
#include "scene.hpp"
#include "setup_scene.hpp"
#include "simulation.hpp"

namespace t_checkpoint {  // one namespace per file: the tests compile in unity batches

namespace {
using namespace dem;
namespace fs = std::filesystem;
using TM = Model<ThorntonNormal, MindlinTangential>;

Scene smallTumbler() {
  return loadScene(std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml",
                   {"tumbler.diameter=0.03", "tumbler.fill_fraction=0.35", "run.reorder_every=3", "run.skin=0.02"
                    });
}

template <class Sim>
std::vector<double> stateOf(const Sim& sim) {
  Checkpoint c;
  sim.save(c);
  std::vector<double> s = c.f64["particles/x"];
  for (const char* k : {"particles/v", "particles/w", "particles/f", "particles/t"})
    s.insert(s.end(), c.f64[k].begin(), c.f64[k].end());
  return s;
}

template <class Exec>
void checkBitwiseResume() {
  const Scene sc = smallTumbler();
  const SceneSetup su = setupScene(sc);
  const long N = 1500, M = 1500;
  using Sim = Simulation<Exec, TM>;
  Sim straight(su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params);
  straight.run(N + M);

  Sim first(su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params);
  first.run(N);
  Checkpoint c;
  first.save(c);
  c.scene_text = sc.text;
  const std::string path = (fs::temp_directory_path() / ("dem_ckpt_" + std::to_string(::getpid()) + ".h5")).string();
  writeCheckpoint(path, c);
  const Checkpoint back = readCheckpoint(path);
  Sim resumed(su.init, su.domain, su.walls, su.materials, int(sc.species.size()), su.params);
  resumed.restore(back);
  resumed.run(M);

  ASSERT_GT(straight.rebuilds(), first.rebuilds() + 2);  // rebuilds and reorders happened after the checkpoint
  const auto a = stateOf(straight), b = stateOf(resumed);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
  EXPECT_EQ(straight.rebuilds(), resumed.rebuilds());
  EXPECT_EQ(straight.stepCount(), resumed.stepCount());
  fs::remove(path);
}

TEST(Checkpoint, ResumeIsBitwiseIdenticalSerial) { checkBitwiseResume<Kokkos::Serial>(); }
TEST(Checkpoint, ResumeIsBitwiseIdenticalDefaultHost) { checkBitwiseResume<Kokkos::DefaultHostExecutionSpace>(); }

TEST(Checkpoint, CorruptAndTruncatedFilesAreRefused) {
  Checkpoint c;
  c.scene_text = "kind = \"tumbler\"";
  c.model = "m";
  c.f64["a"] = std::vector<double>(1000, 1.5);
  c.i64["b"] = {1, 2, 3};
  c.bytes["c"] = {7, 8, 9};
  const std::string path = (fs::temp_directory_path() / ("dem_ckpt_bad_" + std::to_string(::getpid()) + ".h5")).string();
  writeCheckpoint(path, c);
  EXPECT_EQ(readCheckpoint(path).f64["a"], c.f64["a"]);
  // Flip one byte inside the double data: the checksum must catch it.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const double v = 1.5;
  const auto pos = bytes.find(std::string(reinterpret_cast<const char*>(&v), sizeof v));
  ASSERT_NE(pos, std::string::npos);
  std::string corrupt = bytes;
  corrupt[pos + 3] ^= 0x10;
  { std::ofstream(path, std::ios::binary) << corrupt; }
  try {
    readCheckpoint(path);
    FAIL() << "corrupt checkpoint accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  { std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2); }
  EXPECT_THROW(readCheckpoint(path), std::runtime_error);
  { std::ofstream(path, std::ios::binary) << "not hdf5 at all"; }
  EXPECT_THROW(readCheckpoint(path), std::runtime_error);
  fs::remove(path);
}

}  // namespace

}  // namespace t_checkpoint
