#include "checkpoint.hpp"

#include <hdf5.h>

#include <cstring>
#include <stdexcept>

#include "output/series.hpp"

namespace dem {

namespace {

constexpr const char* kFormat = "dem-checkpoint-1";

struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void add(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) { h ^= b[i]; h *= 1099511628211ULL; }
  }
  void add(const std::string& s) { add(s.data(), s.size()); add("\0", 1); }
};

void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("checkpoint " + path + ": " + what);
}

void writeAttrString(hid_t loc, const char* name, const std::string& v) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, v.size() > 0 ? v.size() : 1);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  const std::string data = v.empty() ? std::string(1, '\0') : v;
  H5Awrite(a, t, data.data());
  H5Aclose(a); H5Sclose(sp); H5Tclose(t);
}
template <class T>
void writeAttr(hid_t loc, const char* name, hid_t type, T v) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, &v);
  H5Aclose(a); H5Sclose(sp);
}
bool readAttrString(hid_t loc, const char* name, std::string& out) {
  if (H5Aexists(loc, name) <= 0) return false;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  const size_t n = H5Tget_size(t);
  std::string buf(n, '\0');
  hid_t mt = H5Tcopy(H5T_C_S1);
  H5Tset_size(mt, n);
  const herr_t rc = H5Aread(a, mt, buf.data());
  H5Tclose(mt); H5Tclose(t); H5Aclose(a);
  if (rc < 0) return false;
  out = buf.substr(0, buf.find('\0') == std::string::npos ? n : buf.find('\0'));
  return true;
}
template <class T>
bool readAttr(hid_t loc, const char* name, hid_t type, T& v) {
  if (H5Aexists(loc, name) <= 0) return false;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  const herr_t rc = H5Aread(a, type, &v);
  H5Aclose(a);
  return rc >= 0;
}

/// Link-creation properties that create the intermediate groups of "a/b/c".
hid_t intermediateGroups() {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

template <class T>
void writeData(hid_t file, const std::string& name, hid_t type, const std::vector<T>& v) {
  hid_t lcpl = intermediateGroups();
  const hsize_t n = v.size();
  hid_t sp = H5Screate_simple(1, &n, nullptr);
  hid_t d = H5Dcreate2(file, name.c_str(), type, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("cannot create dataset " + name);
  if (n > 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error("cannot write dataset " + name);
  H5Dclose(d); H5Sclose(sp); H5Pclose(lcpl);
}

template <class T>
void readData(const std::string& path, hid_t file, const std::string& name, hid_t type, std::vector<T>& out) {
  hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d < 0) fail(path, "dataset " + name + " is missing");
  hid_t sp = H5Dget_space(d);
  hsize_t n = 0;
  if (H5Sget_simple_extent_ndims(sp) != 1) fail(path, "dataset " + name + " has the wrong shape");
  H5Sget_simple_extent_dims(sp, &n, nullptr);
  out.resize(n);
  if (n > 0 && H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(path, "dataset " + name + " cannot be read (truncated or corrupt file)");
  H5Sclose(sp); H5Dclose(d);
}

/// Names listed in a string attribute "names" of group g, separated by '\n'.
std::vector<std::string> splitNames(const std::string& s) {
  std::vector<std::string> v;
  size_t a = 0;
  while (a < s.size()) {
    size_t b = s.find('\n', a);
    if (b == std::string::npos) b = s.size();
    if (b > a) v.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return v;
}
template <class M>
std::string joinNames(const M& m) {
  std::string s;
  for (const auto& [k, v] : m) s += k + "\n";
  return s;
}

}  // namespace

std::uint64_t checkpointChecksum(const Checkpoint& c) {
  Fnv f;
  f.add(c.scene_text);
  f.add(c.model);
  f.add(&c.time, sizeof c.time);
  f.add(&c.step, sizeof c.step);
  f.add(&c.rebuilds, sizeof c.rebuilds);
  f.add(&c.builds, sizeof c.builds);
  for (const auto& [k, v] : c.f64) { f.add(k); f.add(v.data(), v.size() * sizeof(double)); }
  for (const auto& [k, v] : c.i64) { f.add(k); f.add(v.data(), v.size() * sizeof(std::int64_t)); }
  for (const auto& [k, v] : c.bytes) { f.add(k); f.add(v.data(), v.size()); }
  return f.h;
}

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  const std::string tmp = path + ".tmp";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) fail(path, "cannot create " + tmp);
  try {
    writeAttrString(file, "format", kFormat);
    writeAttrString(file, "scene", c.scene_text);
    writeAttrString(file, "model", c.model);
    writeAttr(file, "time", H5T_NATIVE_DOUBLE, c.time);
    writeAttr(file, "step", H5T_NATIVE_INT64, c.step);
    writeAttr(file, "rebuilds", H5T_NATIVE_INT64, c.rebuilds);
    writeAttr(file, "builds", H5T_NATIVE_INT64, c.builds);
    writeAttrString(file, "f64_names", joinNames(c.f64));
    writeAttrString(file, "i64_names", joinNames(c.i64));
    writeAttrString(file, "bytes_names", joinNames(c.bytes));
    for (const auto& [k, v] : c.f64) writeData(file, "f64/" + k, H5T_NATIVE_DOUBLE, v);
    for (const auto& [k, v] : c.i64) writeData(file, "i64/" + k, H5T_NATIVE_INT64, v);
    for (const auto& [k, v] : c.bytes) writeData(file, "bytes/" + k, H5T_NATIVE_UINT8, v);
    writeAttr(file, "checksum", H5T_NATIVE_UINT64, checkpointChecksum(c));  // last: marks completion
  } catch (const std::exception& e) {
    H5Fclose(file);
    fail(path, e.what());
  }
  if (H5Fclose(file) < 0) fail(path, "cannot close " + tmp);
  commitFile(tmp, path);
}

Checkpoint readCheckpoint(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0) fail(path, "not an HDF5 file (missing, truncated or corrupt)");
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) fail(path, "cannot open (truncated or corrupt)");
  Checkpoint c;
  std::uint64_t stored = 0;
  std::string format, fn, in, bn;
  try {
    if (!readAttrString(file, "format", format) || format != kFormat)
      fail(path, "not a dem checkpoint (format attribute '" + format + "', expected '" + kFormat + "')");
    if (!readAttr(file, "checksum", H5T_NATIVE_UINT64, stored))
      fail(path, "incomplete: no checksum (the writer did not finish)");
    if (!readAttrString(file, "scene", c.scene_text) || !readAttrString(file, "model", c.model) ||
        !readAttr(file, "time", H5T_NATIVE_DOUBLE, c.time) || !readAttr(file, "step", H5T_NATIVE_INT64, c.step) ||
        !readAttr(file, "rebuilds", H5T_NATIVE_INT64, c.rebuilds) ||
        !readAttr(file, "builds", H5T_NATIVE_INT64, c.builds) || !readAttrString(file, "f64_names", fn) ||
        !readAttrString(file, "i64_names", in) || !readAttrString(file, "bytes_names", bn))
      fail(path, "a header attribute is missing or unreadable");
    for (const auto& k : splitNames(fn)) readData(path, file, "f64/" + k, H5T_NATIVE_DOUBLE, c.f64[k]);
    for (const auto& k : splitNames(in)) readData(path, file, "i64/" + k, H5T_NATIVE_INT64, c.i64[k]);
    for (const auto& k : splitNames(bn)) readData(path, file, "bytes/" + k, H5T_NATIVE_UINT8, c.bytes[k]);
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  H5Fclose(file);
  if (checkpointChecksum(c) != stored) fail(path, "checksum mismatch: the file is corrupt; it was not used");
  return c;
}

}  // namespace dem
