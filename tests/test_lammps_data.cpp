// LAMMPS data files, atom_style sphere (src/io/lammps_data.cpp): write -> read reproduces every
// double bit for bit; a hand-written file with comments, CRLF, sections and ids out of order and
// image flags reads to values worked out by hand; every malformed file is refused with
// "<file>:<line>:" and what is allowed.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/lammps_data.hpp"
#include "scene.hpp"

namespace t_lammps_data {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;

namespace {

const std::string kBadData = std::string(DEM_TEST_DATA_DIR) + "/bad_lammps";

using dem::test::errorOf;

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// A finite double from random bits (any exponent, subnormals and -0 included).
double randomFinite(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) return d;
  }
}

dem::LammpsData randomData(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  dem::LammpsData d;
  d.n_types = 3;
  d.lo = {-1.0 / 3.0, 0.1, -0.0};
  d.hi = {2.0 / 3.0, 0.30000000000000004, 1e-300};
  for (std::size_t i = 0; i < n; ++i) {
    d.id.push_back(static_cast<long long>(3 * i + 1));
    d.type.push_back(int(i % 3) + 1);
    double r = std::abs(randomFinite(rng));
    if (!(r > 0) || !std::isfinite(2 * r)) r = 1e-3;
    double rho = std::abs(randomFinite(rng));
    if (!(rho > 0)) rho = 2500;
    d.radius.push_back(i == 0 ? 5e-324 : r);  // a subnormal radius too
    d.density.push_back(rho);
    for (int k = 0; k < 3; ++k) {
      d.x.push_back(randomFinite(rng));
      d.v.push_back(randomFinite(rng));
      d.w.push_back(i == 1 ? -0.0 : randomFinite(rng));
    }
  }
  return d;
}

}  // namespace

TEST(LammpsData, WriteThenReadIsBitwiseIdentical) {
  const dem::LammpsData d = randomData(257, 20240601);
  const std::string text = dem::formatLammpsData(d, "round trip");
  const dem::LammpsData e = dem::parseLammpsData(text, "mem.data");
  ASSERT_EQ(e.size(), d.size());
  EXPECT_EQ(e.id, d.id);
  EXPECT_EQ(e.type, d.type);
  EXPECT_EQ(e.n_types, d.n_types);
  EXPECT_EQ(0, std::memcmp(e.lo.data(), d.lo.data(), sizeof(double) * 3));
  EXPECT_EQ(0, std::memcmp(e.hi.data(), d.hi.data(), sizeof(double) * 3));
  EXPECT_TRUE(sameBits(e.radius, d.radius));
  EXPECT_TRUE(sameBits(e.density, d.density));
  EXPECT_TRUE(sameBits(e.x, d.x));
  EXPECT_TRUE(sameBits(e.v, d.v));
  EXPECT_TRUE(sameBits(e.w, d.w));
  EXPECT_TRUE(std::signbit(e.w[3])) << "-0 must stay -0";
  EXPECT_EQ(dem::formatLammpsData(e, "round trip"), text);  // and the text is a fixed point

  // Through a file as well.
  const std::string path = (fs::temp_directory_path() / "dem_lammps_roundtrip.data").string();
  dem::writeLammpsData(path, d);
  const dem::LammpsData f = dem::readLammpsData(path);
  EXPECT_EQ(f.source, path);
  EXPECT_TRUE(sameBits(f.x, d.x));
  EXPECT_TRUE(sameBits(f.radius, d.radius));
  fs::remove(path);
}

TEST(LammpsData, HandWrittenFileWithImageFlagsSectionsAndIdsOutOfOrder) {
  const std::string text =
      "# title line (ignored)\n"
      "\n"
      "3 atoms   # a comment\r\n"
      "2 atom types\n"
      "\n"
      "-1.0 2.0 xlo xhi\n"
      "0 10 ylo yhi\n"
      "-5 5 zlo zhi\n"
      "\n"
      "Velocities\n"
      "\n"
      "3 1 2 3 4 5 6\n"
      "1 -1 -2 -3 -4 -5 -6\n"
      "2 0.5 0 0 0 0 0\n"
      "\n"
      "# between sections\n"
      "Atoms # sphere\n"
      "\n"
      "3 2 0.25 1000 0.5 1 2 1 0 -1\n"
      "1 1 0.5 2000 1.5 9 4 0 2 0   # image flags 0 2 0\n"
      "2 1 0.125 3000 0 5 0 -3 0 2\r\n";
  const dem::LammpsData d = dem::parseLammpsData(text, "hand.data");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d.n_types, 2);
  EXPECT_EQ(d.lo[0], -1.0);
  EXPECT_EQ(d.hi[1], 10.0);
  EXPECT_EQ(d.lo[2], -5.0);
  EXPECT_EQ(d.id, (std::vector<long long>{1, 2, 3}));
  EXPECT_EQ(d.type, (std::vector<int>{1, 1, 2}));
  EXPECT_EQ(d.radius, (std::vector<double>{0.25, 0.0625, 0.125}));
  EXPECT_EQ(d.density, (std::vector<double>{2000, 3000, 1000}));
  // x += ix * Lx with L = (3, 10, 10):
  //   id 1: (1.5, 9 + 2*10, 4); id 2: (0 - 3*3, 5, 0 + 2*10); id 3: (0.5 + 3, 1, 2 - 10)
  EXPECT_EQ(d.x, (std::vector<double>{1.5, 29, 4, -9, 5, 20, 3.5, 1, -8}));
  EXPECT_EQ(d.v, (std::vector<double>{-1, -2, -3, 0.5, 0, 0, 1, 2, 3}));
  EXPECT_EQ(d.w, (std::vector<double>{-4, -5, -6, 0, 0, 0, 4, 5, 6}));

  // Without a Velocities section every atom is at rest; without "# sphere" the columns decide.
  const std::string bare = "t\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\nAtoms\n1 1 0.2 10 0.5 0.5 0.5\n";
  const dem::LammpsData b = dem::parseLammpsData(bare, "bare.data");
  EXPECT_EQ(b.v, (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(b.radius[0], 0.1);
  // A Masses section (written by some tools) is read past.
  const dem::LammpsData m = dem::parseLammpsData(bare + "\nMasses\n\n1 0.5\n", "masses.data");
  EXPECT_EQ(m.size(), 1u);
}

namespace {
// 1-based lines of the base file below.
const std::vector<std::string> kBase = {
    "base file",                     // 1
    "",                              // 2
    "2 atoms",                       // 3
    "2 atom types",                  // 4
    "",                              // 5
    "0 1 xlo xhi",                   // 6
    "0 1 ylo yhi",                   // 7
    "0 1 zlo zhi",                   // 8
    "",                              // 9
    "Atoms # sphere",                // 10
    "",                              // 11
    "1 1 0.1 2500 0.2 0.5 0.5",      // 12
    "2 2 0.1 2500 0.8 0.5 0.5",      // 13
    "",                              // 14
    "Velocities",                    // 15
    "",                              // 16
    "1 0 0 0 0 0 0",                 // 17
    "2 0 0 0 0 0 0",                 // 18
};
std::string withLine(int line, const std::string& content) {
  std::string s;
  for (int i = 0; i < int(kBase.size()); ++i) s += (i + 1 == line ? content : kBase[size_t(i)]) + "\n";
  return s;
}
}  // namespace

TEST(LammpsData, EveryMalformedFileIsRefusedWithFileLineAndWhatIsAllowed) {
  ASSERT_NO_THROW(dem::parseLammpsData(withLine(0, ""), "bad.data"));  // the base file is valid
  struct Case {
    int line;                   // line to replace
    std::string content;
    int error_line;             // 0: a whole-file error without a line
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {12, "1 1 -0.1 2500 0.2 0.5 0.5", 12, {"'diameter'", "-0.1", "must be > 0"}},
      {12, "1 1 0 2500 0.2 0.5 0.5", 12, {"'diameter'", "must be > 0"}},
      {12, "1 1 nan 2500 0.2 0.5 0.5", 12, {"'diameter'", "nan", "must be finite"}},
      {12, "1 1 0.1 inf 0.2 0.5 0.5", 12, {"'density'", "must be finite"}},
      {12, "1 1 0.1 0 0.2 0.5 0.5", 12, {"'density'", "must be > 0"}},
      {12, "1 1 0.1 -2500 0.2 0.5 0.5", 12, {"'density'", "must be > 0"}},
      {12, "1 1 0.1 2500 0.2 abc 0.5", 12, {"'y'", "'abc'", "not a number"}},
      {12, "1 1 0.1 2500 0.2 0.5 1e999", 12, {"'z'", "must be finite"}},
      {12, "1 x 0.1 2500 0.2 0.5 0.5", 12, {"'type'", "'x'", "must be an integer"}},
      {12, "1.5 1 0.1 2500 0.2 0.5 0.5", 12, {"'id'", "must be an integer"}},
      {12, "0 1 0.1 2500 0.2 0.5 0.5", 12, {"'id'", "must be >= 1"}},
      {12, "1 3 0.1 2500 0.2 0.5 0.5", 12, {"'type'", "value 3", "[1, 2]"}},
      {12, "1 1 0.2 0.5 0.5", 12, {"5 columns", "atom_style sphere needs 7"}},
      {12, "1 1 0.1 2500 0.2 0.5 0.5 0 0", 12, {"9 columns", "or 10 with image flags"}},
      {12, "1 1 0.1 2500 0.2 0.5 0.5 0 0 1.5", 12, {"image flag 'iz'", "must be an integer"}},
      {13, "1 2 0.1 2500 0.8 0.5 0.5", 13, {"'id'", "duplicate id (also at line 12)"}},
      {17, "5 0 0 0 0 0 0", 17, {"Velocities column 'id'", "value 5", "no atom has this id"}},
      {17, "2 0 0 0 0 0 0", 18, {"Velocities column 'id'", "duplicate (also at line 17)"}},
      {17, "1 0 0 0 0 0", 17, {"'Velocities'", "6 columns", "'id vx vy vz wx wy wz'"}},
      {17, "1 0 0 0 0 0 nan", 17, {"'wz'", "must be finite"}},
      {10, "Atoms # atomic", 10, {"atom style 'atomic'", "only atom_style sphere"}},
      {10, "Atoms # hybrid sphere dipole", 10, {"atom style 'hybrid'", "only atom_style sphere"}},
      {8, "0 1 zlo zhi\n0.1 0 0 xy xz yz", 9, {"triclinic", "orthogonal"}},
      {3, "3 atoms", 10, {"section 'Atoms' has 2 lines, the header says 3 atoms"}},
      {18, "", 15, {"section 'Velocities' has 1 lines, the header says 2 atoms"}},
      {3, "2 atomz", 3, {"header line '2 atomz' is not allowed", "'N atoms'"}},
      {3, "0 atoms", 3, {"'atoms'", "must be >= 1"}},
      {3, "", 0, {"'N atoms' is missing"}},
      {4, "", 0, {"'T atom types' is missing"}},
      {7, "", 0, {"'lo hi ylo yhi' is missing"}},
      {6, "1 0 xlo xhi", 6, {"'xlo xhi'", "must have xhi > xlo"}},
      {6, "0 inf xlo xhi", 6, {"'xlo xhi'", "must be finite"}},
      {6, "5 bonds", 6, {"header line '5 bonds' is not allowed"}},
      {15, "Bonds", 15, {"section 'Bonds' is not allowed", "Atoms (# sphere), Velocities"}},
      {15, "Atoms # sphere", 15, {"section 'Atoms' appears twice (first at line 10)"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.content);
    const std::string msg = errorOf([&] { dem::parseLammpsData(withLine(c.line, c.content), "bad.data"); });
    const std::string prefix = c.error_line ? "bad.data:" + std::to_string(c.error_line) + ": " : "bad.data: ";
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << msg;
    for (const auto& p : c.parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
  }
  // No Atoms section at all.
  std::string no_atoms;
  for (int i = 0; i < 9; ++i) no_atoms += kBase[size_t(i)] + "\n";
  EXPECT_NE(errorOf([&] { dem::parseLammpsData(no_atoms, "bad.data"); }).find("bad.data: section 'Atoms' is missing"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { dem::parseLammpsData("", "empty.data"); }).find("empty.data: empty file"), std::string::npos);
}

TEST(LammpsData, BadFilesOnDiskNameTheFileAndLine) {
  auto lineOf = [](const std::string& path, const std::string& what) {
    std::ifstream in(path);
    int k = 0;
    for (std::string l; std::getline(in, l);) {
      ++k;
      if (l.find(what) != std::string::npos) return k;
    }
    return -1;
  };
  struct Case { const char* file; const char* at; int nth; std::vector<std::string> parts; };
  const std::vector<Case> cases = {
      {"atomic_style.data", "Atoms # atomic", 1, {"atom style 'atomic'", "only atom_style sphere"}},
      {"triclinic.data", "xy xz yz", 1, {"triclinic"}},
      {"duplicate_id.data", "0.8 0.5 0.5", 1, {"duplicate id", "ids must be unique"}},
  };
  for (const Case& c : cases) {
    const std::string path = kBadData + "/" + c.file;
    SCOPED_TRACE(path);
    const int line = lineOf(path, c.at);
    ASSERT_GT(line, 0);
    const std::string msg = errorOf([&] { dem::readLammpsData(path); });
    EXPECT_EQ(msg.rfind(path + ":" + std::to_string(line) + ": ", 0), 0u) << msg;
    for (const auto& p : c.parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
  }
  const std::string missing = kBadData + "/no_such_file.data";
  EXPECT_NE(errorOf([&] { dem::readLammpsData(missing); }).find(missing + ": cannot open"), std::string::npos);
  EXPECT_NE(errorOf([&] { dem::readLammpsData(kBadData); }).find("not a regular file"), std::string::npos);
}

}  // namespace t_lammps_data
