// The intensity of segregation of a tumbler run's snapshots at several cell sizes: how much the
// measured IS, and a dry/wet comparison made with it, depend on the cells (`dem mix`). The source
// gives no cell size for eq. 6.11 ("multiple spot concentration measurements" on a photograph); the
// run itself uses `tumbler.segregation_cells` (default: cells of 3 large diameters). Host only.
#pragma once
#include <string>
#include <vector>

#include "analysis.hpp"

namespace dem {

struct CellSizeRow {
  double time = 0;            ///< [s] of the snapshot
  double cell_diameters = 0;  ///< cell side in large-particle diameters
  double cell_size = 0;       ///< [m]
  SegregationStats stats;     ///< segregationStats() of the snapshot at this cell size
};

/// Every snapshot of a tumbler run's particles.h5 index from `from_time` on, at each cell size
/// (in large-particle diameters, each > 0), binned as the run bins it (src/analysis.hpp). Throws
/// SceneError for a run that is not a tumbler or a bad cell size, std::runtime_error for an
/// unreadable index.
std::vector<CellSizeRow> cellSizeScan(const std::string& index_path, const std::vector<double>& cell_diameters,
                                      double from_time = 0.0);

/// The rows as CSV (header: time, cell_diameters, cell_size_m, is_li, is, random_floor, cells_used,
/// mean_particles_per_cell), 17 significant digits.
std::string cellSizeCsv(const std::vector<CellSizeRow>& rows);

}  // namespace dem
