#pragma once
// VTU/PVD output for ParaView: particles of chosen species as points and membranes as
// triangle surfaces, each with its fields, written by VTK's XML writer (binary, zlib
// compressed). A series writes one .vtu per frame and keeps a .pvd collection up to date, so
// ParaView opens the run as an animation. Every file is written to a temporary name and renamed.
#include <memory>
#include <string>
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

// One file: points of the given species (all if empty) with velocity, force, species and
// particle id. Over several MPI ranks the particles are gathered and rank 0 writes the file
// one rank would (collective).
void writeParticlesVtu(const std::string& path, const system::Simulation& sim,
                       const std::vector<int>& species);
// One file: every cell of the population as triangles, with velocity, force, cell id and
// particle id per vertex (cells unwrapped across periodic boundaries). Gathered on rank 0 as
// above.
void writeMembranesVtu(const std::string& path, const system::Simulation& sim,
                       const cells::MembranePopulation& population);
// The same from a set of particles (all the simulation's, or gathered).
void writeParticlesVtu(const std::string& path, const system::Box& box, const system::Particles& p,
                       const std::vector<int>& species);
void writeMembranesVtu(const std::string& path, const system::Box& box, const system::Particles& p,
                       const cells::MembranePopulation& population);

// A time series in a folder: <name>_<frame>.vtu files and <name>.pvd listing them.
class VtuSeries {
 public:
  // Either particles of `species` (membranes == nullptr) or the cells of a population.
  VtuSeries(std::string folder, std::string name, std::vector<int> species,
            std::shared_ptr<const cells::MembranePopulation> membranes);
  // Writes the next frame and rewrites the .pvd; returns the frame's path.
  std::string write(const system::Simulation& sim);
  int frames() const { return static_cast<int>(times_.size()); }
  const std::vector<double>& times() const { return times_; }
  // A series that goes on from an earlier run's (a restart): frames 0 to n-1 at these times are
  // already in the folder, so the next frame is numbered n and the .pvd lists them all. Only
  // before the first write.
  void continueAfter(const std::vector<double>& earlierTimes);
  std::string pvdPath() const;

 private:
  std::string folder_, name_;
  std::vector<int> species_;
  std::shared_ptr<const cells::MembranePopulation> membranes_;
  std::vector<double> times_;
  std::vector<std::string> files_;
};

}  // namespace hemo::io
