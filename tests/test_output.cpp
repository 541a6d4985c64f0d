// Output layer: HDF5 snapshots + XDMF sidecar (exact round trip, crash safety under SIGKILL),
// cairo PNG figures, CSV and JSON series. Everything is compared exactly where the format
// stores the value exactly (doubles in HDF5, %.17g text); pixel colours within 2/255 (8-bit
// quantisation of the cairo colour plus rounding).
#include <cairo.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "output/images.hpp"
#include "output/series.hpp"
#include "output/snapshot_writer.hpp"

namespace t_output {  // one namespace per file: the tests compile in unity batches

namespace {

/// A fresh directory under /tmp, removed with its contents at scope exit.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/dem_test_output_XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

bool fileExists(const std::string& p) { return std::ifstream(p).good(); }

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Host arrays for one synthetic snapshot; values are a closed-form function of (k, i) so a
/// reader can check them without having kept the writer's data.
struct Arrays {
  std::vector<double> x, v, w, r;
  std::vector<int> s;
  std::vector<std::int64_t> id;
  Arrays(int n, int k) : x(3 * n), v(3 * n), w(3 * n), r(n), s(n), id(n) {
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        x[3 * i + c] = k + 1e-3 * i + 0.1 * c + 1.0 / 3.0;
        v[3 * i + c] = -k - 1e-4 * i + 0.25 * c;
        w[3 * i + c] = std::sin(1.0 + k + i + c);
      }
      r[i] = 1e-3 * (1 + i % 3);
      s[i] = i % 2;
      id[i] = 1000000000000LL * k + 7 * i;  // needs 64 bits
    }
  }
  dem::SnapshotData<double> view(double t, long step) const {
    return {t, step, static_cast<int>(r.size()), x.data(), v.data(), w.data(), r.data(), s.data(), id.data()};
  }
};

void expectMatches(const dem::SnapshotRecord& rec, const Arrays& a) {
  EXPECT_EQ(rec.x, a.x);
  EXPECT_EQ(rec.v, a.v);
  EXPECT_EQ(rec.w, a.w);
  EXPECT_EQ(rec.radius, a.r);
  EXPECT_EQ(rec.species, a.s);
  EXPECT_EQ(rec.id, a.id);
}

/// Read a dataset through the raw C API (independent of the library's reader).
template <class T>
std::vector<T> rawRead(hid_t file, const std::string& name, hid_t type, std::vector<hsize_t>* dims_out = nullptr) {
  hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  if (d < 0) return {};
  hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = {0, 1};
  int rank = H5Sget_simple_extent_dims(sp, dims, nullptr);
  std::vector<T> out(dims[0] * (rank == 2 ? dims[1] : 1));
  if (!out.empty()) {
    EXPECT_GE(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0);
  }
  if (dims_out) dims_out->assign(dims, dims + rank);
  H5Sclose(sp);
  H5Dclose(d);
  return out;
}

template <class T>
T rawAttr(hid_t loc, const char* name, hid_t type) {
  T v{};
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  if (a >= 0) {
    EXPECT_GE(H5Aread(a, type, &v), 0);
    H5Aclose(a);
  }
  return v;
}

/// Values of attribute `key` in every tag named `tag` of an XML text, in order.
std::vector<std::string> xmlAttrValues(const std::string& xml, const std::string& tag, const std::string& key) {
  std::vector<std::string> out;
  for (std::size_t p = xml.find("<" + tag); p != std::string::npos; p = xml.find("<" + tag, p + 1)) {
    const std::size_t end = xml.find('>', p);
    const std::string body = xml.substr(p, end - p);
    const std::size_t k = body.find(" " + key + "=\"");
    if (k == std::string::npos) continue;
    const std::size_t v0 = k + key.size() + 3;
    out.push_back(body.substr(v0, body.find('"', v0) - v0));
  }
  return out;
}

/// Minimal well-formedness: every start tag is closed in order (self-closing tags count as closed).
bool xmlBalanced(const std::string& xml) {
  std::vector<std::string> stack;
  for (std::size_t p = xml.find('<'); p != std::string::npos; p = xml.find('<', p + 1)) {
    const std::size_t end = xml.find('>', p);
    if (end == std::string::npos) return false;
    std::string tag = xml.substr(p + 1, end - p - 1);
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return false;
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
    }
  }
  return stack.empty();
}

/// Check the XDMF sidecar against the snapshots; returns the number of Uniform grids.
int checkXdmf(const std::string& dir, const std::vector<double>& times) {
  const std::string xml = slurp(dir + "/particles.xdmf");
  EXPECT_TRUE(xmlBalanced(xml));
  const auto types = xmlAttrValues(xml, "Grid", "GridType");
  const int uniform = static_cast<int>(std::count(types.begin(), types.end(), "Uniform"));
  const auto tv = xmlAttrValues(xml, "Time", "Value");
  EXPECT_EQ(tv.size(), static_cast<std::size_t>(uniform));
  for (std::size_t k = 0; k < tv.size() && k < times.size(); ++k) EXPECT_EQ(std::strtod(tv[k].c_str(), nullptr), times[k]);
  // Every DataItem "file.h5:/name" must name an existing dataset of the stated dimensions.
  const auto dims = xmlAttrValues(xml, "DataItem", "Dimensions");
  std::size_t p = 0, item = 0;
  while ((p = xml.find("<DataItem", p)) != std::string::npos) {
    const std::size_t b = xml.find('>', p) + 1, e = xml.find("</DataItem>", b);
    const std::string ref = xml.substr(b, e - b);
    const std::size_t colon = ref.find(":/");
    EXPECT_NE(colon, std::string::npos) << ref;
    const std::string file = dir + "/" + ref.substr(0, colon), set = ref.substr(colon + 1);
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0) << file;
    if (f >= 0) {
      EXPECT_GT(H5Lexists(f, set.c_str(), H5P_DEFAULT), 0) << ref;
      hid_t d = H5Dopen2(f, set.c_str(), H5P_DEFAULT);
      hid_t sp = H5Dget_space(d);
      hsize_t hd[2] = {0, 0};
      int rank = H5Sget_simple_extent_dims(sp, hd, nullptr);
      std::string expect = std::to_string(hd[0]) + (rank == 2 ? " " + std::to_string(hd[1]) : "");
      EXPECT_EQ(dims.at(item), expect) << ref;
      H5Sclose(sp), H5Dclose(d), H5Fclose(f);
    }
    p = e, ++item;
  }
  EXPECT_EQ(item, static_cast<std::size_t>(6 * uniform));  // position + 5 attributes per grid
  return uniform;
}

}  // namespace

TEST(Output, SnapshotsRoundTripExactly) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  const std::string scene = "[run]\ndt = 1e-6\nname = \"round \\\"trip\\\"\"\n";
  const int ns[] = {7, 0, 12};  // includes an empty snapshot
  const double times[] = {0.0, 0.5, 1.25};
  {
    dem::SnapshotWriter writer(dir, scene);
    for (int k = 0; k < 3; ++k) {
      Arrays a(ns[k], k);
      EXPECT_EQ(writer.write(a.view(times[k], 1000 * k)), k);
    }
    writer.writeTable("impact/force_overlap", {1e-6, 0.5, 2e-6, 1.4, 3e-6, 2.6}, 2, {"overlap", "force"});
    writer.writeTable("impact/time", {0.0, 1.0, 2.0});
    EXPECT_THROW(writer.write(Arrays(3, 9).view(1.0, 5)), std::invalid_argument);  // time went back
    EXPECT_THROW(writer.writeTable("t", {1, 2, 3}, 2), std::invalid_argument);
    EXPECT_EQ(writer.count(), 3);
  }
  EXPECT_THROW(dem::SnapshotWriter(dir, scene), std::runtime_error);  // refuses to clobber

  // Raw C API through the index: the external links resolve relative to particles.h5.
  hid_t f = H5Fopen((dir + "/particles.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(rawAttr<std::int64_t>(f, "snapshot_count", H5T_NATIVE_INT64), 3);
  EXPECT_EQ(rawRead<double>(f, "/index/time", H5T_NATIVE_DOUBLE), std::vector<double>(times, times + 3));
  for (int k = 0; k < 3; ++k) {
    Arrays a(ns[k], k);
    char g[32];
    std::snprintf(g, sizeof g, "/snapshots/%06d", k);
    std::vector<hsize_t> dims;
    EXPECT_EQ(rawRead<double>(f, std::string(g) + "/position", H5T_NATIVE_DOUBLE, &dims), a.x);
    EXPECT_EQ(dims, (std::vector<hsize_t>{hsize_t(ns[k]), 3}));
    EXPECT_EQ(rawRead<double>(f, std::string(g) + "/velocity", H5T_NATIVE_DOUBLE), a.v);
    EXPECT_EQ(rawRead<double>(f, std::string(g) + "/angular_velocity", H5T_NATIVE_DOUBLE), a.w);
    EXPECT_EQ(rawRead<double>(f, std::string(g) + "/radius", H5T_NATIVE_DOUBLE), a.r);
    EXPECT_EQ(rawRead<int>(f, std::string(g) + "/species", H5T_NATIVE_INT), a.s);
    EXPECT_EQ(rawRead<std::int64_t>(f, std::string(g) + "/id", H5T_NATIVE_INT64), a.id);
    hid_t grp = H5Gopen2(f, g, H5P_DEFAULT);
    ASSERT_GE(grp, 0);
    EXPECT_EQ(rawAttr<double>(grp, "time", H5T_NATIVE_DOUBLE), times[k]);
    EXPECT_EQ(rawAttr<std::int64_t>(grp, "step", H5T_NATIVE_INT64), 1000 * k);
    H5Gclose(grp);
    expectMatches(dem::readSnapshot(dir + "/particles.h5", k), a);  // the library reader agrees
  }
  std::vector<hsize_t> dims;
  EXPECT_EQ(rawRead<double>(f, "/impact/force_overlap", H5T_NATIVE_DOUBLE, &dims),
            (std::vector<double>{1e-6, 0.5, 2e-6, 1.4, 3e-6, 2.6}));
  EXPECT_EQ(dims, (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(rawRead<double>(f, "/impact/time", H5T_NATIVE_DOUBLE, &dims), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(dims, (std::vector<hsize_t>{3}));
  H5Fclose(f);
  EXPECT_EQ(dem::readSceneText(dir + "/particles.h5"), scene);
  EXPECT_EQ(checkXdmf(dir, std::vector<double>(times, times + 3)), 3);
  EXPECT_FALSE(fileExists(dir + "/particles.h5.tmp"));
  EXPECT_FALSE(fileExists(dir + "/particles.xdmf.tmp"));
}

TEST(Output, FloatInputsStoredAsDoubleAndLargeScene) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  const std::string scene(100000, 'x');  // over the 64 KiB compact-attribute limit
  const int n = 4;
  std::vector<double> x(3 * n, 0.5);
  std::vector<float> v(3 * n), w(3 * n), r(n);
  std::vector<int> s(n, 1);
  std::vector<std::int64_t> id(n);
  for (int i = 0; i < 3 * n; ++i) v[i] = 0.1f * i, w[i] = -1.0f / (i + 1);
  for (int i = 0; i < n; ++i) r[i] = 1e-3f * (i + 1), id[i] = i;
  dem::SnapshotWriter writer(dir, scene);
  writer.write(dem::SnapshotData<float>{0.25, 3, n, x.data(), v.data(), w.data(), r.data(), s.data(), id.data()});
  auto rec = dem::readSnapshot(dir + "/particles.h5", 0);
  ASSERT_EQ(rec.n(), n);
  for (int i = 0; i < 3 * n; ++i) {
    EXPECT_EQ(rec.v[i], double(v[i]));
    EXPECT_EQ(rec.w[i], double(w[i]));
  }
  for (int i = 0; i < n; ++i) EXPECT_EQ(rec.radius[i], double(r[i]));
  EXPECT_EQ(rec.step, 3);
  EXPECT_EQ(dem::readSceneText(dir + "/particles.h5"), scene);
}

// SIGKILL a child that writes snapshots in a loop; whatever the index claims must be readable
// and exactly right, and a new writer must start cleanly over the debris. (Checked to fail: with
// the index written in place instead of temp + rename, most runs end in an unreadable index.)
TEST(Output, SnapshotsSurviveSigkill) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_ms(0, 60);
  int trials_with_data = 0;
  for (int trial = 0; trial < 8; ++trial) {
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    std::fflush(nullptr);
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {  // child: write forever (bounded), never return into gtest
      close(ready[0]);
      try {
        dem::SnapshotWriter writer(dir, "crash test", true);  // over the previous child's debris
        if (write(ready[1], "r", 1) != 1) _exit(3);           // constructed: start the clock
        for (int k = 0; k < 100000; ++k) writer.write(Arrays(300 + k % 7, k).view(0.01 * k, k));
      } catch (...) {
        _exit(2);
      }
      _exit(0);
    }
    close(ready[1]);
    char byte = 0;
    const bool started = read(ready[0], &byte, 1) == 1;  // EOF if the child died early
    close(ready[0]);
    if (started) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(started);
    EXPECT_TRUE(WIFSIGNALED(status)) << "child exited by itself with " << WEXITSTATUS(status);
    if (!fileExists(dir + "/particles.h5")) continue;  // killed before the first index existed
    const int count = dem::readSnapshotCount(dir + "/particles.h5");
    std::vector<double> times;
    for (int k = 0; k < count; ++k) {
      const auto rec = dem::readSnapshot(dir + "/particles.h5", k);
      EXPECT_EQ(rec.time, 0.01 * k);
      expectMatches(rec, Arrays(300 + k % 7, k));
      times.push_back(0.01 * k);
    }
    // The sidecar may lag the index by one snapshot, or still be the previous child's (whose
    // files are deleted only after the new empty index and sidecar are published); either way
    // every dataset it references must exist with the stated dimensions.
    if (fileExists(dir + "/particles.xdmf")) checkXdmf(dir, times);
    trials_with_data += count > 0;
  }
  EXPECT_GT(trials_with_data, 0) << "no trial got as far as one snapshot; the test proved nothing";
  dem::SnapshotWriter fresh(dir, "after crash", true);  // overwrite cleans the debris
  EXPECT_EQ(dem::readSnapshotCount(dir + "/particles.h5"), 0);
}

namespace {
struct Png {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;
};
Png readPng(const std::string& path) {
  const std::string head = slurp(path).substr(0, 8);
  EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8));
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  Png png;
  png.width = cairo_image_surface_get_width(s);
  png.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int y = 0; y < png.height && data; ++y)
    for (int x = 0; x < png.width; ++x)
      png.argb.push_back(reinterpret_cast<const std::uint32_t*>(data + y * stride)[x]);
  cairo_surface_destroy(s);
  return png;
}
bool near(std::uint32_t p, const std::array<double, 3>& c) {
  const int r = (p >> 16) & 255, g = (p >> 8) & 255, b = p & 255;
  return std::abs(r - c[0] * 255) <= 2 && std::abs(g - c[1] * 255) <= 2 && std::abs(b - c[2] * 255) <= 2;
}
}  // namespace

TEST(Output, DrumImageShowsBothSpeciesWhereTheyAre) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  // Species 0 fills the upper-left quadrant, species 1 the lower-right (y up in the world).
  std::vector<double> xyz, r;
  std::vector<int> s;
  for (int i = 0; i < 40; ++i) {
    const int sp = i % 2;
    const double sign = sp == 0 ? -1 : 1;
    xyz.insert(xyz.end(), {sign * (0.02 + 0.01 * (i % 5)), -sign * (0.02 + 0.01 * (i / 10)), 0.0});
    r.push_back(0.004);
    s.push_back(sp);
  }
  // Depth order: a small species-0 sphere at z = 0 (the front layer, full colour) in front of a
  // large species-1 one at z = -0.01 (drawn first and darkened).
  xyz.insert(xyz.end(), {0.0, 0.07, -0.01, 0.0, 0.07, 0.0});
  r.insert(r.end(), {0.01, 0.004});
  s.insert(s.end(), {1, 0});
  const std::string path = dir + "/drum.png";
  dem::drawDrumCrossSection(path, 0.1, static_cast<int>(r.size()), xyz.data(), r.data(), s.data(), "t = 3.0 s, 1.5 rev");
  const Png png = readPng(path);
  ASSERT_EQ(png.width, 800);
  ASSERT_EQ(png.height, 800);
  double sx[2] = {0, 0}, sy[2] = {0, 0};
  long count[2] = {0, 0};
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x)
      for (int sp = 0; sp < 2; ++sp)
        if (near(png.argb[y * png.width + x], dem::speciesColour(sp))) sx[sp] += x, sy[sp] += y, ++count[sp];
  // One particle of radius 0.004 m in a 0.2 m wide drum on ~800 px covers ~600 px; 20 of them
  // lose their outlines and edges, so 1000 pure pixels each is a loose lower bound.
  ASSERT_GT(count[0], 1000);
  ASSERT_GT(count[1], 1000);
  EXPECT_LT(sx[0] / count[0], 400);  // species 0 left ...
  EXPECT_LT(sy[0] / count[0], 400);  // ... and up (image y grows downwards)
  EXPECT_GT(sx[1] / count[1], 400);
  EXPECT_GT(sy[1] / count[1], 400);
  // The pair at (0, 0.07): find the species-0 pixels near x = 400 in the top part; the front
  // sphere must be visible at full colour there even though the bigger one lies behind it.
  long front = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 380; x < 420; ++x) front += near(png.argb[y * png.width + x], dem::speciesColour(0));
  EXPECT_GT(front, 100);
  EXPECT_THROW(dem::drawDrumCrossSection(path, -1.0, 0, nullptr, (const double*)nullptr, nullptr, ""), std::invalid_argument);
}

TEST(Output, NiceTicks) {
  auto t = dem::niceLinearTicks(0.13, 9.7);  // range 9.57 -> nice 10, step 10/5 = 2
  EXPECT_EQ(t.values, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  for (auto [lo, hi] : {std::pair{-3.3e-7, 1.7e-6}, std::pair{12345.0, 12390.0}, std::pair{-1.0, -0.2}}) {
    t = dem::niceLinearTicks(lo, hi);
    ASSERT_GE(t.values.size(), 3u);
    EXPECT_LE(t.values.size(), 12u);
    EXPECT_LE(t.lo, lo);
    EXPECT_GE(t.hi, hi);
    const double step = t.values[1] - t.values[0];
    const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 || std::abs(mant - 5) < 1e-9) << mant;
  }
  t = dem::niceLogTicks(3e-4, 20);
  EXPECT_DOUBLE_EQ(t.lo, 1e-4);
  EXPECT_DOUBLE_EQ(t.hi, 100);
  ASSERT_EQ(t.values.size(), 7u);  // 1e-4 .. 1e2, one per decade
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(std::log10(t.values[i]), -4 + i, 1e-12);
  EXPECT_EQ(dem::niceLogTicks(1.5, 40).values.size(), 7u);  // 1 2 5 10 20 50 100
  EXPECT_THROW(dem::niceLogTicks(0.0, 1.0), std::invalid_argument);
}

TEST(Output, PlotLogLogAndRejectsNonPositive) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  std::vector<dem::PlotSeries> series;
  for (int knob = 0; knob < 3; ++knob) {
    dem::PlotSeries s{"knob " + std::to_string(knob), {}, {}};
    for (int i = 0; i < 6; ++i) s.x.push_back(std::pow(10.0, i * 0.5)), s.y.push_back((knob + 1) * std::pow(10.0, -i * 0.7));
    series.push_back(s);
  }
  dem::PlotOptions opt;
  opt.log_x = opt.log_y = true;
  const std::string path = dir + "/study.png";
  dem::plotSeries(path, "error vs cost", "cost [s]", "error", series, opt);
  const Png png = readPng(path);
  ASSERT_EQ(png.width, 900);
  ASSERT_EQ(png.height, 600);
  long ink = 0;
  for (auto p : png.argb) ink += (p & 0xffffff) != 0xffffff;
  EXPECT_GT(ink, 2000);  // frame, grid, three curves with markers, text

  series[1].y[3] = 0.0;
  try {
    dem::plotSeries(path, "bad", "x", "y", series, opt);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("knob 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("logarithmic y axis"), std::string::npos) << e.what();
  }
  opt.log_y = false;  // the same data is fine on a linear y axis
  EXPECT_NO_THROW(dem::plotSeries(dir + "/study_linear.png", "linear y", "x", "y", series, opt));
  series[0].x.pop_back();
  EXPECT_THROW(dem::plotSeries(path, "ragged", "x", "y", series, opt), std::invalid_argument);
}

TEST(Output, CsvAndJsonRoundTrip) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  const std::vector<std::vector<double>> rows = {{0.0, 0.1, 1.0 / 3.0}, {1e-300, -1e300, 2.5}, {-0.0, 42, 1e-17}};
  {
    dem::CsvWriter csv(dir + "/series.csv", {"time", "lacey", "angle"});
    for (const auto& r : rows) csv.row(r);
    EXPECT_THROW(csv.row({1.0}), std::invalid_argument);
    // Read while the writer is still open: every row is already flushed (crash safety).
    const auto t = dem::readCsv(dir + "/series.csv");
    EXPECT_EQ(t.columns, (std::vector<std::string>{"time", "lacey", "angle"}));
    EXPECT_EQ(t.rows, rows);
  }
  nlohmann::json j = {{"scene", "tumbler"}, {"steps", 123456789012LL}, {"lacey", {0.1, 0.5, 0.9}},
                      {"ok", true}, {"nested", {{"dt", 1.0 / 3.0}}}};
  dem::writeJsonAtomic(dir + "/summary.json", j);
  std::ifstream in(dir + "/summary.json");
  const auto back = nlohmann::json::parse(in);
  EXPECT_EQ(back, j);
  EXPECT_EQ(back["nested"]["dt"].get<double>(), 1.0 / 3.0);
  EXPECT_FALSE(fileExists(dir + "/summary.json.tmp"));
}

}  // namespace t_output
