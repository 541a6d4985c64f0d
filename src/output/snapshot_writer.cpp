// HDF5 + XDMF snapshot output; the file layout and the crash guarantee are described in
// snapshot_writer.hpp.
#include "output/snapshot_writer.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "output/series.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

/// Owns one HDF5 identifier and closes it with the matching H5*close.
struct H5Handle {
  hid_t id = -1;
  herr_t (*closer)(hid_t) = nullptr;
  H5Handle(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(i), closer(c) {
    if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  ~H5Handle() {
    if (id >= 0) closer(id);
  }
  operator hid_t() const { return id; }
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

/// Write a rows x cols (cols == 1: 1-D) dataset of `type` at `name` below `loc`.
void writeDataset(hid_t loc, const std::string& name, hid_t type, const void* data, hsize_t rows,
                  hsize_t cols, hid_t lcpl = H5P_DEFAULT) {
  hsize_t dims[2] = {rows, cols};
  H5Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose, "H5Screate " + name);
  H5Handle set(H5Dcreate2(loc, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose, "H5Dcreate " + name);
  if (rows * cols > 0) check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "H5Dwrite " + name);
}

template <class T>
void writeScalarAttribute(hid_t loc, const char* name, hid_t type, T value) {
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  H5Handle attr(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                std::string("H5Acreate ") + name);
  check(H5Awrite(attr, type, &value), std::string("H5Awrite ") + name);
}

void writeStringAttribute(hid_t loc, const char* name, const std::string& text) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
  check(H5Tset_size(type, text.empty() ? 1 : text.size()), "H5Tset_size");
  check(H5Tset_strpad(type, H5T_STR_NULLPAD), "H5Tset_strpad");
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  H5Handle attr(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                std::string("H5Acreate ") + name);
  const std::string buffer = text.empty() ? std::string(1, '\0') : text;
  check(H5Awrite(attr, type, buffer.data()), std::string("H5Awrite ") + name);
}

std::string readStringAttribute(hid_t loc, const char* name) {
  H5Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, std::string("H5Aopen ") + name);
  H5Handle type(H5Aget_type(attr), H5Tclose, "H5Aget_type");
  if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0)
    throw std::runtime_error(std::string("attribute ") + name + " is not a fixed-length string");
  std::string text(H5Tget_size(type), '\0');
  check(H5Aread(attr, type, text.data()), std::string("H5Aread ") + name);
  text.resize(text.find('\0') == std::string::npos ? text.size() : text.find('\0'));
  return text;
}

template <class T>
T readScalarAttribute(hid_t loc, const char* name, hid_t mem_type) {
  H5Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, std::string("H5Aopen ") + name);
  T value{};
  check(H5Aread(attr, mem_type, &value), std::string("H5Aread ") + name);
  return value;
}

/// Read a dataset of `expect_cols` columns (1 = 1-D) into `out`; returns its row count.
template <class T>
hsize_t readDataset(hid_t loc, const char* name, hid_t mem_type, hsize_t expect_cols,
                    std::vector<T>& out) {
  H5Handle set(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose, std::string("H5Dopen ") + name);
  H5Handle space(H5Dget_space(set), H5Sclose, "H5Dget_space");
  hsize_t dims[2] = {0, 1};
  int rank = H5Sget_simple_extent_ndims(space);
  if (rank != (expect_cols == 1 ? 1 : 2)) throw std::runtime_error(std::string("dataset ") + name + ": wrong rank");
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank == 2 && dims[1] != expect_cols) throw std::runtime_error(std::string("dataset ") + name + ": wrong width");
  out.assign(dims[0] * expect_cols, T{});
  if (!out.empty()) check(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), std::string("H5Dread ") + name);
  return dims[0];
}

std::string sixDigits(int k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", k);
  return buf;
}

std::string fmt17(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string SnapshotWriter::snapshotRelPath(int k) { return "snapshots/snap_" + sixDigits(k) + ".h5"; }

SnapshotWriter::SnapshotWriter(const std::string& dir, const std::string& scene_text, bool overwrite)
    : dir_(dir.empty() ? std::string(".") : dir), scene_(scene_text) {
  makeDirectories(dir_ + "/snapshots");
  std::vector<fs::path> old_snapshots;
  bool has_output = fs::exists(indexPath());
  for (const auto& entry : fs::directory_iterator(dir_ + "/snapshots")) {
    if (entry.path().filename().string().rfind("snap_", 0) != 0) continue;
    old_snapshots.push_back(entry.path());
    has_output |= entry.path().extension() != ".tmp";  // a stray temp file is not output
  }
  if (has_output && !overwrite)
    throw std::runtime_error("SnapshotWriter: '" + dir_ +
                             "' already holds snapshot output (pass overwrite = true to replace it)");
  // Publish the empty index and sidecar *before* deleting old snapshot files: no index that
  // lists a file ever exists without that file, even if this process is killed in between.
  publishIndex();
  publishXdmf();
  for (const auto& p : old_snapshots) fs::remove(p);
}

int SnapshotWriter::write(const SnapshotData<double>& s) { return writeDoubles(s, s.v, s.w, s.liquid, s.radius); }

int SnapshotWriter::write(const SnapshotData<float>& s) {
  if (s.n < 0) throw std::invalid_argument("SnapshotWriter::write: n < 0");
  const std::size_t n = static_cast<std::size_t>(s.n);
  if (n > 0 && (!s.v || !s.w || !s.radius))
    throw std::invalid_argument("SnapshotWriter::write: null velocity, angular velocity or radius");
  std::vector<double> v(s.v, s.v + 3 * n), w(s.w, s.w + 3 * n), r(s.radius, s.radius + n);
  std::vector<double> liq = s.liquid ? std::vector<double>(s.liquid, s.liquid + n) : std::vector<double>();
  SnapshotData<double> d{s.time, s.step, s.n, s.x, nullptr, nullptr, nullptr, s.species, s.id};
  return writeDoubles(d, v.data(), w.data(), s.liquid ? liq.data() : nullptr, r.data());
}

int SnapshotWriter::writeDoubles(const SnapshotData<double>& s, const double* v, const double* w, const double* liquid,
                                 const double* radius) {
  if (s.n < 0) throw std::invalid_argument("SnapshotWriter::write: n < 0");
  if (s.n > 0 && (!s.x || !v || !w || !radius || !s.species || !s.id))
    throw std::invalid_argument("SnapshotWriter::write: a required array is null");
  if (!std::isfinite(s.time) || (!times_.empty() && s.time < times_.back()))
    throw std::invalid_argument("SnapshotWriter::write: time " + fmt17(s.time) +
                                " is not finite or is before the previous snapshot");
  const int k = count();
  const std::string final_path = dir_ + "/" + snapshotRelPath(k);
  const std::string tmp = final_path + ".tmp";
  const hsize_t n = static_cast<hsize_t>(s.n);
  {
    H5Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "H5Fcreate " + tmp);
    writeDataset(file, "position", H5T_NATIVE_DOUBLE, s.x, n, 3);
    writeDataset(file, "velocity", H5T_NATIVE_DOUBLE, v, n, 3);
    writeDataset(file, "angular_velocity", H5T_NATIVE_DOUBLE, w, n, 3);
    writeDataset(file, "radius", H5T_NATIVE_DOUBLE, radius, n, 1);
    writeDataset(file, "species", H5T_NATIVE_INT, s.species, n, 1);
    writeDataset(file, "id", H5T_NATIVE_INT64, s.id, n, 1);
    if (liquid) writeDataset(file, "liquid", H5T_NATIVE_DOUBLE, liquid, n, 1);
    writeScalarAttribute(file, "time", H5T_NATIVE_DOUBLE, s.time);
    writeScalarAttribute(file, "step", H5T_NATIVE_INT64, static_cast<std::int64_t>(s.step));
    writeScalarAttribute(file, "index", H5T_NATIVE_INT64, static_cast<std::int64_t>(k));
    check(H5Fflush(file, H5F_SCOPE_LOCAL), "H5Fflush");
  }  // H5Fclose: everything is on disk (page cache) before the rename
  commitFile(tmp, final_path);
  times_.push_back(s.time);
  steps_.push_back(s.step);
  counts_.push_back(s.n);
  liquid_.push_back(liquid != nullptr);
  publishIndex();  // only now does the index claim snapshot k
  publishXdmf();
  return k;
}

void SnapshotWriter::writeTable(const std::string& path, const std::vector<double>& data, int cols,
                                const std::vector<std::string>& column_names) {
  if (cols != 1 && cols != 2) throw std::invalid_argument("SnapshotWriter::writeTable: cols must be 1 or 2");
  if (data.size() % static_cast<std::size_t>(cols) != 0)
    throw std::invalid_argument("SnapshotWriter::writeTable: data size is not a multiple of cols");
  if (!column_names.empty() && column_names.size() != static_cast<std::size_t>(cols))
    throw std::invalid_argument("SnapshotWriter::writeTable: need one column name per column");
  std::string key = path;
  while (!key.empty() && key.front() == '/') key.erase(0, 1);
  if (key.empty() || key.rfind("snapshots", 0) == 0 || key.rfind("index", 0) == 0)
    throw std::invalid_argument("SnapshotWriter::writeTable: path '" + path + "' is empty or reserved");
  tables_[key] = Table{data, cols, column_names};
  publishIndex();
}

void SnapshotWriter::publishIndex() const {
  const std::string final_path = indexPath();
  const std::string tmp = final_path + ".tmp";
  {
    // The 1.8+ object format stores attributes densely, so a scene text over 64 KiB still fits.
    H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate fapl");
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST), "H5Pset_libver_bounds");
    H5Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose, "H5Fcreate " + tmp);
    writeStringAttribute(file, "scene", scene_);
    H5Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "H5Pcreate lcpl");
    check(H5Pset_create_intermediate_group(lcpl, 1), "H5Pset_create_intermediate_group");
    writeDataset(file, "index/time", H5T_NATIVE_DOUBLE, times_.data(), times_.size(), 1, lcpl);
    writeDataset(file, "index/step", H5T_NATIVE_INT64, steps_.data(), steps_.size(), 1, lcpl);
    H5Handle group(H5Gcreate2(file, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "H5Gcreate snapshots");
    for (int k = 0; k < count(); ++k)
      check(H5Lcreate_external(snapshotRelPath(k).c_str(), "/", group, sixDigits(k).c_str(),
                               H5P_DEFAULT, H5P_DEFAULT), "H5Lcreate_external");
    for (const auto& [key, t] : tables_) {
      const hsize_t rows = t.data.size() / static_cast<std::size_t>(t.cols);
      writeDataset(file, key, H5T_NATIVE_DOUBLE, t.data.data(), rows, static_cast<hsize_t>(t.cols), lcpl);
      if (!t.column_names.empty()) {
        std::string joined;
        for (const auto& c : t.column_names) joined += (joined.empty() ? "" : ",") + c;
        H5Handle set(H5Dopen2(file, key.c_str(), H5P_DEFAULT), H5Dclose, "H5Dopen " + key);
        writeStringAttribute(set, "columns", joined);
      }
    }
    writeScalarAttribute(file, "snapshot_count", H5T_NATIVE_INT64, static_cast<std::int64_t>(count()));
    check(H5Fflush(file, H5F_SCOPE_LOCAL), "H5Fflush");
  }
  commitFile(tmp, final_path);
}

void SnapshotWriter::publishXdmf() const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (int k = 0; k < count(); ++k) {
    const std::string file = snapshotRelPath(k);
    const int n = counts_[k];
    auto item = [&](const std::string& dims, const char* type, int precision, const char* name) {
      std::ostringstream d;
      d << "     <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\""
        << precision << "\" Format=\"HDF\">" << file << ":/" << name << "</DataItem>\n";
      return d.str();
    };
    const std::string n3 = std::to_string(n) + " 3", n1 = std::to_string(n);
    x << "   <Grid Name=\"snap_" << sixDigits(k) << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << fmt17(times_[k]) << "\"/>\n"
      // One polyvertex cell over all n points, connectivity implicit (0..n-1).
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"1\" NodesPerElement=\"" << n << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n" << item(n3, "Float", 8, "position") << "    </Geometry>\n";
    const struct { const char* name; const char* kind; const char* type; int prec; bool vec; } attrs[] = {
        {"velocity", "Vector", "Float", 8, true},     {"angular_velocity", "Vector", "Float", 8, true},
        {"radius", "Scalar", "Float", 8, false},      {"species", "Scalar", "Int", 4, false},
        {"id", "Scalar", "Int", 8, false},            {"liquid", "Scalar", "Float", 8, false}};
    for (const auto& a : attrs) {
      if (std::string(a.name) == "liquid" && !liquid_[k]) continue;
      x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\"" << a.kind << "\" Center=\"Node\">\n"
        << item(a.vec ? n3 : n1, a.type, a.prec, a.name) << "    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  writeTextAtomic(xdmfPath(), x.str());
}

// ------------------------------------------------------------------------------------ readers

int readSnapshotCount(const std::string& index_path) {
  H5Handle file(H5Fopen(index_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "H5Fopen " + index_path);
  return static_cast<int>(readScalarAttribute<std::int64_t>(file, "snapshot_count", H5T_NATIVE_INT64));
}

std::string readSceneText(const std::string& index_path) {
  H5Handle file(H5Fopen(index_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "H5Fopen " + index_path);
  return readStringAttribute(file, "scene");
}

SnapshotRecord readSnapshot(const std::string& index_path, int k) {
  H5Handle file(H5Fopen(index_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "H5Fopen " + index_path);
  const std::string name = "/snapshots/" + sixDigits(k);
  H5Handle snap(H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose, "H5Gopen " + name);  // follows the link
  SnapshotRecord r;
  r.time = readScalarAttribute<double>(snap, "time", H5T_NATIVE_DOUBLE);
  r.step = readScalarAttribute<std::int64_t>(snap, "step", H5T_NATIVE_INT64);
  const hsize_t n = readDataset(snap, "radius", H5T_NATIVE_DOUBLE, 1, r.radius);
  const hsize_t rows[] = {readDataset(snap, "position", H5T_NATIVE_DOUBLE, 3, r.x),
                          readDataset(snap, "velocity", H5T_NATIVE_DOUBLE, 3, r.v),
                          readDataset(snap, "angular_velocity", H5T_NATIVE_DOUBLE, 3, r.w),
                          readDataset(snap, "species", H5T_NATIVE_INT, 1, r.species),
                          readDataset(snap, "id", H5T_NATIVE_INT64, 1, r.id)};
  for (hsize_t m : rows)
    if (m != n) throw std::runtime_error("readSnapshot: datasets of " + name + " differ in length");
  return r;
}

}  // namespace dem
