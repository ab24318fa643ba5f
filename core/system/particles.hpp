#pragma once
// Particle storage as structure of arrays. Positions, velocities and forces are interleaved
// xyz (3 doubles per particle); the order of particles changes when they are re-sorted by
// cell, the global id never does.
//
// Every per-particle array is declared once, in forEachField: resizing, re-sorting,
// compaction, checkpoints and trajectories walk that list, so a new field is one member and
// one line there.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hemo::system {

struct Species {
  std::string name;
  double mass = 1;
  bool frozen = false;  // a wall species: every flag below off (Simulation::freezeSpecies)
  // one flag per thing a wall species does not do
  bool integrated = true;              // kicked by the forces (else it drifts with its velocity)
  // false: no pair of two particles whose species both have it false is listed (all such
  // species share it, as every wall species does); their pairs with the others are kept
  bool pairsAmongThemselves = true;
  bool counted = true;                 // in the all-species observables (temperature, momentum)
  bool bounced = true;                 // kept out of walls that do not name their species
};

// What the code that walks the fields needs to know of one.
struct FieldInfo {
  const char* name;  // also its dataset name in checkpoints
  int width;         // values per particle
  bool saved;        // written to checkpoints (else derived again after a restore)
  bool optional;     // empty unless in use (then every walk leaves it empty)
  bool traced;       // offered to trajectories (hd.Trajectory{fields = {...}})
};

class Particles {
 public:
  size_t size() const { return id.size(); }
  void resize(size_t n);
  // Reorders every per-particle array: new index k takes old index order[k]. With forcesStale
  // (the forces are about to be computed again: within a step, before its force evaluation),
  // the force array serves as scratch and is left unspecified: each array is gathered in one
  // streaming pass instead of following the permutation's cycles in place, which at 10^6
  // particles walks the arrays at the stride of the particles' net shift, a cache miss a move.
  void permute(const std::vector<uint32_t>& order, int threads = 1, bool forcesStale = false);
  // Keeps the particles with keep[i] true, in order.
  void compact(const std::vector<bool>& keep);
  // Rebuilds the id -> index table after a reorder or an insertion.
  void reindex(int threads = 1);

  std::vector<double> pos;          // 3N: positions (wrapped at each neighbour-list rebuild)
  std::vector<double> vel;          // 3N
  std::vector<double> force;        // 3N
  std::vector<double> velHalf;      // 3N, only for the modified velocity-Verlet with lambda != 1/2
  std::vector<int32_t> image;       // 3N: periodic images crossed (unwrapped = pos + image L)
  std::vector<uint8_t> species;     // N: index into the simulation's species table
  std::vector<uint32_t> id;         // N: global id, stable for the particle's life
  std::vector<int32_t> body;        // N: the cell (or body) a particle belongs to, -1 for none
  std::vector<uint8_t> ghost;       // N, only over several MPI ranks: 1 for a copy of a particle
                                    // another rank owns (domain.hpp), 0 for one of this rank's
  std::vector<uint8_t> outside;     // N, only over several MPI ranks: 1 where the position lies
                                    // outside this rank's box (a ghost, or a vertex of a cell
                                    // this rank owns by its centre): its pairs with particles
                                    // outside too are listed on another rank (domain.hpp)
  std::vector<uint32_t> indexOfId;  // by id: current index (not a per-particle field)

  // Calls f(const FieldInfo&, std::vector<T>&) for every per-particle array.
  template <typename F>
  void forEachField(F&& f) {
    // (a trajectory's position is the wrapped one, or the cell's gathered vertices: its own)
    f(FieldInfo{"position", 3, true, false, false}, pos);
    f(FieldInfo{"velocity", 3, true, false, true}, vel);
    f(FieldInfo{"force", 3, true, false, true}, force);
    f(FieldInfo{"velocity_half", 3, false, true, false}, velHalf);
    f(FieldInfo{"image", 3, true, false, false}, image);
    f(FieldInfo{"species", 1, true, false, true}, species);
    f(FieldInfo{"id", 1, true, false, true}, id);
    f(FieldInfo{"body", 1, false, false, true}, body);
    f(FieldInfo{"ghost", 1, false, true, false}, ghost);
    f(FieldInfo{"outside", 1, false, true, false}, outside);
  }
  template <typename F>
  void forEachField(F&& f) const {
    const_cast<Particles*>(this)->forEachField(
        [&](const FieldInfo& info, auto& array) { f(info, std::as_const(array)); });
  }
};

}  // namespace hemo::system
