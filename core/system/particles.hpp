#pragma once
// Particle storage as structure of arrays. Positions, velocities and forces are interleaved
// xyz (3 doubles per particle); the order of particles changes when they are re-sorted by
// cell, the global id never does.
#include <cstdint>
#include <string>
#include <vector>

namespace hemo::system {

struct Species {
  std::string name;
  double mass = 1;
  bool frozen = false;  // wall particles: never integrated, moved only with their velocity
};

class Particles {
 public:
  size_t size() const { return id.size(); }
  void resize(size_t n);
  // Reorders every per-particle array: new index k takes old index order[k].
  void permute(const std::vector<uint32_t>& order, int threads = 1);
  // Rebuilds the id -> index table after a reorder or an insertion.
  void reindex(int threads = 1);

  std::vector<double> pos;       // 3N: positions (wrapped at each neighbour-list rebuild)
  std::vector<double> vel;       // 3N
  std::vector<double> force;     // 3N
  std::vector<double> velHalf;   // 3N, only for the modified velocity-Verlet with lambda != 1/2
  std::vector<int32_t> image;    // 3N: periodic images crossed (unwrapped = pos + image L)
  std::vector<uint8_t> species;  // N: index into the simulation's species table
  std::vector<uint32_t> id;      // N: global id, stable for the particle's life
  std::vector<uint32_t> indexOfId;  // by id: current index
};

}  // namespace hemo::system
