#include "core/io/trajectory.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <type_traits>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/io/hdf5_file.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::io {

using namespace h5;

namespace {

const char* kKind = "trajectory";

std::string frameName(long long k) {
  char name[32];
  std::snprintf(name, sizeof name, "frames/%06lld", k);
  return name;
}

std::string trianglesName(long long cells) { return "topology/triangles_" + std::to_string(cells); }

// What a trajectory stores of a field: values per row, and its XDMF number type and precision.
struct FieldKind {
  std::string name;
  int width;
  const char* type;
  int precision;
};

// Every field a trajectory can hold: the position (wrapped, or the cell's gathered vertices) and
// the unwrapped one, the particles' traced fields (system::Particles::forEachField), cell_id.
const std::vector<FieldKind>& fieldKinds() {
  static const std::vector<FieldKind> kinds = [] {
    std::vector<FieldKind> out{{"position", 3, "Float", 8}, {"unwrapped", 3, "Float", 8}};
    system::Particles{}.forEachField([&](const system::FieldInfo& f, const auto& array) {
      using T = typename std::decay_t<decltype(array)>::value_type;
      if (!f.traced) return;
      if constexpr (std::is_floating_point_v<T>) out.push_back({f.name, f.width, "Float", 8});
      else if constexpr (std::is_same_v<T, uint32_t>) out.push_back({f.name, f.width, "UInt", 4});
      else out.push_back({f.name, f.width, "Int", 4});  // smaller integers are stored as int32
    });
    out.push_back({"cell_id", 1, "Int", 4});
    return out;
  }();
  return kinds;
}

const FieldKind& fieldKind(const std::string& field) {
  for (const auto& k : fieldKinds())
    if (k.name == field) return k;
  fail("trajectory: unknown field '", field, "'");
}

bool isVector(const std::string& field) { return fieldKind(field).width == 3; }

// The rows' values of a traced particle field (an integer type narrower than 32 bits as int32).
template <typename T>
auto rowValues(const std::vector<T>& array, int width, const std::vector<uint32_t>& rows) {
  using Stored = std::conditional_t<std::is_floating_point_v<T> || std::is_same_v<T, uint32_t>, T, int32_t>;
  std::vector<Stored> v(width * rows.size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (int a = 0; a < width; ++a) v[width * r + a] = static_cast<Stored>(array[width * size_t(rows[r]) + a]);
  return v;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ",") + s;
  return out;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

const std::vector<std::string>& trajectoryFields() {
  static const std::vector<std::string> fields = [] {
    std::vector<std::string> out;
    for (const auto& k : fieldKinds()) out.push_back(k.name);
    return out;
  }();
  return fields;
}

TrajectoryWriter::TrajectoryWriter(std::string path, const system::Simulation& sim,
                                   std::vector<std::string> fields, std::vector<int> species,
                                   std::shared_ptr<const cells::MembranePopulation> membranes)
    : path_(std::move(path)), species_(std::move(species)), membranes_(std::move(membranes)) {
  quietErrors();
  if (path_.empty()) fail("trajectory: the path is empty");
  if (membranes_ && !species_.empty()) fail("trajectory: give either species or cells, not both");
  // position first, then the asked fields in the order given, each once
  fields_.push_back("position");
  for (const auto& f : fields) {
    const auto& known = trajectoryFields();
    if (std::find(known.begin(), known.end(), f) == known.end())
      fail("trajectory: unknown field '", f, "' (known: ", join(known), ")");
    if (f == "cell_id" && !membranes_) fail("trajectory: the field 'cell_id' exists only for cells");
    if (std::find(fields_.begin(), fields_.end(), f) == fields_.end()) fields_.push_back(f);
  }
  if (membranes_) {
    trianglesPerCell_ = static_cast<long long>(membranes_->mesh().triangles().size());
  } else if (species_.empty()) {
    for (int s = 0; s < sim.speciesCount(); ++s)
      if (!sim.species(s).frozen) species_.push_back(s);
  }
  std::vector<std::string> names;
  if (membranes_) names.push_back(sim.species(membranes_->species()).name);
  for (int s : species_) names.push_back(sim.species(s).name);
  auto create = [&] {
    writeThroughTemporary(path_, [&](const std::string& tmp) {
      const Where w{kKind, path_};
      Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
      if (file.id < 0) fail("trajectory: cannot create '", tmp, "'");
      Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose);
      writeText(w, root.id, "hemodpd", kKind);
      writeScalar<int32_t>(w, root.id, "format_version", kTrajectoryVersion);
      writeText(w, root.id, "content", membranes_ ? "cells" : "particles");
      writeText(w, root.id, "fields", join(fields_));
      writeText(w, root.id, "species", join(names));
      const auto& L = sim.box().lengths();
      writeArray(w, root.id, "box", std::vector<double>(L.begin(), L.end()), 1);
      Handle frames(H5Gcreate2(file.id, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
      if (frames.id < 0 || H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0)
        fail("trajectory: writing '", path_, "' failed");
    });
    writeXdmf();
  };
  if (sim.domain()) {
    parallel::onRoot(create);
  } else {
    create();
  }
}

TrajectoryWriter::Rows TrajectoryWriter::frameRows(const system::Box& box,
                                                   const system::Particles& p) const {
  Rows out;
  std::vector<uint32_t>& rows = out.index;
  std::vector<double>& position = out.position;
  if (membranes_) {
    out.cells = membranes_->cellCount();
    std::vector<mesh::Vec3> x;
    std::vector<uint32_t> index;
    for (int c = 0; c < out.cells; ++c) {
      membranes_->gather(c, box, p, x, nullptr, index);
      for (size_t k = 0; k < x.size(); ++k) {
        rows.push_back(index[k]);
        position.insert(position.end(), {x[k].x(), x[k].y(), x[k].z()});
        out.cellId.push_back(c);
      }
    }
  } else {
    for (size_t i = 0; i < p.size(); ++i)
      if (std::find(species_.begin(), species_.end(), p.species[i]) != species_.end())
        rows.push_back(static_cast<uint32_t>(i));
    std::sort(rows.begin(), rows.end(), [&](uint32_t a, uint32_t b) { return p.id[a] < p.id[b]; });
    position.resize(3 * rows.size());
    for (size_t r = 0; r < rows.size(); ++r)
      for (int a = 0; a < 3; ++a) {
        double x = p.pos[3 * size_t(rows[r]) + a];
        int image = 0;
        box.wrap(a, x, image);
        position[3 * r + a] = x;
      }
  }
  return out;
}

void TrajectoryWriter::write(const system::Simulation& sim) {
  std::pair<long long, long long> written{0, 0};
  if (sim.domain()) {
    // over several ranks: every rank's particles on rank 0, which appends the frame
    const system::Particles all = sim.gatheredOnRoot();
    parallel::onRoot([&] { written = appendFrame(sim, all); });
  } else {
    written = appendFrame(sim, sim.particles());
  }
  times_.push_back(sim.time());
  counts_.push_back(written.first);
  cellCounts_.push_back(written.second);
  if (sim.domain()) {
    parallel::onRoot([&] { writeXdmf(); });
  } else {
    writeXdmf();
  }
}

std::pair<long long, long long> TrajectoryWriter::appendFrame(const system::Simulation& sim,
                                                              const system::Particles& p) {
  const auto& box = sim.box();
  const Rows collected = frameRows(box, p);
  const std::vector<uint32_t>& rows = collected.index;
  const std::vector<double>& position = collected.position;
  const std::vector<int32_t>& cellId = collected.cellId;
  const long long cells = collected.cells;
  const size_t n = rows.size();
  const long long frame = frames();
  const Where w{kKind, path_};
  {
    quietErrors();
    if (!std::filesystem::exists(path_)) fail("trajectory: the file '", path_, "' has gone");
    Handle file(H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    if (file.id < 0) fail("trajectory: cannot open '", path_, "' to append a frame");
    // a leftover of a frame that failed halfway is replaced
    if (H5Lexists(file.id, frameName(frame).c_str(), H5P_DEFAULT) > 0) H5Ldelete(file.id, frameName(frame).c_str(), H5P_DEFAULT);
    Handle group(H5Gcreate2(file.id, frameName(frame).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (group.id < 0) fail("trajectory: cannot add frame ", frame, " to '", path_, "'");
    // a frame that fails halfway is taken out again, so that the file stays readable
    struct Unfinished {
      hid_t file;
      std::string name;
      bool done = false;
      ~Unfinished() {
        if (!done) H5Ldelete(file, name.c_str(), H5P_DEFAULT);
      }
    } unfinished{file.id, frameName(frame)};
    writeScalar<int64_t>(w, group.id, "step", sim.step());
    writeScalar<double>(w, group.id, "time", sim.time());
    writeScalar<int64_t>(w, group.id, "count", static_cast<int64_t>(n));
    if (membranes_) writeScalar<int64_t>(w, group.id, "cells", cells);
    for (const auto& f : fields_) {
      if (f == "position") {
        writeArray(w, group.id, "position", position, 3);
      } else if (f == "unwrapped") {
        std::vector<double> v(3 * n);
        for (size_t r = 0; r < n; ++r)
          for (int a = 0; a < 3; ++a) {
            const size_t at = 3 * size_t(rows[r]) + a;
            v[3 * r + a] = p.pos[at] + p.image[at] * box.length(a);
          }
        writeArray(w, group.id, "unwrapped", v, 3);
      } else if (f == "cell_id") {
        writeArray(w, group.id, "cell_id", cellId, 1);
      } else {
        // a traced particle field, by its name in the field list
        p.forEachField([&](const system::FieldInfo& info, const auto& array) {
          if (info.traced && f == info.name)
            writeArray(w, group.id, f.c_str(), rowValues(array, info.width, rows), info.width);
        });
      }
    }
    // the triangles of `cells` cells, written once for each cell count the run goes through
    if (membranes_ && H5Lexists(file.id, trianglesName(cells).c_str(), H5P_DEFAULT) <= 0) {
      std::vector<int32_t> t;
      const long long nv = membranes_->verticesPerCell();
      for (long long c = 0; c < cells; ++c)
        for (const auto& tri : membranes_->mesh().triangles())
          for (int a = 0; a < 3; ++a) t.push_back(static_cast<int32_t>(c * nv + tri[a]));
      if (H5Lexists(file.id, "topology", H5P_DEFAULT) <= 0) {
        Handle topology(H5Gcreate2(file.id, "topology", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        if (topology.id < 0) fail("trajectory: writing the topology to '", path_, "' failed");
      }
      writeArray(w, file.id, trianglesName(cells).c_str(), t, 3);
    }
    unfinished.done = true;
    if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) fail("trajectory: writing '", path_, "' failed");
  }
  return {static_cast<long long>(n), cells};
}

// The XDMF sidecar: a temporal collection with one uniform grid per frame whose data items point
// into the HDF5 file (by its name: the two files live side by side).
void TrajectoryWriter::writeXdmf() const {
  const std::string h5 = std::filesystem::path(path_).filename().string();
  AtomicFile file(xdmfPath());
  auto& out = file.stream();
  out << std::setprecision(12);
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n"
      << "  <Domain>\n    <Grid Name=\"" << std::filesystem::path(path_).stem().string()
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto item = [&](const std::string& dims, const char* type, int precision, const std::string& dataset) {
    out << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\""
        << precision << "\" Format=\"HDF\">" << h5 << ":/" << dataset << "</DataItem>\n";
  };
  for (size_t k = 0; k < times_.size(); ++k) {
    const long long n = counts_[k];
    const std::string frame = frameName(static_cast<long long>(k));
    out << "      <Grid Name=\"frame_" << k << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << times_[k] << "\"/>\n";
    if (membranes_) {
      const long long nt = cellCounts_[k] * trianglesPerCell_;
      out << "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << nt << "\">\n";
      item(std::to_string(nt) + " 3", "Int", 4, trianglesName(cellCounts_[k]));
      out << "        </Topology>\n";
    } else {
      out << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
          << "\" NodesPerElement=\"1\"/>\n";
    }
    out << "        <Geometry GeometryType=\"XYZ\">\n";
    item(std::to_string(n) + " 3", "Float", 8, frame + "/position");
    out << "        </Geometry>\n";
    for (const auto& f : fields_) {
      if (f == "position") continue;
      const bool vec = isVector(f);
      out << "        <Attribute Name=\"" << f << "\" AttributeType=\"" << (vec ? "Vector" : "Scalar")
          << "\" Center=\"Node\">\n";
      const FieldKind& kind = fieldKind(f);
      item(std::to_string(n) + (vec ? " 3" : ""), kind.type, kind.precision, frame + "/" + f);
      out << "        </Attribute>\n";
    }
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  file.commit();
}

TrajectoryFile::TrajectoryFile(std::string path) : path_(std::move(path)) {
  const Where w{kKind, path_};
  Handle file(openForReading(w), H5Fclose);
  Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose);
  const int version = readScalar<int32_t>(w, root.id, "format_version");
  if (version != kTrajectoryVersion)
    fail(path_, ": trajectory format version ", version, ", this hemodpd reads version ", kTrajectoryVersion);
  content_ = readText(w, root.id, "content");
  if (content_ != "particles" && content_ != "cells") fail(path_, ": unknown trajectory content '", content_, "'");
  fields_ = split(readText(w, root.id, "fields"));
  species_ = split(readText(w, root.id, "species"));
  box_ = readArray<double>(w, root.id, "box", 3);
  for (long long k = 0;; ++k) {
    const std::string name = frameName(k);
    if (H5Lexists(file.id, "frames", H5P_DEFAULT) <= 0) fail(path_, ": not a valid trajectory (no frames group)");
    if (H5Lexists(file.id, name.c_str(), H5P_DEFAULT) <= 0) break;
    Handle group(H5Gopen2(file.id, name.c_str(), H5P_DEFAULT), H5Gclose);
    if (group.id < 0) fail(path_, ": frame ", k, " cannot be read (truncated or corrupted)");
    steps_.push_back(readScalar<int64_t>(w, group.id, "step"));
    times_.push_back(readScalar<double>(w, group.id, "time"));
    counts_.push_back(readScalar<int64_t>(w, group.id, "count"));
    cells_.push_back(content_ == "cells" ? readScalar<int64_t>(w, group.id, "cells") : 0);
  }
}

void TrajectoryFile::checkFrame(int frame) const {
  if (frame < 0 || frame >= frames())
    fail(path_, ": no frame ", frame, " (the trajectory has ", frames(), " frames, numbered from 0)");
}

long long TrajectoryFile::step(int frame) const {
  checkFrame(frame);
  return steps_[frame];
}
double TrajectoryFile::time(int frame) const {
  checkFrame(frame);
  return times_[frame];
}
long long TrajectoryFile::count(int frame) const {
  checkFrame(frame);
  return counts_[frame];
}

std::vector<double> TrajectoryFile::read(int frame, const std::string& field) const {
  checkFrame(frame);
  if (std::find(fields_.begin(), fields_.end(), field) == fields_.end())
    fail(path_, ": the trajectory has no field '", field, "' (it has ", join(fields_), ")");
  const Where w{kKind, path_};
  Handle file(openForReading(w), H5Fclose);
  Handle group(H5Gopen2(file.id, frameName(frame).c_str(), H5P_DEFAULT), H5Gclose);
  if (group.id < 0) fail(path_, ": frame ", frame, " cannot be read (truncated or corrupted)");
  return readArray<double>(w, group.id, field.c_str(), (isVector(field) ? 3 : 1) * size_t(counts_[frame]));
}

std::vector<int> TrajectoryFile::triangles(int frame) const {
  checkFrame(frame);
  if (content_ != "cells") fail(path_, ": a trajectory of particles has no triangles");
  const Where w{kKind, path_};
  Handle file(openForReading(w), H5Fclose);
  const std::string name = trianglesName(cells_[frame]);
  const long long size = arraySize(file.id, name.c_str());
  if (size < 0 || size % 3) fail(path_, ": not a valid trajectory (no dataset '", name, "')");
  return readArray<int>(w, file.id, name.c_str(), size_t(size));
}

}  // namespace hemo::io
