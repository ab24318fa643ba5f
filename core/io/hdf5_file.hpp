#pragma once
// Small HDF5 helpers shared by the checkpoint and trajectory files (internal to core/io):
// handles that close themselves, typed arrays and scalar/text attributes. Every error names the
// file's kind ("checkpoint", "trajectory"), the file and the dataset or attribute.
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/base/error.hpp"

namespace hemo::io::h5 {

// Closes an HDF5 handle when it goes out of scope.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

// HDF5 prints its own error stack by default; ours are exceptions with a message instead.
inline void quietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// Which file an error is about: its kind and its path. With `checksummed`, datasets are
// written with HDF5's Fletcher32 checksum (verified by HDF5 on every read).
struct Where {
  std::string kind, path;
  bool checksummed = false;
};

template <typename T>
hid_t typeOf();
template <>
inline hid_t typeOf<double>() { return H5T_NATIVE_DOUBLE; }
template <>
inline hid_t typeOf<int32_t>() { return H5T_NATIVE_INT32; }
template <>
inline hid_t typeOf<uint32_t>() { return H5T_NATIVE_UINT32; }
template <>
inline hid_t typeOf<uint8_t>() { return H5T_NATIVE_UINT8; }
template <>
inline hid_t typeOf<int64_t>() { return H5T_NATIVE_INT64; }
template <>
inline hid_t typeOf<uint64_t>() {
  return H5T_NATIVE_UINT64;
}

// A dataset of data.size() / width rows of `width` values (one-dimensional when width is 1).
template <typename T>
void writeArray(const Where& w, hid_t group, const char* name, const std::vector<T>& data, hsize_t width) {
  hsize_t dims[2] = {width ? data.size() / width : 0, width};
  Handle space(H5Screate_simple(width > 1 ? 2 : 1, dims, nullptr), H5Sclose);
  Handle create(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (w.checksummed && dims[0] > 0) {
    // a checksum needs chunks: rows in chunks of at most 1 MiB
    hsize_t chunk[2] = {dims[0], width};
    const hsize_t rowBytes = sizeof(T) * (width ? width : 1);
    if (chunk[0] * rowBytes > (hsize_t(1) << 20))
      chunk[0] = std::max<hsize_t>(1, (hsize_t(1) << 20) / rowBytes);
    if (H5Pset_chunk(create.id, width > 1 ? 2 : 1, chunk) < 0 || H5Pset_fletcher32(create.id) < 0)
      fail(w.kind, ": cannot set up the checksum of '", name, "' in '", w.path, "'");
  }
  Handle set(H5Dcreate2(group, name, typeOf<T>(), space.id, H5P_DEFAULT, create.id, H5P_DEFAULT),
             H5Dclose);
  if (set.id < 0 || (!data.empty() && H5Dwrite(set.id, typeOf<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0))
    fail(w.kind, ": writing '", name, "' to '", w.path, "' failed");
}

// Reads a dataset that must hold `expected` values in all.
template <typename T>
std::vector<T> readArray(const Where& w, hid_t group, const char* name, size_t expected) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) fail(w.path, ": not a valid ", w.kind, " (no dataset '", name, "')");
  Handle set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (set.id < 0) fail(w.path, ": not a valid ", w.kind, " (no dataset '", name, "')");
  Handle space(H5Dget_space(set.id), H5Sclose);
  hssize_t n = H5Sget_simple_extent_npoints(space.id);
  if (n < 0 || static_cast<size_t>(n) != expected)
    fail(w.path, ": dataset '", name, "' has ", n, " values, expected ", expected);
  std::vector<T> data(expected);
  if (expected && H5Dread(set.id, typeOf<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(w.path, ": reading '", name, "' failed (the file is truncated or corrupted)");
  return data;
}

// The number of values in a dataset, or -1 where there is none.
inline long long arraySize(hid_t group, const char* name) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) return -1;
  Handle set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (set.id < 0) return -1;
  Handle space(H5Dget_space(set.id), H5Sclose);
  return H5Sget_simple_extent_npoints(space.id);
}

template <typename T>
void writeScalar(const Where& w, hid_t where, const char* name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(where, name, typeOf<T>(), space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, typeOf<T>(), &value) < 0)
    fail(w.kind, ": writing '", name, "' to '", w.path, "' failed");
}

template <typename T>
T readScalar(const Where& w, hid_t where, const char* name) {
  if (H5Aexists(where, name) <= 0) fail(w.path, ": not a valid ", w.kind, " (no attribute '", name, "')");
  Handle attr(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
  T value{};
  if (attr.id < 0 || H5Aread(attr.id, typeOf<T>(), &value) < 0) fail(w.path, ": reading '", name, "' failed");
  return value;
}

inline void writeText(const Where& w, hid_t where, const char* name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, text.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(where, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, type.id, text.c_str()) < 0)
    fail(w.kind, ": writing '", name, "' to '", w.path, "' failed");
}

inline std::string readText(const Where& w, hid_t where, const char* name) {
  if (H5Aexists(where, name) <= 0) fail(w.path, ": not a valid ", w.kind, " (no attribute '", name, "')");
  Handle attr(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attr.id), H5Tclose);
  size_t size = H5Tget_size(type.id);
  if (size == 0 || size > (1u << 20)) fail(w.path, ": attribute '", name, "' is malformed");
  std::string text(size, '\0');
  Handle memType(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(memType.id, size);
  if (H5Aread(attr.id, memType.id, text.data()) < 0) fail(w.path, ": reading '", name, "' failed");
  text.resize(std::strlen(text.c_str()));
  return text;
}

// A digest of every attribute (name and stored bytes) of the listed groups that exist, the
// attribute `skip` of the first group left out: a sum of FNV-1a hashes, so that the order in
// which attributes are stored does not matter. An attribute larger than 1 MiB is an error.
uint64_t attributeDigest(const Where& w, hid_t file, const std::vector<std::string>& groups,
                         const char* skip);

// Opens an existing hemodpd HDF5 file of the given kind read-only, with clear errors for a
// missing, foreign, truncated or corrupted file (the root attribute "hemodpd" names the kind).
hid_t openForReading(const Where& w);

}  // namespace hemo::io::h5
