#include "core/forces/pair/pair_registry.hpp"

#include "core/base/registry.hpp"
#include "core/forces/pair/contact.hpp"
#include "core/forces/pair/dpd.hpp"

namespace hemo::forces {

namespace {
template <typename T>
std::unique_ptr<PairForce> makePair(int speciesCount) {
  return std::make_unique<T>(speciesCount);
}
}  // namespace

const std::vector<PairForceEntry>& pairForceRegistry() {
  static const std::vector<PairForceEntry> entries = {
      {"dpd", "the DPD pair force of eq. (16)-(19): conservative, dissipative and random parts",
       "a, gamma, kBT, rc = 1, k = 1, dissipation = \"verlet\"", makePair<DpdForce>},
      {"contact",
       "short-range repulsion between membranes of different cells and walls (WCA, cut at 2^(1/6) "
       "sigma)",
       "epsilon, sigma, same_cell = false, same_cell_beyond_edges = false", makePair<ContactForce>},
  };
  return entries;
}

const PairForceEntry& pairForceEntry(const std::string& name) {
  return registryEntry(pairForceRegistry(), name, "interaction", "known");
}

}  // namespace hemo::forces
