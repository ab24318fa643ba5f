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
  if (sim.domain()) {
    // over several ranks: the whole system's unwrapped positions, in the order of the ids the
    // reference was taken in (the same calls; collective)
    if (sim.ids(species_) != ids_) fail("msd: the particles tracked have changed");
    const std::vector<double> x = sim.positions(species_, true);
    double sum = 0;
    for (size_t k = 0; k < x.size(); ++k) sum += (x[k] - reference_[k]) * (x[k] - reference_[k]);
    return ids_.empty() ? 0 : sum / ids_.size();
  }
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
