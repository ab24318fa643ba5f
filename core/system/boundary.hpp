#pragma once
// A boundary that keeps particles out of a region: it corrects positions and velocities right
// after the drift of every step (bounce-back), hears of every neighbour-list rebuild (the
// particle order changes then) and tells fill() where particles may not be placed.
#include <cstdint>
#include <string>
#include <vector>

namespace hemo::system {

class Simulation;

class Boundary {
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
  // What a checkpoint keeps of a boundary's own state (running means, counters), so that a
  // restart continues as the run would have (empty: the particles are all there is).
  struct SavedState {
    std::vector<int64_t> integers;
    std::vector<double> reals;
  };
  virtual ~Boundary() = default;
  virtual void afterDrift(Simulation& sim, Drift& drift) = 0;
  virtual void afterRebuild(Simulation& sim) = 0;
  // True when a particle of `species` may not lie at x.
  virtual bool excludes(int species, const double* x) const = 0;
  virtual SavedState checkpointState() const { return {}; }
  // What the checkpoint compares before restoring (which kind of boundary, of what), and
  // whether this boundary can take a saved state: throws, saying why, if not.
  virtual std::string checkpointSignature() const { return ""; }
  virtual void checkCheckpointState(const SavedState&) const {}
  // Takes a state that checkCheckpointState accepted, after the particles are restored (and
  // the neighbour list rebuilt), and refreshes what depends on it.
  virtual void restoreCheckpointState(Simulation&, const SavedState&) {}
};

}  // namespace hemo::system
