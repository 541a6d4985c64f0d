// dem_figure: the pictures of the studies (bench/science/), drawn with the engine's own cairo code.
//
//   dem_figure xy OUT.png --title T --xlabel X --ylabel Y [--scatter] [--hline Y0] LABEL=FILE.csv:XCOL:YCOL ...
//       one curve (or, with --scatter, one marker series) per LABEL from the named CSV columns;
//       --hline draws a horizontal reference line (e.g. 0 for a change in %)
//   dem_figure montage OUT.png --columns N [--title T] [--tile-width PX] CAPTION=IMAGE.png ...
//
// Errors (exit 2) name the argument, the file or the column.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "output/images.hpp"
#include "output/montage.hpp"

namespace {

std::vector<std::string> split(const std::string& s, char d) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == d) out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  return out;
}

dem::PlotSeries readSeries(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("series '" + spec + "': expected LABEL=FILE.csv:XCOL:YCOL");
  const auto parts = split(spec.substr(eq + 1), ':');
  if (parts.size() != 3) throw std::invalid_argument("series '" + spec + "': expected LABEL=FILE.csv:XCOL:YCOL");
  std::ifstream f(parts[0]);
  if (!f) throw std::runtime_error("cannot read '" + parts[0] + "'");
  std::string line;
  std::getline(f, line);
  const auto head = split(line, ',');
  int xi = -1, yi = -1;
  for (size_t k = 0; k < head.size(); ++k) {
    if (head[k] == parts[1]) xi = int(k);
    if (head[k] == parts[2]) yi = int(k);
  }
  if (xi < 0 || yi < 0)
    throw std::invalid_argument(parts[0] + ": no column '" + (xi < 0 ? parts[1] : parts[2]) + "' (header: " + line + ")");
  dem::PlotSeries s{spec.substr(0, eq), {}, {}};
  while (std::getline(f, line)) {
    const auto v = split(line, ',');
    if (int(v.size()) <= std::max(xi, yi)) continue;
    char* e = nullptr;
    const double x = std::strtod(v[size_t(xi)].c_str(), &e);
    const double y = std::strtod(v[size_t(yi)].c_str(), &e);
    s.x.push_back(x);
    s.y.push_back(v[size_t(yi)].empty() ? std::numeric_limits<double>::quiet_NaN() : y);
  }
  return s;
}

int run(int argc, char** argv) {
  if (argc < 3) throw std::invalid_argument("usage: dem_figure xy|montage OUT.png ... (see the file's header)");
  const std::string mode = argv[1], out = argv[2];
  std::string title, xl = "x", yl = "y";
  bool scatter = false;
  int columns = 2, tile_width = 0;
  double hline = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> items;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--title") title = next();
    else if (a == "--xlabel") xl = next();
    else if (a == "--ylabel") yl = next();
    else if (a == "--scatter") scatter = true;
    else if (a == "--hline") hline = std::stod(next());
    else if (a == "--columns") columns = std::stoi(next());
    else if (a == "--tile-width") tile_width = std::stoi(next());
    else items.push_back(a);
  }
  if (items.empty()) throw std::invalid_argument("no series or images given");
  if (mode == "xy") {
    std::vector<dem::PlotSeries> ss;
    for (const auto& it : items) ss.push_back(readSeries(it));
    if (hline == hline) {
      double lo = ss[0].x.empty() ? 0 : ss[0].x[0], hi = lo;
      for (const auto& s : ss)
        for (double x : s.x) { lo = std::min(lo, x); hi = std::max(hi, x); }
      ss.push_back({"", {lo, hi}, {hline, hline}});
    }
    dem::PlotOptions po;
    po.lines = !scatter;
    po.markers = scatter;  // curves as lines, a scatter as markers
    dem::plotSeries(out, title, xl, yl, ss, po);
  } else if (mode == "montage") {
    std::vector<dem::MontageTile> tiles;
    for (const auto& it : items) {
      const auto eq = it.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("image '" + it + "': expected CAPTION=IMAGE.png");
      tiles.push_back({it.substr(0, eq), it.substr(eq + 1)});
    }
    dem::writeMontage(out, tiles, columns, title, tile_width);
  } else {
    throw std::invalid_argument("mode '" + mode + "': allowed xy, montage");
  }
  std::fprintf(stderr, "[dem_figure] %s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_figure: error: %s\n", e.what());
    return 2;
  }
}
