// The same run on 1, 2 and 3 processes (issue 16): `mpirun -np N dem run` of a tumbler with
// Thornton's plastic history and Mindlin's tangential history, cut through the bed, must end in
// bitwise the same state as the run without mpirun (x, v, omega, f, t, every history word, the
// lists, all in id order), and so must a run stopped on 2 ranks and resumed on 3. On failure the
// message names the first snapshot (step) and field that differ. Runs only where this build has
// MPI (DEM_ENABLE_MPI: the openmp preset) and mpirun is installed; ranks oversubscribe the cores
// (CI has 2) and run as root where needed (OMPI_ALLOW_RUN_AS_ROOT).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "checkpoint.hpp"
#include "checkpoint_compare.hpp"
#include "output/snapshot_writer.hpp"
#include "nlohmann/json.hpp"
#include "parallel/comm.hpp"
#include "test_util.hpp"

namespace t_mpi_ranks {  // one namespace per file: the tests compile in unity batches

namespace {
namespace fs = std::filesystem;
using dem::test::firstDifference;

const std::string kScene = std::string(DEM_SOURCE_DIR) + "/scenes/tumbler.toml";
// ~440 particles, 0.06 rev: ~16 000 steps, > 100 rebuilds; a checkpoint at the end.
const std::string kSets =
    " --set tumbler.diameter=0.03 --set tumbler.fill_fraction=0.35 --set run.snapshot_interval=0.01"
    " --set run.series_interval=0.01 --set run.checkpoint_interval=0.02 --set tumbler.revolutions=";

bool haveMpirun() { return dem::mpiCompiled() && std::system("command -v mpirun > /dev/null 2>&1") == 0; }

std::string dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dem_mpi_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

/// `dem args` on `ranks` processes (0: without mpirun), Serial backend; the output must exist.
void run(int ranks, const std::string& args, const std::string& out) {
  const std::string mpi = ranks == 0 ? "" :
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
      "mpirun --oversubscribe -np " + std::to_string(ranks) + " ";
  const std::string cmd = mpi + std::string(DEM_BINARY) + " run " + args + " --backend serial --quiet --out " + out;
  const std::string log = out + ".log";
  const int st = std::system((cmd + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(WEXITSTATUS(st), 0) << cmd << "\n" << text;
}

/// "" when the two runs agree bit for bit, else the first snapshot (step) and field that differ,
/// then the end state's first difference (the checkpoint at the last step).
std::string firstDivergence(const std::string& a, const std::string& b) {
  const int na = dem::readSnapshotCount(a + "/particles.h5"), nb = dem::readSnapshotCount(b + "/particles.h5");
  if (na != nb) return "snapshot counts " + std::to_string(na) + " vs " + std::to_string(nb);
  for (int k = 0; k < na; ++k) {
    const auto sa = dem::readSnapshot(a + "/particles.h5", k), sb = dem::readSnapshot(b + "/particles.h5", k);
    const std::pair<const char*, bool> fields[] = {{"x", sa.x == sb.x}, {"v", sa.v == sb.v}, {"w", sa.w == sb.w},
                                                    {"id", sa.id == sb.id}};
    for (const auto& [name, same] : fields)
      if (!same) return "snapshot " + std::to_string(k) + " (step " + std::to_string(sa.step) + "): " + name;
  }
  const std::string end = firstDifference(dem::readCheckpoint(a + "/checkpoint.h5"), dem::readCheckpoint(b + "/checkpoint.h5"));
  return end.empty() ? "" : "the end state: " + end;
}

nlohmann::json summary(const std::string& out) {
  std::ifstream in(out + "/summary.json");
  return nlohmann::json::parse(in);
}

TEST(MpiRanks, ATumblerIsBitwiseTheSameOnOneTwoAndThreeRanks) {
  if (!haveMpirun()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  const std::string ref = dir("ref");
  run(0, kScene + kSets + "0.06", ref);
  const auto js = summary(ref);
  EXPECT_GT(js["neighbour_rebuilds"].get<long>(), 100);
  EXPECT_GT(js["final_contacts"].get<long>(), 100);
  EXPECT_FALSE(js.contains("decomposition"));
  // Cut across the flow (x): the cuts go through the bed, so particles cross them all the time.
  for (const int np : {1, 2, 3}) {
    const std::string out = dir("np" + std::to_string(np));
    run(np, kScene + kSets + "0.06 --slab-axis x", out);
    EXPECT_EQ(firstDivergence(ref, out), "") << np << " ranks";
    const auto j = summary(out);
    ASSERT_TRUE(j.contains("decomposition"));
    EXPECT_EQ(j["decomposition"]["ranks"].get<int>(), np);
    long owned = 0;
    for (const auto& o : j["decomposition"]["owned"]) {
      EXPECT_GT(o.get<long>(), 0);
      owned += o.get<long>();
    }
    EXPECT_EQ(owned, js["particles"].get<long>());
    if (np > 1) {
      for (const auto& g : j["decomposition"]["ghosts"]) EXPECT_GT(g.get<long>(), 0);
    }
    // the global figures, summed over the ranks: exactly the one-process run's
    for (const char* k : {"final_contacts", "final_listed_pairs", "final_interacting_pairs", "neighbour_rebuilds",
                          "final_drum_torque_Nm", "final_intensity_of_segregation", "final_kinetic_energy"})
      EXPECT_EQ(j[k], js[k]) << k << " on " << np << " ranks";
  }
}

TEST(MpiRanks, ACheckpointFromTwoRanksResumesOnThreeAsTheOneProcessRun) {
  if (!haveMpirun()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  const std::string ref = dir("resume_ref"), two = dir("two"), three = dir("three");
  run(0, kScene + kSets + "0.04", ref);
  run(2, kScene + kSets + "0.02 --slab-axis x", two);
  run(3, "--resume " + two + "/checkpoint.h5 --set tumbler.revolutions=0.04 --slab-axis x", three);
  EXPECT_EQ(firstDifference(dem::readCheckpoint(ref + "/checkpoint.h5"), dem::readCheckpoint(three + "/checkpoint.h5")), "");
}

TEST(MpiRanks, AnEmptyRankAndCutsAlongTheDrumAxisChangeNothing) {
  if (!haveMpirun()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  const std::string ref = dir("empty_ref"), even = dir("even"), axis = dir("axis");
  run(0, kScene + kSets + "0.02", ref);
  // even cuts along y: the top third of the drum holds no particle, its rank owns none
  run(3, kScene + kSets + "0.02 --slab-axis y --cuts even", even);
  EXPECT_EQ(firstDivergence(ref, even), "");
  const auto j = summary(even);
  EXPECT_EQ(j["decomposition"]["owned"][2].get<long>(), 0);
  // along the periodic drum axis: slabs thinner than the halo, every particle a ghost somewhere
  run(2, kScene + kSets + "0.02 --slab-axis z", axis);
  EXPECT_EQ(firstDivergence(ref, axis), "");
}

TEST(MpiRanks, SigtermStopsEveryRankWithOneCheckpointThatResumesOnOneProcess) {
  if (!haveMpirun()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  // Two ranks, a run far longer than the test: SIGTERM to mpirun once the run is stepping (a few
  // series rows written). mpirun passes the signal to both ranks; they agree on one step, write
  // one checkpoint and stop. (mpirun's own exit status after a signal is its own, not 130.)
  const std::string sig = dir("sigterm"), resumed = dir("sigterm_resumed"), ref = dir("sigterm_ref");
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " + std::string(DEM_BINARY) +
      " run " + kScene + kSets + "2 --set run.series_interval=0.002 --slab-axis x --backend serial --quiet --out " + sig +
      " > " + sig + ".log 2>&1 & pid=$!; "
      "for k in $(seq 600); do [ $(cat " + sig + "/series.csv 2>/dev/null | wc -l) -gt 4 ] && break; sleep 0.1; done; "
      "kill -TERM $pid; wait $pid";
  std::system(cmd.c_str());
  std::ifstream in(sig + ".log");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(text.find("stopped by signal 15"), std::string::npos) << text;
  ASSERT_TRUE(fs::exists(sig + "/checkpoint.h5")) << text;
  const long stopped = long(dem::readCheckpoint(sig + "/checkpoint.h5").step);
  // On from there without mpirun, to 0.1 rev; the same as never stopping.
  run(0, "--resume " + sig + "/checkpoint.h5 --set tumbler.revolutions=0.1", resumed);
  run(0, kScene + kSets + "0.1", ref);
  const auto a = dem::readCheckpoint(ref + "/checkpoint.h5");
  EXPECT_LT(stopped, long(a.step)) << "the signal came after the compared end";
  EXPECT_EQ(firstDifference(a, dem::readCheckpoint(resumed + "/checkpoint.h5")), "");
}

TEST(MpiRanks, ScenesThatRunOnOneProcessOnlySaySo) {
  if (!haveMpirun()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  const std::string out = dir("impact");
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " +
                          std::string(DEM_BINARY) + " run " + DEM_SOURCE_DIR + "/scenes/impact_spheres.toml --quiet --out " +
                          out + " > " + out + ".log 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream in(out + ".log");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(WEXITSTATUS(st), 0);
  EXPECT_NE(text.find("runs on one process"), std::string::npos) << text;
}

}  // namespace
}  // namespace t_mpi_ranks
