#pragma once
// Mean-squared displacement of a species from a reference moment, on unwrapped positions.
#include <cstdint>
#include <vector>

namespace hemo::system {
class Simulation;
}

namespace hemo::analysis {

class MsdTracker {
 public:
  MsdTracker(const system::Simulation& sim, int species);
  // Takes the present unwrapped positions as the new reference.
  void reset(const system::Simulation& sim);
  // <|r(t) - r(t0)|^2> over the tracked particles.
  double value(const system::Simulation& sim) const;
  double referenceTime() const { return time0_; }
  int species() const { return species_; }

 private:
  int species_;
  std::vector<uint32_t> ids_;
  std::vector<double> reference_;
  double time0_ = 0;
};

}  // namespace hemo::analysis
