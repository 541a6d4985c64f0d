// `dem mix` (src/analysis/cell_size.hpp): the IS of a tumbler run's snapshots at other cell sizes.
// At the run's own cell size it must give the IS the run wrote in series.csv at the same instants
// (the same analysis of the same state, read back from the HDF5 snapshots); other sizes must change
// it; bad input is refused with the file, the value and what is allowed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "analysis/cell_size.hpp"
#include "output/series.hpp"
#include "run.hpp"
#include "scene.hpp"

namespace t_cell_size {  // one namespace per file: the tests compile in unity batches

namespace fs = std::filesystem;

std::string runOf(const std::string& scene, const std::vector<std::string>& sets, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dem_cell_size_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  const dem::Scene sc = dem::loadScene(std::string(DEM_SOURCE_DIR) + "/scenes/" + scene, sets);
  dem::RunOptions opt;
  opt.out_dir = dir.string();
  opt.quiet = true;
  opt.backend = dem::defaultBackend();
  dem::runScene(sc, opt);
  return dir.string();
}

/// A short run of the default tumbler with a snapshot at every series row.
std::string shortTumblerRun(const std::string& name) {
  return runOf("tumbler.toml", {"tumbler.revolutions=0.01", "run.series_interval=0.005", "run.snapshot_interval=0.005"},
               name);
}

TEST(CellSize, AtTheRunsOwnCellSizeTheScanGivesTheSeriesIsAndOtherSizesChangeIt) {
  const std::string dir = shortTumblerRun("own");
  // The run's cells: 3 large diameters (segregation_cells unset).
  const auto rows = dem::cellSizeScan(dir + "/particles.h5", {3.0, 1.0, 6.0});
  const dem::CsvTable series = dem::readCsv(dir + "/series.csv");
  int t_col = -1, is_col = -1;
  for (int k = 0; k < int(series.columns.size()); ++k) {
    if (series.columns[size_t(k)] == "time") t_col = k;
    if (series.columns[size_t(k)] == "is_li") is_col = k;
  }
  ASSERT_GE(t_col, 0);
  ASSERT_GE(is_col, 0);
  std::map<double, double> is_at;
  for (const auto& r : series.rows) is_at[r[size_t(t_col)]] = r[size_t(is_col)];
  int matched = 0, changed = 0;
  std::map<double, std::map<double, double>> scan;  // time -> cells -> is_li
  for (const auto& r : rows) scan[r.time][r.cell_diameters] = r.stats.is_li;
  for (const auto& [t, by_cell] : scan) {
    ASSERT_EQ(by_cell.size(), 3u);
    const auto it = is_at.find(t);
    if (it == is_at.end()) continue;
    ++matched;
    // The same stats of the same state; the snapshot lists particles in id order, the run in memory
    // order, so the sums may differ in the last bits.
    EXPECT_NEAR(by_cell.at(3.0), it->second, 1e-12 * it->second) << "t = " << t;
    if (std::fabs(by_cell.at(1.0) - by_cell.at(3.0)) > 1e-3 && std::fabs(by_cell.at(6.0) - by_cell.at(3.0)) > 1e-3)
      ++changed;
  }
  EXPECT_GE(matched, 3) << "snapshots at the series rows' instants";
  EXPECT_EQ(changed, matched) << "cells of 1 and 6 large diameters must give another IS than 3";
  // --from drops the earlier snapshots.
  const double t_last = scan.rbegin()->first;
  for (const auto& r : dem::cellSizeScan(dir + "/particles.h5", {3.0}, t_last)) EXPECT_GE(r.time, t_last);
  const std::string csv = dem::cellSizeCsv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time,cell_diameters,cell_size_m,is_li,is,random_floor,cells_used,mean_particles_per_cell");
}

TEST(CellSize, BadCellSizesAndNonTumblerRunsAreRefused) {
  const std::string dir = shortTumblerRun("bad");
  const std::string index = dir + "/particles.h5";
  for (const double bad : {0.0, -1.0, 1e6}) {
    try {
      dem::cellSizeScan(index, {bad});
      ADD_FAILURE() << "cell size " << bad << " accepted";
    } catch (const dem::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("allowed > 0 and at most the drum's diameter"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(dem::cellSizeScan(index, {}), dem::SceneError);
  EXPECT_THROW(dem::cellSizeScan(dir + "/no_such.h5", {3.0}), std::runtime_error);
  const std::string impact = runOf("impact_spheres.toml", {}, "impact");
  try {
    dem::cellSizeScan(impact + "/particles.h5", {3.0});
    ADD_FAILURE() << "an impact run accepted";
  } catch (const dem::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a tumbler"), std::string::npos) << e.what();
  }
}

}  // namespace t_cell_size
