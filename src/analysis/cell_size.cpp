#include "analysis/cell_size.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "output/snapshot_writer.hpp"
#include "scene.hpp"

namespace dem {

std::vector<CellSizeRow> cellSizeScan(const std::string& index_path, const std::vector<double>& cell_diameters,
                                      double from_time) {
  const Scene scene = parseScene(readSceneText(index_path), index_path);
  if (scene.kind != SceneKind::Tumbler)
    throw SceneError(index_path + ": the run is not a tumbler; the cell-size scan bins the drum's cross-section");
  if (cell_diameters.empty()) throw SceneError("dem mix: give at least one cell size (--cells)");
  double rmax = 0;
  for (const auto& sp : scene.species) rmax = std::max(rmax, sp.radius);
  const double R = 0.5 * scene.tumbler.diameter;
  for (const double c : cell_diameters)
    if (!(c > 0) || !std::isfinite(c) || c * 2 * rmax > scene.tumbler.diameter)
      throw SceneError("dem mix: cell size " + std::to_string(c) +
                       " large diameters: allowed > 0 and at most the drum's diameter (" +
                       std::to_string(scene.tumbler.diameter / (2 * rmax)) + ")");
  std::vector<CellSizeRow> rows;
  const int count = readSnapshotCount(index_path);
  for (int k = 0; k < count; ++k) {
    const SnapshotRecord s = readSnapshot(index_path, k);
    if (s.time < from_time) continue;
    std::vector<double> x(size_t(s.n())), y(size_t(s.n()));
    for (int i = 0; i < s.n(); ++i) {
      x[size_t(i)] = s.x[3 * size_t(i)];
      y[size_t(i)] = s.x[3 * size_t(i) + 1];
    }
    for (const double c : cell_diameters) {
      CellSizeRow r;
      r.time = s.time;
      r.cell_diameters = c;
      r.cell_size = c * 2 * rmax;
      r.stats = segregationStats(x, y, s.radius, s.species, R, r.cell_size);
      rows.push_back(r);
    }
  }
  return rows;
}

std::string cellSizeCsv(const std::vector<CellSizeRow>& rows) {
  std::ostringstream os;
  os << "time,cell_diameters,cell_size_m,is_li,is,random_floor,cells_used,mean_particles_per_cell\n";
  char line[320];
  for (const CellSizeRow& r : rows) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g\n", r.time, r.cell_diameters,
                  r.cell_size, r.stats.is_li, r.stats.is, r.stats.random_floor, r.stats.cells_used,
                  r.stats.mean_particles_per_cell);
    os << line;
  }
  return os.str();
}

}  // namespace dem
