#include "core/io/checkpoint.hpp"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <cstring>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/system/simulation.hpp"

namespace hemo::io {

namespace {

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

void quietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

template <typename T>
hid_t typeOf();
template <>
hid_t typeOf<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t typeOf<int32_t>() { return H5T_NATIVE_INT32; }
template <>
hid_t typeOf<uint32_t>() { return H5T_NATIVE_UINT32; }
template <>
hid_t typeOf<uint8_t>() { return H5T_NATIVE_UINT8; }
template <>
hid_t typeOf<int64_t>() { return H5T_NATIVE_INT64; }

template <typename T>
void writeArray(hid_t group, const char* name, const std::vector<T>& data, hsize_t width) {
  hsize_t dims[2] = {width ? data.size() / width : 0, width};
  Handle space(H5Screate_simple(width > 1 ? 2 : 1, dims, nullptr), H5Sclose);
  Handle set(H5Dcreate2(group, name, typeOf<T>(), space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (set.id < 0 || (!data.empty() && H5Dwrite(set.id, typeOf<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0))
    fail("checkpoint: writing '", name, "' failed");
}

template <typename T>
std::vector<T> readArray(const std::string& path, hid_t group, const char* name, size_t expected) {
  Handle set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (set.id < 0) fail(path, ": not a valid checkpoint (no dataset '", name, "')");
  Handle space(H5Dget_space(set.id), H5Sclose);
  hssize_t n = H5Sget_simple_extent_npoints(space.id);
  if (n < 0 || static_cast<size_t>(n) != expected)
    fail(path, ": dataset '", name, "' has ", n, " values, expected ", expected);
  std::vector<T> data(expected);
  if (expected && H5Dread(set.id, typeOf<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(path, ": reading '", name, "' failed (the file is truncated or corrupted)");
  return data;
}

template <typename T>
void writeScalar(hid_t where, const char* name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(where, name, typeOf<T>(), space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, typeOf<T>(), &value) < 0) fail("checkpoint: writing '", name, "' failed");
}

template <typename T>
T readScalar(const std::string& path, hid_t where, const char* name) {
  if (H5Aexists(where, name) <= 0) fail(path, ": not a valid checkpoint (no attribute '", name, "')");
  Handle attr(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
  T value{};
  if (attr.id < 0 || H5Aread(attr.id, typeOf<T>(), &value) < 0) fail(path, ": reading '", name, "' failed");
  return value;
}

void writeText(hid_t where, const char* name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, text.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(where, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, type.id, text.c_str()) < 0) fail("checkpoint: writing '", name, "' failed");
}

std::string readText(const std::string& path, hid_t where, const char* name) {
  if (H5Aexists(where, name) <= 0) fail(path, ": not a valid checkpoint (no attribute '", name, "')");
  Handle attr(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attr.id), H5Tclose);
  size_t size = H5Tget_size(type.id);
  if (size == 0 || size > (1u << 20)) fail(path, ": attribute '", name, "' is malformed");
  std::string text(size, '\0');
  Handle memType(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(memType.id, size);
  if (H5Aread(attr.id, memType.id, text.data()) < 0) fail(path, ": reading '", name, "' failed");
  text.resize(std::strlen(text.c_str()));
  return text;
}

std::string speciesSignature(const system::Simulation& sim) {
  std::ostringstream out;
  out.precision(17);
  for (int s = 0; s < sim.speciesCount(); ++s) out << sim.species(s).name << ' ' << sim.species(s).mass << '\n';
  return out.str();
}

std::string populationSignature(const system::Simulation& sim) {
  std::ostringstream out;
  for (const auto& p : sim.populations()) {
    out << p->name() << ' ' << p->cellCount() << ' ' << p->verticesPerCell();
    for (int c = 0; c < p->cellCount(); ++c) out << ' ' << p->firstId(c);
    out << '\n';
  }
  return out.str();
}

}  // namespace

void writeCheckpoint(const std::string& path, system::Simulation& sim) {
  quietErrors();
  sim.settleForCheckpoint();
  writeThroughTemporary(path, [&](const std::string& tmp) {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (file.id < 0) fail("checkpoint: cannot create '", tmp, "'");
    Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose);
    writeText(root.id, "hemodpd", "checkpoint");
    writeScalar<int32_t>(root.id, "format_version", kCheckpointVersion);
    const auto st = sim.state();
    writeScalar<int64_t>(root.id, "step", st.step);
    writeScalar<double>(root.id, "time", st.time);
    writeScalar<int64_t>(root.id, "seed", static_cast<int64_t>(sim.seed()));
    writeScalar<int64_t>(root.id, "fills", st.fills);
    writeScalar<int64_t>(root.id, "next_id", st.nextId);
    writeScalar<double>(root.id, "energy", st.energy);
    writeScalar<double>(root.id, "virial", st.virial);
    writeText(root.id, "species", speciesSignature(sim));
    writeText(root.id, "populations", populationSignature(sim));
    Handle group(H5Gcreate2(file.id, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    const auto& q = sim.particles();
    writeArray(group.id, "position", q.pos, 3);
    writeArray(group.id, "velocity", q.vel, 3);
    writeArray(group.id, "force", q.force, 3);
    writeArray(group.id, "image", q.image, 3);
    writeArray(group.id, "species", q.species, 1);
    writeArray(group.id, "id", q.id, 1);
    if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) fail("checkpoint: writing '", path, "' failed");
  });
}

void readCheckpoint(const std::string& path, system::Simulation& sim) {
  quietErrors();
  if (!std::filesystem::exists(path)) fail("restore: no checkpoint file '", path, "'");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    fail(path, ": not an HDF5 file, or truncated or corrupted");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file.id < 0) fail(path, ": cannot open (truncated or corrupted?)");
  Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose);
  if (H5Aexists(root.id, "hemodpd") <= 0 || readText(path, root.id, "hemodpd") != "checkpoint")
    fail(path, ": an HDF5 file, but not a hemodpd checkpoint");
  int version = readScalar<int32_t>(path, root.id, "format_version");
  if (version != kCheckpointVersion)
    fail(path, ": checkpoint format version ", version, ", this hemodpd reads version ", kCheckpointVersion);
  if (readText(path, root.id, "species") != speciesSignature(sim))
    fail(path, ": the checkpoint's species (", readText(path, root.id, "species"),
         ") differ from the simulation's (", speciesSignature(sim), ")");
  Handle group(H5Gopen2(file.id, "particles", H5P_DEFAULT), H5Gclose);
  if (group.id < 0) fail(path, ": not a valid checkpoint (no particles)");
  const size_t n = sim.count();
  {
    Handle ids(H5Dopen2(group.id, "id", H5P_DEFAULT), H5Dclose);
    if (ids.id < 0) fail(path, ": not a valid checkpoint (no particle ids)");
    Handle space(H5Dget_space(ids.id), H5Sclose);
    hssize_t stored = H5Sget_simple_extent_npoints(space.id);
    if (stored != static_cast<hssize_t>(n))
      fail(path, ": the checkpoint holds ", stored, " particles, the simulation ", n,
           " (rebuild the same set-up before restoring)");
  }
  if (readText(path, root.id, "populations") != populationSignature(sim))
    fail(path, ": the checkpoint's cell populations differ from the simulation's");
  if (static_cast<uint64_t>(readScalar<int64_t>(path, root.id, "seed")) != sim.seed())
    fail(path, ": the checkpoint was written with seed ", readScalar<int64_t>(path, root.id, "seed"),
         ", the simulation has seed ", sim.seed());
  system::Simulation::State st;
  st.step = readScalar<int64_t>(path, root.id, "step");
  st.time = readScalar<double>(path, root.id, "time");
  st.fills = readScalar<int64_t>(path, root.id, "fills");
  st.nextId = static_cast<uint32_t>(readScalar<int64_t>(path, root.id, "next_id"));
  st.energy = readScalar<double>(path, root.id, "energy");
  st.virial = readScalar<double>(path, root.id, "virial");
  system::Particles q;
  q.pos = readArray<double>(path, group.id, "position", 3 * n);
  q.vel = readArray<double>(path, group.id, "velocity", 3 * n);
  q.force = readArray<double>(path, group.id, "force", 3 * n);
  q.image = readArray<int32_t>(path, group.id, "image", 3 * n);
  q.species = readArray<uint8_t>(path, group.id, "species", n);
  q.id = readArray<uint32_t>(path, group.id, "id", n);
  sim.restoreState(st, std::move(q));
}

}  // namespace hemo::io
