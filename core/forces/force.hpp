#pragma once
// The interface every force implements: add into the force array, report energy and virial.
#include <cstdint>
#include <string>

namespace hemo::system {
class Box;
class Particles;
class NeighborList;
struct BodyTopology;
}  // namespace hemo::system

namespace hemo::forces {

// What a force sees during one evaluation.
struct ForceContext {
  const system::Box& box;
  system::Particles& particles;
  const system::NeighborList& neighbors;
  uint64_t noiseKey;  // counter-based noise key for this evaluation (seed, step)
  double dt;
  int threads;
  uint64_t evaluation = 0;  // counts force evaluations: a key for data gathered once per evaluation
  double energy = 0;  // potential energy added by the forces
  double virial = 0;  // sum over pairs of r_ij . F_ij (all pair forces)
  const system::BodyTopology* bodies = nullptr;  // the cells' vertex ids and edges (or none)
};

class Force {
 public:
  virtual ~Force() = default;
  virtual std::string name() const = 0;
  // The largest pair cutoff this force needs from the neighbour list (0 if none).
  virtual double cutoff() const { return 0; }
  virtual void compute(ForceContext& ctx) = 0;
};

}  // namespace hemo::forces
