// Fuzz smoke test (g++ build, no libFuzzer): the seed corpus plus a few thousand deterministic
// mutations go through the same entry point as fuzz/scene_fuzzer.cpp (fuzz/scene_fuzz_entry.hpp).
// Contract: only dem::SceneError / std::invalid_argument escape parse, time step and set-up;
// an accepted scene round-trips through its stored text. The long, coverage-guided run is
// scripts/fuzz.sh; see docs/robustness.md.
#define DEM_FUZZ_THROW_ON_VIOLATION
#include "fuzz/scene_fuzz_entry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

namespace t_fuzz_smoke {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<fs::path> filesIn(const std::string& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && (ext.empty() || e.path().extension() == ext)) out.push_back(e.path());
  std::sort(out.begin(), out.end());  // deterministic order
  return out;
}

const std::string kSource = DEM_SOURCE_DIR;

/// Printable, bounded view of an input for failure messages.
std::string preview(const std::string& s) {
  std::string out;
  for (unsigned char c : s.substr(0, 400)) {
    if (c == '\n') out += "\\n\n";
    else if (c < 0x20 || c >= 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    } else out += char(c);
  }
  return out + (s.size() > 400 ? "...(" + std::to_string(s.size()) + " bytes)" : "");
}

/// Runs one input; returns "" or a description of the contract violation / stray exception.
std::string runOne(const std::string& input) {
  try {
    demFuzzScene(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
  } catch (const dem::fuzz::ContractViolation& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("stray exception (") + typeid(e).name() + "): " + e.what();
  } catch (...) {
    return "stray non-std exception";
  }
  return "";
}

/// Deterministic mutator: std::mt19937_64's sequence is fixed by the standard, and only its raw
/// output (modulo) is used, so the inputs are identical on every platform.
class Mutator {
 public:
  explicit Mutator(std::vector<std::string> seeds) : seeds_(std::move(seeds)) {
    for (const auto& s : seeds_) {
      std::istringstream in(s);
      for (std::string l; std::getline(in, l);) lines_.push_back(l);
    }
  }

  std::size_t pick(std::size_t n) { return n ? std::size_t(rng_() % n) : 0; }

  /// One mutated input: a seed with 1-3 stacked mutations.
  std::string next() {
    std::string s = seeds_[pick(seeds_.size())];
    const std::size_t rounds = 1 + pick(3);
    for (std::size_t r = 0; r < rounds; ++r) mutate(s);
    return s;
  }

 private:
  void mutate(std::string& s) {
    static const char* kValues[] = {
        "nan", "-nan", "+nan", "inf", "-inf", "+inf", "1e308", "-1e308", "1e-308", "5e-324", "0",
        "-0.0", "0.0", "1e400", "9223372036854775807", "-9223372036854775808",
        "99999999999999999999", "0x7fffffffffffffff", "0o777", "0b101", "1_000", "1.", ".5", "1e",
        "true", "\"\"", "\"x\"", "[]", "[1, 2, 3]", "[nan, inf, 1]", "{}", "{a = 1}",
        "1979-05-27T07:32:00Z", "07:32:00", "'''x'''", "\"\\u0000\"", "-1", "1e-300", "2147483648",
        "-2147483649", "0.49999999999999994", "0.9", "89.99999999999999", "90"};
    static const std::string kGarbage[] = {std::string(1, '\0'), std::string("\0\0\0", 3),
        "\xef\xbb\xbf", "\xc0\x80", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xff", "\xe2\x80\xae",
        "\xef\xbf\xbf", "\xf0\x9f\x92\xa9", "\r", "\t", "\\", "\"", "'", "[[", "]]", "=",
        "#", "\xce\xbb", "\x7f", "\xe3\x80\x80", "\xc2\xa0"};
    const std::size_t n = s.size();
    switch (pick(12)) {
      case 0:  // bit flips
        for (std::size_t k = 0, m = 1 + pick(4); k < m && n; ++k) s[pick(n)] ^= char(1u << pick(8));
        break;
      case 1:  // truncation
        s.resize(pick(n + 1));
        break;
      case 2: {  // random byte insertion
        std::string ins;
        for (std::size_t k = 0, m = 1 + pick(8); k < m; ++k) ins += char(pick(256));
        s.insert(pick(n + 1), ins);
        break;
      }
      case 3:  // delete a range
        if (n) {
          const std::size_t a = pick(n);
          s.erase(a, 1 + pick(std::min<std::size_t>(64, n - a)));
        }
        break;
      case 4:  // splice: a line from another file replaces or joins a line
      case 5: {
        std::vector<std::string> ls = split(s);
        const std::string& donor = lines_[pick(lines_.size())];
        const std::size_t at = 1 + pick(ls.size());  // never line 0 (the override line)
        if (at < ls.size() && pick(2)) ls[at] = donor;
        else ls.insert(ls.begin() + std::min(at, ls.size()), donor);
        s = join(ls);
        break;
      }
      case 6: {  // duplicate a line (duplicate keys / tables)
        std::vector<std::string> ls = split(s);
        if (ls.size() > 1) ls.insert(ls.begin() + 1 + pick(ls.size() - 1), ls[1 + pick(ls.size() - 1)]);
        s = join(ls);
        break;
      }
      case 7: {  // replace the value of some "key = value" line by an interesting literal
        std::vector<std::string> ls = split(s);
        for (int tries = 0; tries < 8 && ls.size() > 1; ++tries) {
          std::string& l = ls[1 + pick(ls.size() - 1)];
          const auto eq = l.find('=');
          if (eq == std::string::npos || l[0] == '#') continue;
          l = l.substr(0, eq + 1) + " " + kValues[pick(std::size(kValues))];
          break;
        }
        s = join(ls);
        break;
      }
      case 8: {  // deep nesting: arrays, inline tables, dotted keys, table headers
        const std::size_t depth = 1 + pick(3000);
        std::string deep;
        switch (pick(4)) {
          case 0: deep = "deep = " + std::string(depth, '[') + "1" + std::string(depth, ']'); break;
          case 1:
            deep = "deep = ";
            for (std::size_t k = 0; k < depth; ++k) deep += "{a = ";
            deep += "1" + std::string(depth, '}');
            break;
          case 2:
            deep = "run";
            for (std::size_t k = 0; k < depth; ++k) deep += ".a";
            deep += " = 1";
            break;
          default:
            deep = "[tumbler";
            for (std::size_t k = 0; k < depth; ++k) deep += ".x";
            deep += "]";
        }
        std::vector<std::string> ls = split(s);
        ls.insert(ls.begin() + std::min<std::size_t>(1 + pick(ls.size()), ls.size()), deep);
        s = join(ls);
        break;
      }
      case 9: {  // unicode / control garbage
        for (std::size_t k = 0, m = 1 + pick(3); k < m; ++k)
          s.insert(pick(s.size() + 1), kGarbage[pick(std::size(kGarbage))]);
        break;
      }
      case 10: {  // --set override line
        static const char* kKeys[] = {"kind", "run.dt_fraction", "run.seed", "run.gravity",
                                      "species.0.radius", "species.1.fraction", "species.9.radius",
                                      "species.99999999999999999999.radius", "species.0.", "species..radius",
                                      "tumbler.diameter", "tumbler.rpm", "tumbler.fill_fraction",
                                      "impact.species", "model.cohesion", "model.normal", "capillary.table_points",
                                      "wall", "a.b.c.d", "", " ", "run.", ".", "species.0.name", "x"};
        const std::string line = std::string(kKeys[pick(std::size(kKeys))]) + (pick(8) ? "=" : "") +
                                 kValues[pick(std::size(kValues))];
        const auto nl = s.find('\n');
        s = line + (nl == std::string::npos ? std::string("\n") : s.substr(nl));
        break;
      }
      default: {  // huge numbers spliced into a random digit run
        const std::size_t at = pick(n + 1);
        s.insert(at, std::string(1 + pick(400), char('0' + pick(10))));
        break;
      }
    }
  }

  static std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::size_t b = 0;
    for (std::size_t e; (e = s.find('\n', b)) != std::string::npos; b = e + 1) out.push_back(s.substr(b, e - b));
    out.push_back(s.substr(b));
    return out;
  }
  static std::string join(const std::vector<std::string>& ls) {
    std::string s;
    for (std::size_t k = 0; k < ls.size(); ++k) s += (k ? "\n" : "") + ls[k];
    return s;
  }

  std::vector<std::string> seeds_;
  std::vector<std::string> lines_;
  std::mt19937_64 rng_{20240601};
};

}  // namespace

// Every shipped scene is accepted and reaches the time step; every bad scene is refused with an
// allowed exception; the committed corpus (seeds + regression inputs) keeps the contract.
TEST(FuzzSmoke, SeedCorpusKeepsTheContract) {
  for (const auto& p : filesIn(kSource + "/scenes", ".toml")) {
    const auto before = dem::fuzz::stats;
    // The harness parses text (source name "fuzz.toml" in the working directory), so a data file
    // named relative to the scene's own directory is made absolute first.
    std::string text = readFile(p);
    const std::string key = "lammps_data = \"";
    if (const auto k = text.find(key); k != std::string::npos)
      text.insert(k + key.size(), std::filesystem::path(p).parent_path().string() + "/");
    EXPECT_EQ(runOne("\n" + text), "") << p;
    EXPECT_EQ(dem::fuzz::stats.parsed, before.parsed + 1) << p << " should parse";
    EXPECT_EQ(dem::fuzz::stats.timestep_ok, before.timestep_ok + 1) << p << " should pass the dt check";
  }
  for (const auto& p : filesIn(kSource + "/tests/data/bad_scenes", ".toml")) {
    const auto before = dem::fuzz::stats;
    EXPECT_EQ(runOne("\n" + readFile(p)), "") << p;
    EXPECT_EQ(dem::fuzz::stats.parsed, before.parsed) << p << " should be refused";
  }
  const auto corpus = filesIn(kSource + "/fuzz/corpus", "");
  EXPECT_GE(corpus.size(), 10u) << "fuzz/corpus is missing; run scripts/fuzz.sh --seed-only";
  for (const auto& p : corpus) EXPECT_EQ(runOne(readFile(p)), "") << p;
}

// The set-up really runs for small scenes (so the mutations below reach it).
TEST(FuzzSmoke, SmallScenesReachSetup) {
  const auto before = dem::fuzz::stats;
  for (const char* name : {"impact_spheres.toml", "impact_plane_elastic.toml", "tumbler.toml"})
    EXPECT_EQ(runOne("\n" + readFile(kSource + "/scenes/" + name)), "") << name;
  EXPECT_EQ(dem::fuzz::stats.setup_ok, before.setup_ok + 3)
      << "impacts and the ~1900-particle default tumbler are below the fuzz set-up cap";
  // A 30x finer tumbler (~5e7 particles) must be skipped, not set up.
  const auto mid = dem::fuzz::stats;
  EXPECT_EQ(runOne("species.1.radius=2.0e-5\n" + readFile(kSource + "/scenes/tumbler.toml")), "");
  EXPECT_EQ(dem::fuzz::stats.setup_skipped, mid.setup_skipped + 1);
}

TEST(FuzzSmoke, DeterministicMutationsKeepTheContract) {
  std::vector<std::string> seeds;
  // Valid scenes weigh 6x: most mutations of a bad scene only hit the same early error again.
  for (const auto& p : filesIn(kSource + "/fuzz/corpus", "")) {
    const std::string name = p.filename().string();
    const bool valid = name.rfind("seed_scenes_", 0) == 0 || name.rfind("seed_set_", 0) == 0;
    for (int k = 0; k < (valid ? 6 : 1); ++k) seeds.push_back(readFile(p));
  }
  ASSERT_FALSE(seeds.empty());
  Mutator mut(seeds);
  constexpr int kInputs = 3000;
  // Hang guard, not a speed test: the batch takes ~1-5 s (more under sanitizers); a single input
  // that loops or blows up quadratically would take far longer than these ceilings.
  constexpr double kBatchCeilingS = 60, kInputCeilingS = 10;
  const auto before = dem::fuzz::stats;
  int failures = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kInputs && failures < 5; ++k) {
    const std::string input = mut.next();
    const auto a = std::chrono::steady_clock::now();
    const std::string err = runOne(input);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    if (!err.empty() || dt > kInputCeilingS) {
      ++failures;
      ADD_FAILURE() << "mutation #" << k << (err.empty() ? " took " + std::to_string(dt) + " s" : ": " + err)
                    << "\n--- input ---\n" << preview(input);
    }
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(total, kBatchCeilingS) << "batch of " << kInputs << " inputs";
  const auto& s = dem::fuzz::stats;
  // The mutations must still exercise the later stages, not only the tokenizer: some inputs
  // (stacked mutations of valid scenes often touch only comments) must be accepted and set up.
  EXPECT_GT(s.parsed - before.parsed, kInputs / 20) << "too few mutated inputs parse";
  EXPECT_GT(s.setup_ok - before.setup_ok, kInputs / 100) << "too few mutated inputs reach setupScene";
  std::printf("[fuzz smoke] %d inputs in %.2f s: %ld parsed, %ld past dt check, %ld set up, %ld skipped\n",
              kInputs, total, s.parsed - before.parsed, s.timestep_ok - before.timestep_ok,
              s.setup_ok - before.setup_ok, s.setup_skipped - before.setup_skipped);
}

// Inputs the fuzzers found, each refused with an allowed error (and not a sanitizer report or
// an accepted-but-broken scene). fuzz/corpus/regress_* keeps them for libFuzzer too.
TEST(FuzzSmoke, FoundInputsAreRefused) {
  const std::string tumbler = readFile(kSource + "/scenes/tumbler.toml");
  const std::string impact = readFile(kSource + "/scenes/impact_plane_elastic.toml");
  struct Case { const char* what; std::string input; };
  const Case cases[] = {
      // rpm above a critical speed too large for int: the message used static_cast<int> (UB).
      {"rpm_crit int overflow", readFile(kSource + "/fuzz/corpus/regress_rpm_crit_int_overflow")},
      // dt_fraction = 5e-324 is in (0, 1] but dt = dt_fraction x t_Rayleigh underflows to 0 s:
      // a run that never advances. chooseTimeStep must refuse it.
      {"dt underflow", "run.dt_fraction=5e-324\n" + impact},
      {"dt underflow, tumbler", "run.dt_fraction=5e-324\n" + tumbler},
  };
  for (const Case& c : cases) {
    const auto before = dem::fuzz::stats;
    EXPECT_EQ(runOne(c.input), "") << c.what;
    EXPECT_EQ(dem::fuzz::stats.timestep_ok, before.timestep_ok) << c.what << " must be refused";
  }
}

}  // namespace t_fuzz_smoke
