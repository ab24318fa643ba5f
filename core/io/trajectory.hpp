#pragma once
// HDF5 trajectories: chosen fields of chosen species (or of the cells of one population) every
// n steps into one HDF5 file, with an XDMF sidecar (<file>.xdmf) that ParaView opens directly
// as an animation.
//
// Layout (format version 1):
//   /                 attributes hemodpd = "trajectory", format_version, content ("particles" or
//                     "cells"), fields (comma-separated), species (comma-separated names)
//   /box              the box lengths (3 values)
//   /frames/NNNNNN    one group per frame, attributes step, time, count; datasets
//       position      count x 3, wrapped into the box (particles) or unwrapped per cell (cells)
//       unwrapped     count x 3, positions plus the periodic images crossed
//       velocity      count x 3
//       force         count x 3
//       species       count, int32
//       id            count, uint32 (particles are stored in the order of their ids)
//       cell_id       count, int32 (cells only: cell c's vertices are rows [c Nv, (c+1) Nv))
//   /topology/triangles_C   (C Nt) x 3 int32 vertex rows of the triangles of C cells (cells only)
//
// The file is created (through a temporary name) when the writer is made; each frame is
// appended and flushed, and the sidecar is rewritten through a temporary name listing the frames
// complete so far.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace hemo::system {
class Box;
class Particles;
class Simulation;
}
namespace hemo::cells {
class MembranePopulation;
}

namespace hemo::io {

constexpr int kTrajectoryVersion = 1;

// The fields a trajectory may hold; "position" is always written.
const std::vector<std::string>& trajectoryFields();

class TrajectoryWriter {
 public:
  // Either particles of `species` (all non-frozen species if empty; membranes == nullptr) or the
  // cells of a population. `fields` from trajectoryFields() (position is added if missing).
  // Over several MPI ranks the frames are gathered and rank 0 writes the file one rank would
  // (the constructor and write are collective).
  TrajectoryWriter(std::string path, const system::Simulation& sim, std::vector<std::string> fields,
                   std::vector<int> species, std::shared_ptr<const cells::MembranePopulation> membranes);
  void write(const system::Simulation& sim);
  int frames() const { return static_cast<int>(times_.size()); }
  const std::string& path() const { return path_; }
  std::string xdmfPath() const { return path_ + ".xdmf"; }
  const std::vector<std::string>& fields() const { return fields_; }

 private:
  // The rows of one frame: particle indices, each row's stored position, and for cells each
  // row's cell.
  struct Rows {
    std::vector<uint32_t> index;
    std::vector<double> position;
    std::vector<int32_t> cellId;
    long long cells = 0;
  };
  Rows frameRows(const system::Box& box, const system::Particles& p) const;
  // Appends a frame of these particles to the file; returns its rows and cells.
  std::pair<long long, long long> appendFrame(const system::Simulation& sim,
                                              const system::Particles& p);
  void writeXdmf() const;
  std::string path_;
  std::vector<std::string> fields_;
  std::vector<int> species_;
  std::shared_ptr<const cells::MembranePopulation> membranes_;
  std::vector<double> times_;
  std::vector<long long> counts_, cellCounts_;
  long long trianglesPerCell_ = 0;
};

// Reads a trajectory back (for analysis scripts and tests); every malformed file is an error.
class TrajectoryFile {
 public:
  explicit TrajectoryFile(std::string path);
  int frames() const { return static_cast<int>(steps_.size()); }
  long long step(int frame) const;
  double time(int frame) const;
  long long count(int frame) const;
  const std::vector<std::string>& fields() const { return fields_; }
  const std::string& content() const { return content_; }
  const std::vector<std::string>& speciesNames() const { return species_; }
  const std::vector<double>& box() const { return box_; }
  // A field of one frame as doubles (count x 3 for vectors, count for scalars).
  std::vector<double> read(int frame, const std::string& field) const;
  // The triangles of a frame (cells only), as vertex rows of that frame.
  std::vector<int> triangles(int frame) const;

 private:
  void checkFrame(int frame) const;
  std::string path_, content_;
  std::vector<std::string> fields_, species_;
  std::vector<double> box_;
  std::vector<long long> steps_, counts_, cells_;
  std::vector<double> times_;
};

}  // namespace hemo::io
