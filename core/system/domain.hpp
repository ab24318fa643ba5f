#pragma once
// Domain decomposition over MPI ranks (issue 20, first step): the box is cut into a Cartesian
// grid of px x py x pz boxes of equal size (slabs when only one axis is cut), one per rank, and
// each rank owns the particles whose position lies in its box. Each rank also holds ghosts:
// copies of the particles of the neighbouring boxes (across faces, edges and corners) that lie
// within the pair reach (cutoff + skin) of its faces. Between neighbour-list builds the owners
// send their ghosts' positions and velocities every step (forward), and the ghosts' forces go
// back to their owners (reverse). At each build, particles that left their slab move to the
// rank that owns their position (migration) and the ghosts are chosen again.
//
// Each pair between a particle and a ghost is computed on one rank only: the one whose box holds
// the particle of the smaller id (NeighborList drops the other rank's copy of the pair), so every
// pair force acts once, equal and opposite, and the energy and virial sum over ranks without
// double counting. For free particles that is the rank that owns it. A cell is kept whole on
// the rank that owns its centre, so its vertices may lie in other boxes: they are sent as ghosts
// to every rank whose box they lie within the reach of, like any particle, and a vertex's pairs
// are listed on the rank whose box holds it (with the fluid there), whatever rank owns it.
// Random numbers depend on (seed, step, ids) alone, so the physics does not depend on the
// decomposition.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/base/params.hpp"
#include "core/system/box.hpp"
#include "core/system/particles.hpp"

namespace hemo::system {

class Domain {
 public:
  // The grid of ranks (px * py * pz = parallel::size()) over the box.
  Domain(const Box& box, std::array<int, 3> grid);
  // The simulation's keys: decompose ("auto": chooseGrid; "x", "y", "z": slabs; "none": every
  // rank runs the whole simulation by itself) and grid ({px, py, pz}). Nullptr on one rank and
  // for "none".
  static std::shared_ptr<Domain> fromKeys(const Box& box, Params& params);
  // The grid with the smallest cut surface per rank for `ranks` ranks (slabs when that ties),
  // or the slabs along `axis` (0-2) when it is given.
  static std::array<int, 3> chooseGrid(const Box& box, int ranks, int axis = -1);
  const std::array<int, 3>& grid() const { return grid_; }
  double lower(int a) const { return lower_[a]; }
  double upper(int a) const { return upper_[a]; }
  // The rank that owns a position (wrapped into the box on periodic axes here).
  int ownerOf(const Box& box, const double* position) const;

  // Removes the ghosts, moves every particle to the rank that owns its position (the vertices of
  // a cell, Particles::body of `bodies` cells, to the rank that owns the cell's centre) and
  // copies each particle to every other rank whose box it lies within `reach` of, as a ghost:
  // a cell goes whole, to every rank that any of its vertices lies within reach of (bounce-back
  // there needs its triangles).
  // Marks the particles whose position lies outside this rank's box (Particles::outside). Wraps
  // the positions into the box. `halfVelocities`: the modified velocity-Verlet's velHalf
  // travels too. Collective: every rank calls it at the same time.
  void redistribute(const Box& box, Particles& p, double reach, bool halfVelocities, int threads,
                    size_t bodies = 0);
  // The owners' positions and velocities (and velHalf) into their ghosts here. Collective.
  void forward(Particles& p);
  // Adds the ghosts' forces into their owners' on the other ranks and zeroes them here.
  // Collective.
  void reverse(Particles& p);
  // Sets the ghosts' forces to zero (before a force evaluation).
  void zeroGhostForces(Particles& p) const;
  // The ghosts' values of a 3-per-particle field (positions, velocities), in the order the
  // ghosts arrived; and the changes made to them since, added into the owners' values on the
  // other ranks (the ghosts keep theirs until the next forward). Collective.
  std::vector<double> ghostValues(const Particles& p, const std::vector<double>& field) const;
  void reverseChanges(Particles& p, std::vector<double>& field, const std::vector<double>& before);

 private:
  int ranks_ = 1, rank_ = 0;
  std::array<int, 3> grid_{1, 1, 1}, coords_{0, 0, 0};
  std::array<bool, 3> periodic_{true, true, true};
  std::array<double, 3> length_{1, 1, 1}, width_{1, 1, 1}, lower_{0, 0, 0}, upper_{1, 1, 1};
  int rankAt(const std::array<int, 3>& c) const {
    return (c[0] * grid_[1] + c[1]) * grid_[2] + c[2];
  }
  int cellAlong(int a, double x) const;
  // The rank that owns each cell (by Particles::body), from the centres of their vertices on
  // all ranks. Collective.
  std::vector<int> ownersOfCells(const Box& box, const Particles& p, size_t bodies) const;
  template <typename Value>
  void addToOwners(Particles& p, std::vector<double>& field, Value value);
  std::vector<std::vector<uint32_t>> sentIds_;  // by rank: the ids of the ghosts sent there
  std::vector<uint32_t> ghostIds_;              // the ghosts received, in rank order
  std::vector<size_t> ghostFrom_;               // where each rank's part of ghostIds_ starts
};

}  // namespace hemo::system
