// Particle snapshots in HDF5 (C API, serial HDF5 1.10) with an XDMF 3 sidecar for ParaView.
//
// Layout of an output directory DIR:
//   DIR/snapshots/snap_NNNNNN.h5   one self-contained file per snapshot (NNNNNN = 0,1,2,...):
//       /position (n x 3 double) [m], /velocity (n x 3) [m/s], /angular_velocity (n x 3) [rad/s],
//       /radius (n) [m], /species (n int32), /id (n int64), with conserved liquid /liquid (n) [m^3]
//       (each particle's free film); root attributes time [s] (double),
//       step (int64), index (int64).
//   DIR/particles.h5               the index: root attributes "scene" (TOML text, string),
//       "snapshot_count" (int64); datasets /index/time, /index/step; /snapshots/NNNNNN = HDF5
//       external links to snap_NNNNNN.h5:/ (so H5Dopen(f, "/snapshots/000002/position") works);
//       plus the extra tables given to writeTable (e.g. /impact/force_overlap, n x 2).
//   DIR/particles.xdmf             XDMF 3 temporal collection of Polyvertex grids (Time = snapshot
//       time) pointing at the per-snapshot files.
//
// Crash guarantee (SIGKILL at any instant): DIR/particles.h5 and DIR/particles.xdmf are always
// either absent or complete, and every snapshot they list is complete and readable. Why: HDF5 1.10
// without SWMR gives no guarantee for a file that is being modified when the process dies (its
// metadata cache may be half written even after H5Fflush), so no file this writer modifies is ever
// visible under its final name. Each file is written under "name.tmp", closed (H5Fclose flushes
// all of it), fsync'ed and rename(2)d into place; rename is atomic, so a reader sees the old or the
// new version. Snapshot files are never touched again; the index (small: links, times, steps and
// the extra tables) is rebuilt from memory and replaced after each snapshot, *after* the snapshot
// file is in place, so the count it claims is never ahead of the files. A kill can leave stray
// "*.tmp" files (ignored by readers, removed by the next writer) and, at most, one snapshot file
// that the index does not list yet. With overwrite, the new empty index is published before any
// old snapshot file is deleted, so the invariant holds across a restart too. The fsyncs extend the guarantee to a power cut on file systems
// that honour fsync. Cost: O(snapshots) to rewrite the index each time (microseconds per entry).
//
// Sources: HDF5 1.10 reference manual (H5Lcreate_external, H5Fflush); XDMF 3 model and format.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dem/types.hpp"

namespace dem {

/// One snapshot as plain host arrays (xyz interleaved, n rows). Real = float or double (dem::real);
/// everything is stored as double in the file. All pointers must be non-null when n > 0.
template <class Real>
struct SnapshotData {
  double time = 0;  ///< [s]
  long step = 0;
  int n = 0;
  const double* x = nullptr;        ///< n x 3 position [m]
  const Real* v = nullptr;          ///< n x 3 velocity [m/s]
  const Real* w = nullptr;          ///< n x 3 angular velocity [rad/s]
  const Real* radius = nullptr;     ///< n [m]
  const int* species = nullptr;     ///< n
  const std::int64_t* id = nullptr; ///< n global ids (dem::gid_t)
  const Real* liquid = nullptr;     ///< n free film volumes [m^3] (conserved liquid; null: none, not written)
};

class SnapshotWriter {
 public:
  /// Creates DIR (and DIR/snapshots). If DIR already holds output (particles.h5 or snapshot
  /// files), throws std::runtime_error unless `overwrite`, in which case those files are removed.
  /// `scene_text` is stored as the root string attribute "scene".
  SnapshotWriter(const std::string& dir, const std::string& scene_text, bool overwrite = false);

  /// Write one snapshot and republish index + XDMF. Returns the snapshot index. Throws
  /// std::invalid_argument on bad input (null arrays, n < 0, time NaN or before the previous one)
  /// and std::runtime_error on an HDF5 or file system failure.
  int write(const SnapshotData<double>& snap);
  int write(const SnapshotData<float>& snap);

  /// Store a named double table in particles.h5 at `path` (e.g. "impact/force_overlap"; groups
  /// are created), rows x cols with cols 1 (stored 1-D) or 2 (stored rows x 2). `column_names`
  /// (optional, one per column) is stored as the string attribute "columns" ("overlap,force").
  /// Writing the same path again replaces the table. The index is republished at once.
  void writeTable(const std::string& path, const std::vector<double>& data, int cols = 1,
                  const std::vector<std::string>& column_names = {});

  int count() const { return static_cast<int>(times_.size()); }
  const std::string& directory() const { return dir_; }
  std::string indexPath() const { return dir_ + "/particles.h5"; }
  std::string xdmfPath() const { return dir_ + "/particles.xdmf"; }
  /// Path of snapshot k relative to DIR ("snapshots/snap_000003.h5").
  static std::string snapshotRelPath(int k);

 private:
  struct Table {
    std::vector<double> data;
    int cols = 1;
    std::vector<std::string> column_names;
  };
  int writeDoubles(const SnapshotData<double>& snap, const double* v, const double* w, const double* liquid,
                   const double* radius);
  void publishIndex() const;
  void publishXdmf() const;

  std::string dir_;
  std::string scene_;
  std::vector<double> times_;
  std::vector<std::int64_t> steps_;
  std::vector<int> counts_;  ///< particles per snapshot (for the XDMF dimensions)
  std::vector<bool> liquid_;  ///< whether each snapshot has /liquid
  std::map<std::string, Table> tables_;
};

/// A snapshot read back from a particles.h5 index (for tests, restarts of analysis, tools).
struct SnapshotRecord {
  double time = 0;
  std::int64_t step = 0;
  std::vector<double> x, v, w, radius;  ///< x, v, w are n x 3 interleaved
  std::vector<int> species;
  std::vector<std::int64_t> id;
  int n() const { return static_cast<int>(radius.size()); }
};

/// Number of complete snapshots a particles.h5 index claims ("snapshot_count").
int readSnapshotCount(const std::string& index_path);
/// Read snapshot k through the index's external link /snapshots/NNNNNN. Throws std::runtime_error.
SnapshotRecord readSnapshot(const std::string& index_path, int k);
/// The root attribute "scene" of an index file.
std::string readSceneText(const std::string& index_path);

}  // namespace dem
