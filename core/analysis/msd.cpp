#include "core/analysis/msd.hpp"

#include "core/base/error.hpp"
#include "core/system/simulation.hpp"

namespace hemo::analysis {

MsdTracker::MsdTracker(const system::Simulation& sim, int species) : species_(species) {
  if (species < -1 || species >= sim.speciesCount()) fail("msd: no such species");
  reset(sim);
}

void MsdTracker::reset(const system::Simulation& sim) {
  ids_ = sim.ids(species_);
  reference_ = sim.positions(species_, true);
  time0_ = sim.time();
}

double MsdTracker::value(const system::Simulation& sim) const {
  sim.requireOneRank("mean squared displacements");
  const auto& p = sim.particles();
  const auto& box = sim.box();
  if (ids_.empty()) return 0;
  double sum = 0;
  for (size_t i = 0; i < ids_.size(); ++i) {
    if (ids_[i] >= p.indexOfId.size() || p.indexOfId[ids_[i]] == UINT32_MAX)
      fail("msd: particle ", ids_[i], " no longer exists");
    const size_t k = p.indexOfId[ids_[i]];
    for (int a = 0; a < 3; ++a) {
      double x = p.pos[3 * k + a] + p.image[3 * k + a] * box.length(a);
      double d = x - reference_[3 * i + a];
      sum += d * d;
    }
  }
  return sum / ids_.size();
}

}  // namespace hemo::analysis
