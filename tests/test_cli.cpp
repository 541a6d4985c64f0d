// End-to-end tests through the `dem` binary: every scene runs (shortened) and its summary is
// sane; Serial and OpenMP at 1 and 2 threads give bitwise identical state; bad input gives the
// promised errors and exit codes; an existing run directory is not overwritten without --force.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <Kokkos_Core.hpp>

#include "checkpoint.hpp"
#include "io/lammps_data.hpp"
#include "model/model_space.hpp"
#include "output/snapshot_writer.hpp"

namespace t_cli {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;

namespace {

struct Result {
  int rc;
  std::string output;
};

Result runDem(const std::string& args) {
  const std::string log = (fs::temp_directory_path() / ("dem_cli_" + std::to_string(::getpid()) + ".log")).string();
  const std::string cmd = std::string("OMP_PROC_BIND=false OMP_WAIT_POLICY=passive ") + DEM_BINARY + " " + args + " > " + log + " 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WEXITSTATUS(st), ss.str()};
}

std::string tmpDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dem_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

/// Whether this build runs --backend serial (the asan and float presets compile the drivers for
/// OpenMP only: DEM_SERIAL_DISPATCH=OFF).
bool hasSerial() {
  static const bool has = runDem("info").output.find("backends: serial") != std::string::npos;
  return has;
}
/// One thread: Serial, or OpenMP on one thread where the build has no Serial drivers.
std::string oneThread() { return hasSerial() ? "--backend serial" : "--backend openmp --threads 1"; }

nlohmann::json summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

const std::string kScenes = std::string(DEM_SOURCE_DIR) + "/scenes/";

TEST(Cli, InfoListsBackendsAndPhysics) {
  const Result r = runDem("info");
  ASSERT_EQ(r.rc, 0) << r.output;
  // The Kokkos this build links: 3.4.1 in CI, 4.x from a source tree (docs/backends.md).
  const std::string kokkos = "Kokkos " + std::to_string(KOKKOS_VERSION / 10000) + "." +
                             std::to_string(KOKKOS_VERSION / 100 % 100) + "." + std::to_string(KOKKOS_VERSION % 100);
  EXPECT_NE(r.output.find(kokkos + "\n"), std::string::npos) << r.output;
  // Serial is in every build: as a backend, or (DEM_SERIAL_DISPATCH=OFF) named as left out.
  EXPECT_NE(r.output.find("serial"), std::string::npos);
  // The model space, from the registry: every law by its name, and the count of combinations that run.
  EXPECT_NE(r.output.find("model space"), std::string::npos) << r.output;
  long runs = 0;
  for (const auto& n : dem::normalLaws())
    for (const auto& t : dem::tangentialLaws()) {
      EXPECT_NE(r.output.find("\"" + n.name + "\""), std::string::npos) << n.name;
      EXPECT_NE(r.output.find("\"" + t.name + "\""), std::string::npos) << t.name;
      const size_t ne = dem::cohesiveEffects().size();
      for (unsigned m = 0; m < (1u << ne); ++m) {
        std::vector<std::string> e;
        for (size_t k = 0; k < ne; ++k)
          if (m & (1u << k)) e.push_back(dem::cohesiveEffects()[k].name);
        runs += dem::refusal(n.name, t.name, e).empty();
      }
    }
  for (const auto& c : dem::cohesiveEffects()) EXPECT_NE(r.output.find("\"" + c.name + "\""), std::string::npos) << c.name;
  EXPECT_GT(runs, 100);  // 3 normal x 4 tangential laws (10 admitted pairs) x 16 subsets, less the refused
  EXPECT_NE(r.output.find(std::to_string(runs) + " combinations of the cohesive effects run"), std::string::npos) << r.output;
}

TEST(Cli, EverySceneRunsAndItsSummaryIsSane) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kScenes)) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    const std::string name = e.path().stem().string();
    const std::string out = tmpDir("smoke_" + name);
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const bool tumbler = ss.str().find("kind = \"tumbler\"") != std::string::npos;
    const bool box = ss.str().find("kind = \"box\"") != std::string::npos;
    const std::string extra = tumbler ? " --set tumbler.revolutions=0.004" : "";
    const Result r = runDem("run " + e.path().string() + " --quiet --out " + out + extra);
    ASSERT_EQ(r.rc, 0) << name << ": " << r.output;
    const auto j = summary(out);
    // Every run leaves its final state as a LAMMPS data file and lists it.
    EXPECT_EQ(j["files"]["final_data"], "final.data") << name;
    EXPECT_TRUE(fs::exists(out + "/final.data")) << name;
    if (tumbler || box) {
      EXPECT_GT(j["timing"]["steps"].get<long>(), 0) << name;
      EXPECT_GT(j["timing"]["loop_seconds"].get<double>(), 0.0) << name;
      EXPECT_GE(j["final_listed_pairs"].get<long>(), j["final_contacts"].get<long>()) << name;
    }
    if (box) {
      EXPECT_GT(j["particles"].get<int>(), 100) << name;
      EXPECT_GT(j["final_contacts"].get<int>(), 0) << name;
      EXPECT_TRUE(std::isfinite(j["kinetic_energy"]["translational"].get<double>())) << name;
      EXPECT_GE(dem::readSnapshotCount(out + "/particles.h5"), 2) << name;
    } else if (tumbler) {
      EXPECT_GT(j["particles"].get<int>(), 100) << name;
      EXPECT_GT(j["final_contacts"].get<int>(), 0) << name;
      EXPECT_TRUE(std::isfinite(j["final_kinetic_energy"].get<double>())) << name;
      EXPECT_TRUE(fs::exists(out + "/drum.png")) << name;
      EXPECT_TRUE(fs::exists(out + "/segregation.png")) << name;
      EXPECT_TRUE(fs::exists(out + "/particles.xdmf")) << name;
      EXPECT_GE(dem::readSnapshotCount(out + "/particles.h5"), 2) << name;
    } else if (name.find("capture") != std::string::npos) {
      // Below the adhesive capture velocity the particle must stay on the wall.
      EXPECT_FALSE(j["separated"].get<bool>()) << name;
      EXPECT_GT(j["max_overlap"].get<double>(), 0.0) << name;
    } else {
      EXPECT_TRUE(j["separated"].get<bool>()) << name;
      const double e_n = j["restitution_normal"].get<double>();
      EXPECT_GT(e_n, 0.0) << name;
      EXPECT_LE(e_n, 1.0 + 1e-3) << name;  // no energy gain from any law
      EXPECT_GT(j["contact_duration"].get<double>(), 0.0) << name;
      EXPECT_GT(j["max_overlap"].get<double>(), 0.0) << name;
      EXPECT_GT(j["max_normal_force"].get<double>(), 0.0) << name;
    }
  }
  EXPECT_GE(n, 5);
}

/// Final snapshot of a shortened default tumbler run with the given backend flags.
dem::SnapshotRecord finalState(const std::string& flags, const std::string& name, int reorder_every = 3) {
  const std::string out = tmpDir(name);
  const Result r = runDem("run " + kScenes + "tumbler.toml --quiet --out " + out +
                          " --set tumbler.revolutions=0.008 --set run.reorder_every=" + std::to_string(reorder_every) +
                          " " + flags);
  EXPECT_EQ(r.rc, 0) << r.output;
  const int k = dem::readSnapshotCount(out + "/particles.h5");
  return dem::readSnapshot(out + "/particles.h5", k - 1);
}

void expectBitwiseEqual(const dem::SnapshotRecord& a, const dem::SnapshotRecord& b, const std::string& what) {
  ASSERT_EQ(a.n(), b.n()) << what;
  EXPECT_EQ(a.step, b.step) << what;
  EXPECT_EQ(0, std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(double))) << what << ": positions differ";
  EXPECT_EQ(0, std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(double))) << what << ": velocities differ";
  EXPECT_EQ(0, std::memcmp(a.w.data(), b.w.data(), a.w.size() * sizeof(double))) << what << ": spins differ";
  EXPECT_EQ(a.id, b.id) << what << ": particle order differs";
}

TEST(Cli, SerialAndTheParallelBackendOnOneAndTwoThreadsAreBitwiseIdentical) {
  // The reference: Serial, or OpenMP on one thread in a build without the Serial drivers. The
  // parallel backend: OpenMP, or Threads in the `threads` preset (each is checked where compiled).
  const auto ref = finalState(oneThread(), "bitwise_ref");
  // The run must actually have moved (so equality is not trivial).
  const auto initial = dem::readSnapshot(
      (fs::temp_directory_path() / ("dem_cli_" + std::to_string(::getpid())) / "bitwise_ref/particles.h5").string(), 0);
  ASSERT_NE(0, std::memcmp(ref.v.data(), initial.v.data(), ref.v.size() * sizeof(double)));
  const std::string info = runDem("info").output;
  const std::string backends = info.substr(0, info.find('\n', info.find("backends:")));
  int checked = 0;
  for (const std::string par : {"openmp", "threads"}) {
    if (backends.find(" " + par) == std::string::npos) continue;
    ++checked;
    if (hasSerial()) expectBitwiseEqual(ref, finalState("--backend " + par + " --threads 1", "bitwise_" + par + "1"), "serial vs " + par + "(1)");
    expectBitwiseEqual(ref, finalState("--backend " + par + " --threads 2", "bitwise_" + par + "2"),
                       (hasSerial() ? "serial vs " : par + "(1) vs ") + par + "(2)");
  }
  if (checked == 0) GTEST_SKIP() << "no parallel backend (a Serial-only build)";
}

TEST(Cli, OutputsDoNotDependOnHowTheParticlesAreStored) {
  // Reordering at every rebuild, every third, or never after the start stores the particles in
  // different orders (tests/test_storage_order.cpp checks that the orders differ and the states
  // agree): the snapshots and final.data, written in id order, must be the same bytes.
  const auto ref = finalState(oneThread(), "order_ref", 3);
  const auto tmp = fs::temp_directory_path() / ("dem_cli_" + std::to_string(::getpid()));
  const auto bytes = [&](const std::string& run) {
    std::ifstream in(tmp / run / "final.data", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const int k : {1, 0}) {
    const std::string name = "order_" + std::to_string(k);
    const auto got = finalState(oneThread(), name, k);
    expectBitwiseEqual(ref, got, "reorder_every 3 vs " + std::to_string(k));
    EXPECT_EQ(ref.id, got.id);
    EXPECT_FALSE(bytes("order_ref").empty());
    EXPECT_EQ(bytes("order_ref"), bytes(name)) << "final.data, reorder_every 3 vs " << k;
  }
}

TEST(Cli, BadSceneIsRefusedWithFileKeyAndExitCode2) {
  const std::string bad = std::string(DEM_TEST_DATA_DIR) + "/bad_scenes/negative_rpm.toml";
  const Result r = runDem("run " + bad + " --out " + tmpDir("bad"));
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find("negative_rpm.toml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tumbler.rpm"), std::string::npos) << r.output;
  const Result o = runDem("run " + kScenes + "tumbler.toml --set tumbler.nonsense=1 --out " + tmpDir("bad2"));
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("tumbler.nonsense"), std::string::npos) << o.output;
}

TEST(Cli, UnsafeTimeStepIsRefusedBeforeTheRunWithTheSafeValue) {
  const std::string out = tmpDir("unsafe_dt");
  const Result r = runDem("run " + kScenes + "tumbler.toml --set run.dt_fraction=0.9 --set run.max_impact_speed=5 --out " + out);
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find("run.dt_fraction"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Safe: run.dt_fraction <="), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/particles.h5"));  // refused before anything was written
}

TEST(Cli, ExistingRunDirectoryNeedsForce) {
  const std::string out = tmpDir("force");
  const std::string scene = kScenes + "impact_plane_elastic.toml";
  ASSERT_EQ(runDem("run " + scene + " --quiet --out " + out).rc, 0);
  const Result again = runDem("run " + scene + " --quiet --out " + out);
  EXPECT_NE(again.rc, 0);
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(runDem("run " + scene + " --quiet --force --out " + out).rc, 0);
}

}  // namespace

namespace {

/// Start `dem args...` as a child; return its pid.
pid_t spawnDem(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(DEM_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int fd = open("/dev/null", O_WRONLY);
    dup2(fd, 2);
    execv(DEM_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

TEST(Cli, SigtermWritesACheckpointAndResumeIsBitwiseIdentical) {
  // One thread each: the test runs beside others on 2 cores, and oversubscribed OpenMP crawls.
  const std::vector<std::string> common = {"run", kScenes + "tumbler.toml", "--quiet", "--threads", "1", "--set",
                                           "tumbler.revolutions=0.015", "--set", "run.snapshot_interval=0"};
  const std::string straight = tmpDir("sig_straight"), stopped = tmpDir("sig_stopped"), resumed = tmpDir("sig_resumed");
  {
    auto a = common;
    a.insert(a.end(), {"--out", straight});
    int st = 0;
    waitpid(spawnDem(a), &st, 0);
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  }
  auto a = common;
  a.insert(a.end(), {"--out", stopped});
  const pid_t pid = spawnDem(a);
  // Signal it mid-run: once its first snapshot is on disk, plus a little.
  for (int k = 0; k < 600 && !fs::exists(stopped + "/particles.h5"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  if (WEXITSTATUS(st) == 0) GTEST_SKIP() << "the run finished before the signal arrived (machine too fast)";
  ASSERT_EQ(WEXITSTATUS(st), 130);
  ASSERT_TRUE(fs::exists(stopped + "/checkpoint.h5"));
  const Result r = runDem("run --resume " + stopped + "/checkpoint.h5 --quiet --out " + resumed);
  ASSERT_EQ(r.rc, 0) << r.output;
  const auto x = dem::readSnapshot(straight + "/particles.h5", dem::readSnapshotCount(straight + "/particles.h5") - 1);
  const auto y = dem::readSnapshot(resumed + "/particles.h5", dem::readSnapshotCount(resumed + "/particles.h5") - 1);
  expectBitwiseEqual(x, y, "straight vs SIGTERM + resume");
}

TEST(Cli, SigkilledRunLeavesEveryListedSnapshotReadable) {
  const std::string out = tmpDir("sigkill");
  const pid_t pid = spawnDem({"run", kScenes + "tumbler.toml", "--quiet", "--threads", "1", "--out", out, "--set",
                              "tumbler.revolutions=0.05", "--set", "run.snapshot_interval=0.0005"});
  for (int k = 0; k < 600 && !fs::exists(out + "/particles.h5"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(fs::exists(out + "/particles.h5"));
  const int n = dem::readSnapshotCount(out + "/particles.h5");
  EXPECT_GE(n, 1);
  for (int k = 0; k < n; ++k) EXPECT_GT(dem::readSnapshot(out + "/particles.h5", k).n(), 100) << "snapshot " << k;
}

}  // namespace

// --- LAMMPS data files: kind = "box", tumbler from a data file, final.data ---

namespace {

/// Two spheres of radius r, density rho, at x1 and x2 (y = z = mid-box), velocities vx1, vx2.
dem::LammpsData pair(double L, double r, double x1, double x2, double vx1, double vx2) {
  dem::LammpsData d;
  d.n_types = 1;
  d.lo = {0, 0, 0};
  d.hi = {L, L, L};
  d.id = {10, 20};
  d.type = {1, 1};
  d.radius = {r, r};
  d.density = {2500, 2500};
  d.x = {x1, 0.5 * L, 0.5 * L, x2, 0.5 * L, 0.5 * L};
  d.v = {vx1, 0, 0, vx2, 0, 0};
  d.w.assign(6, 0.0);
  return d;
}

std::string boxScene(const std::string& periodic, long steps, const std::string& extra_run) {
  return "kind = \"box\"\n[initial]\nlammps_data = \"pair.data\"\n[box]\nperiodic = " + periodic +
         "\nsteps = " + std::to_string(steps) + "\n[run]\ngravity = [0.0, 0.0, 0.0]\n" + extra_run +
         "\n[[species]]\nname = \"soft\"\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\nfriction = 0.0\n"
         "[wall]\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\nfriction = 0.0\n"
         "[model]\nnormal = \"hertz\"\ntangential = \"none\"\n";
}

/// Scene file + data file in a fresh directory; returns the scene path.
std::string writeCase(const std::string& name, const std::string& scene, const dem::LammpsData& d,
                      const std::string& data_name = "pair.data") {
  const std::string dir = tmpDir(name + "_in");
  fs::create_directories(dir);
  dem::writeLammpsData(dir + "/" + data_name, d);
  std::ofstream(dir + "/scene.toml") << scene;
  return dir + "/scene.toml";
}

TEST(CliData, PeriodicBoxRunsAndReportsTimingAndFinalData) {
  const double L = 8e-3, r = 1e-3;
  // skin 0.1 d: after 20 steps the separating pair is still inside it (at the default 0.05 d it
  // has just left the list, and final_listed_pairs would be 0).
  const std::string scene = writeCase("box_pair", boxScene("[true, true, true]", 20, "skin = 0.1"),
                                      pair(L, r, 0.5 * L - r + 2.5e-5, 0.5 * L + r - 2.5e-5, 0, 0));  // overlapping
  const std::string out = tmpDir("box_pair");
  const Result res = runDem("run " + scene + " --quiet " + oneThread() + " --out " + out);
  ASSERT_EQ(res.rc, 0) << res.output;
  const auto j = summary(out);
  EXPECT_EQ(j["kind"], "box");
  EXPECT_EQ(j["particles"].get<int>(), 2);
  EXPECT_EQ(j["steps"].get<long>(), 20);
  const auto& t = j["timing"];
  EXPECT_EQ(t["steps"].get<long>(), 20);
  const double loop = t["loop_seconds"].get<double>();
  EXPECT_GT(loop, 0.0);
  EXPECT_LT(loop, j["wall_seconds"].get<double>());  // the stepping loop only, not set-up or output
  EXPECT_NEAR(t["particle_steps_per_second"].get<double>(), 2.0 * 20 / loop, 1e-9 * 2 * 20 / loop);
  EXPECT_NEAR(t["ns_per_particle_step"].get<double>(), 1e9 * loop / 40, 1e-6 * loop / 40 * 1e9);
  EXPECT_EQ(t["threads"].get<int>(), 1);
  EXPECT_EQ(t["backend"], hasSerial() ? "serial" : "openmp");
  EXPECT_GE(j["final_listed_pairs"].get<long>(), 1);  // the pair stays listed (within the skin)
  EXPECT_GE(j["final_listed_pairs"].get<long>(), j["final_contacts"].get<long>());
  EXPECT_GT(j["kinetic_energy"]["translational"].get<double>(), 0.0);  // the overlap pushed them apart
  EXPECT_EQ(j["kinetic_energy"]["rotational"].get<double>(), 0.0);    // head-on, no friction
  const dem::LammpsData f = dem::readLammpsData(out + "/final.data");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.id, (std::vector<long long>{10, 20}));  // the file's ids are kept
  EXPECT_EQ(f.type, (std::vector<int>{1, 1}));
  const double rr = double(dem::real(r));  // radii are kept in the working precision
  EXPECT_EQ(f.radius, (std::vector<double>{rr, rr}));
  EXPECT_EQ(f.density, (std::vector<double>{2500, 2500}));
  EXPECT_EQ(f.lo, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(f.hi, (std::array<double, 3>{L, L, L}));
  EXPECT_LT(f.v[0], 0.0);  // pushed apart along x
  EXPECT_GT(f.v[3], 0.0);
  EXPECT_TRUE(fs::exists(out + "/series.csv"));
  // --set reaches the box keys (the peer benchmark drives runs this way).
  const std::string out2 = tmpDir("box_pair_set");
  ASSERT_EQ(runDem("run " + scene + " --quiet --set box.steps=7 --set run.dt=1e-7 --out " + out2).rc, 0);
  EXPECT_EQ(summary(out2)["timing"]["steps"].get<long>(), 7);
  EXPECT_EQ(summary(out2)["dt"].get<double>(), 1e-7);
}

TEST(CliData, HeadOnHertzCollisionInABoxConservesEnergy) {
  // Two equal elastic spheres, no friction, approaching at 0.5 m/s each inside walls (no axis
  // periodic): after separation all energy is kinetic again, and the velocities are exchanged.
  const double L = 0.01, r = 1e-3, gap = 1e-6, v = 0.5;
  const std::string scene = writeCase("box_headon", boxScene("[false, false, false]", 150, "dt_fraction = 0.05"),
                                      pair(L, r, 0.5 * L - r - 0.5 * gap, 0.5 * L + r + 0.5 * gap, v, -v));
  const std::string out = tmpDir("box_headon");
  const Result res = runDem("run " + scene + " --quiet --out " + out);
  ASSERT_EQ(res.rc, 0) << res.output;
  const auto j = summary(out);
  const double m = 4.0 / 3.0 * M_PI * r * r * r * 2500;
  const double ke0 = 2 * 0.5 * m * v * v;
  EXPECT_EQ(j["final_contacts"].get<long>(), 0) << "the spheres must have separated";
  const double ke = j["kinetic_energy"]["translational"].get<double>() + j["kinetic_energy"]["rotational"].get<double>();
  EXPECT_NEAR(ke / ke0, 1.0, 1e-3);
  const dem::LammpsData f = dem::readLammpsData(out + "/final.data");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f.v[0], -v, 1e-3 * v);
  EXPECT_NEAR(f.v[3], v, 1e-3 * v);
  EXPECT_EQ(f.v[1], 0.0);
  // And they really collided: each moved back past where it started minus the travel time.
  EXPECT_LT(f.x[0], 0.5 * L - r);
}

TEST(CliData, TumblerFromADataFileStartsFromThoseParticles) {
  dem::LammpsData d;
  d.n_types = 2;
  d.lo = {-0.03, -0.03, 0};
  d.hi = {0.03, 0.03, 0.0096};
  d.id = {1, 2, 5};
  d.type = {1, 2, 2};
  d.radius = {1.2e-3, 0.8e-3, 0.8e-3};
  d.density = {2500, 2500, 2400};
  d.x = {0.001, -0.02, 0.004, -0.01, -0.025, 0.005, 0.0123, -0.0201, 0.009};
  d.v.assign(9, 0.0);
  d.w.assign(9, 0.0);
  std::ifstream in(kScenes + "tumbler.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.insert(text.find("[tumbler]"), "[initial]\nlammps_data = \"bed.data\"\n\n");
  const std::string scene = writeCase("tumbler_data", text, d, "bed.data");
  const std::string out = tmpDir("tumbler_data");
  const Result res = runDem("run " + scene + " --quiet --set tumbler.revolutions=0.002 --out " + out);
  ASSERT_EQ(res.rc, 0) << res.output;
  const auto first = dem::readSnapshot(out + "/particles.h5", 0);
  ASSERT_EQ(first.n(), 3);
  for (int i = 0; i < first.n(); ++i) {  // snapshot ids are gids: the data file's atoms in id order
    const auto g = size_t(first.id[size_t(i)]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(first.x[3 * size_t(i) + size_t(k)], d.x[3 * g + size_t(k)]) << g;
    EXPECT_EQ(first.radius[size_t(i)], double(dem::real(d.radius[g])));  // working precision
    EXPECT_EQ(first.species[size_t(i)], d.type[g] - 1);
  }
  const auto j = summary(out);
  EXPECT_EQ(j["particles"].get<int>(), 3);
  EXPECT_GT(j["timing"]["steps"].get<long>(), 0);
  EXPECT_TRUE(j["kinetic_energy"].contains("rotational"));
  const dem::LammpsData f = dem::readLammpsData(out + "/final.data");
  EXPECT_EQ(f.id, d.id);
  EXPECT_EQ(f.type, d.type);
  EXPECT_EQ(f.density, d.density);
}

}  // namespace

// run.checkpoint_wall_interval: a wall-clock cadence. With a cadence shorter than one step every
// step checkpoints, so the checkpoint left behind holds the final step; resuming from it must give
// bit for bit the straight run's final state (the box driver; the tumbler is tested with SIGTERM).
TEST(CliData, WallClockCheckpointCadenceWritesResumableCheckpoints) {
  const double L = 8e-3, r = 1e-3;
  const auto d = pair(L, r, 0.5 * L - r + 2.5e-5, 0.5 * L + r - 2.5e-5, 0.01, -0.02);
  const std::string scene = writeCase("ckw", boxScene("[true, true, true]", 40, ""), d);
  const std::string common = " --quiet " + oneThread() + " --set run.snapshot_interval=0 --out ";
  const std::string straight = tmpDir("ckw_straight"), timed = tmpDir("ckw_timed"), resumed = tmpDir("ckw_resumed");
  ASSERT_EQ(runDem("run " + scene + common + straight).rc, 0);
  const Result t = runDem("run " + scene + " --set run.checkpoint_wall_interval=1e-9" + common + timed);
  ASSERT_EQ(t.rc, 0) << t.output;
  ASSERT_TRUE(fs::exists(timed + "/checkpoint.h5"));
  EXPECT_EQ(dem::readCheckpoint(timed + "/checkpoint.h5").step, 40);
  const Result r2 = runDem("run --resume " + timed + "/checkpoint.h5 --quiet --out " + resumed);
  ASSERT_EQ(r2.rc, 0) << r2.output;
  const auto x = dem::readSnapshot(straight + "/particles.h5", dem::readSnapshotCount(straight + "/particles.h5") - 1);
  const auto y = dem::readSnapshot(resumed + "/particles.h5", dem::readSnapshotCount(resumed + "/particles.h5") - 1);
  expectBitwiseEqual(x, y, "straight vs wall-cadence checkpoint + resume");
  // A finished run continued further: resuming its final checkpoint with a longer box.steps gives
  // bit for bit the run that was that long from the start; other keys are refused on a resume.
  const std::string longer = tmpDir("ckw_longer"), extended = tmpDir("ckw_extended");
  ASSERT_EQ(runDem("run " + scene + " --set box.steps=60" + common + longer).rc, 0);
  const Result ext = runDem("run --resume " + timed + "/checkpoint.h5 --set box.steps=60 --quiet --out " + extended);
  ASSERT_EQ(ext.rc, 0) << ext.output;
  expectBitwiseEqual(dem::readSnapshot(longer + "/particles.h5", dem::readSnapshotCount(longer + "/particles.h5") - 1),
                     dem::readSnapshot(extended + "/particles.h5", dem::readSnapshotCount(extended + "/particles.h5") - 1),
                     "60 steps straight vs 40 + a resume extended to 60");
  const Result not_length = runDem("run --resume " + timed + "/checkpoint.h5 --set run.skin=0.2 --quiet --out " +
                                   tmpDir("ckw_refused"));
  EXPECT_EQ(not_length.rc, 2);
  EXPECT_NE(not_length.output.find("only the run's length may change"), std::string::npos) << not_length.output;
  // A negative cadence is refused like every other bad value (exit code 2, naming the key).
  const Result bad = runDem("run " + scene + " --quiet --set run.checkpoint_wall_interval=-1 --out " + tmpDir("ckw_bad"));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.output.find("checkpoint_wall_interval"), std::string::npos) << bad.output;
}

}  // namespace t_cli
