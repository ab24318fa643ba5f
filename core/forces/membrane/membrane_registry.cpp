#include "core/forces/membrane/membrane_registry.hpp"

#include <algorithm>

#include "core/base/error.hpp"
#include "core/base/registry.hpp"
#include "core/forces/membrane/area_volume_constraint.hpp"
#include "core/forces/membrane/kantor_bending.hpp"
#include "core/forces/membrane/membrane_viscosity.hpp"
#include "core/forces/membrane/wlc_pow_spring.hpp"

namespace hemo::forces {

namespace {

using Population = std::shared_ptr<const cells::MembranePopulation>;

std::unique_ptr<MembraneForce> springs(Population pop, const cells::RbcParameters& p,
                                       const MembraneTermOptions& o) {
  return std::make_unique<WlcPowSpring>(pop,
                                        WlcPowParameters{p.kBT, p.mu0, p.x0, p.n, o.stressFree});
}
std::unique_ptr<MembraneForce> bending(Population pop, const cells::RbcParameters& p,
                                       const MembraneTermOptions& o) {
  return std::make_unique<KantorBending>(pop, p.kb, o.theta0, o.perEdgeAngles);
}
std::unique_ptr<MembraneForce> areaVolume(Population pop, const cells::RbcParameters& p,
                                          const MembraneTermOptions&) {
  return std::make_unique<AreaVolumeConstraint>(pop, p.kd, p.ka, p.kv);
}
std::unique_ptr<MembraneForce> viscosity(Population pop, const cells::RbcParameters& p,
                                         const MembraneTermOptions&) {
  return std::make_unique<MembraneViscosity>(pop, p.gammaT, p.gammaC, p.kBT);
}

}  // namespace

const std::vector<MembraneTermEntry>& membraneTermRegistry() {
  static const std::vector<MembraneTermEntry> entries = {
      {"springs", "eq. (2)-(3): worm-like-chain + power springs on every edge (kBT, mu0, x0, n)",
       springs},
      {"bending",
       "eq. (5): Kantor-Nelson bending on every edge, one spontaneous angle theta0 (kb, theta0)",
       bending},
      {"area_volume",
       "eq. (6): local area, global area and volume constraints (kd, ka, kv, area0, volume0)",
       areaVolume},
      {"viscosity",
       "eq. (4): membrane viscosity with thermal noise on every edge (gamma_T, gamma_C, kBT)",
       viscosity},
  };
  return entries;
}

const MembraneTermEntry& membraneTermEntry(const std::string& name) {
  return registryEntry(membraneTermRegistry(), name, "membrane term", "terms");
}

std::vector<std::string> parseMembraneTerms(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    std::string item = list.substr(start, end - start);
    const size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    item = a == std::string::npos ? "" : item.substr(a, b - a + 1);
    if (!item.empty()) {
      bool known = false;
      for (const auto& e : membraneTermRegistry()) known = known || item == e.name;
      if (!known)
        fail("forces: unknown term '", item, "' in '", list,
             "' (terms: ", registryNames(membraneTermRegistry()), ")");
      if (std::find(out.begin(), out.end(), item) != out.end())
        fail("forces: the term '", item, "' is listed twice in '", list, "'");
      out.push_back(item);
    }
    start = end + 1;
  }
  // in the registry's order, the order in which their forces are summed
  std::vector<std::string> ordered;
  for (const auto& e : membraneTermRegistry())
    if (std::find(out.begin(), out.end(), e.name) != out.end()) ordered.push_back(e.name);
  return ordered;
}

}  // namespace hemo::forces
