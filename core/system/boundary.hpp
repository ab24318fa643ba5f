#pragma once
// A boundary that keeps particles out of a region: a component that also corrects positions
// and velocities right after the drift of every step (bounce-back), hears of every
// neighbour-list rebuild (the particle order changes then) and tells fill() where particles
// may not be placed. Boundaries act in the order they were added.
#include <cstdint>
#include <string>
#include <vector>

#include "core/system/component.hpp"

namespace hemo::system {

class Boundary : public Component {
 public:
  struct Drift {
    double dt;
    // the positions before the drift: x(t) + dt v_half is where a particle went, unless an
    // earlier boundary of this step moved it (its velocity is no guide to its path then)
    const double* positionBefore;
    double* velocityHalf;          // the velocity of the drift, x(t + dt) = x(t) + dt v_half
    double* velocityPredicted;     // the modified integrator's predicted velocity (else nullptr)
    std::vector<uint32_t>& moved;  // receives the index of every particle moved
  };
  virtual void afterDrift(Simulation& sim, Drift& drift) = 0;
  // Over several MPI ranks: true when afterDrift reads the ghosts where this step's drift put
  // them and may change their velocities (membrane bounce-back), so that the owners send their
  // state first and the ghosts' velocity changes go back to the owners after.
  virtual bool usesGhostsAfterDrift() const { return false; }
  void afterRebuild(Simulation& sim) override = 0;
  // True when a particle of `species` may not lie at x.
  virtual bool excludes(int species, const double* x) const = 0;
};

}  // namespace hemo::system
