#pragma once
// The registry of membrane terms: one line per term in membrane_registry.cpp, chosen by exact
// name (sim:add_cells{forces = "springs,bending"}), listed by hd.membrane_terms().
#include <memory>
#include <string>
#include <vector>

#include "core/cells/rbc_model.hpp"
#include "core/forces/membrane/membrane_force.hpp"

namespace hemo::forces {

// What add_cells passes to every term besides the cell model's parameters.
struct MembraneTermOptions {
  // The chapter's "stress-free" model: each spring's l0 is its edge length in the mesh.
  bool stressFree = true;
  // The spontaneous angle of eq. (5), one for every edge. 0 (the default) is a membrane without
  // spontaneous curvature, the Canham-Helfrich model whose minimum at the red cell's reduced
  // volume is the biconcave disc; the k_b = 2 k_c / sqrt(3) mapping assumes it too.
  double theta0 = 0;
  // A departure from the chapter, by name only: every edge takes its own angle in the mesh as
  // its reference (the mesh's shape becomes a bending minimum), and theta0 is not used.
  bool perEdgeAngles = false;
  // How the membrane viscosity of eq. (3)-(4) is integrated: as a force (Force, the default),
  // exactly edge by edge after the drift and before the forces (EdgeSweep,
  // membrane_viscosity_sweep.hpp: stable at any gammaT dt / m, but short of the friction asked
  // where that is not small, docs/cells.md), or with each cell's edge network solved at once
  // (Implicit, membrane_viscosity_implicit.hpp: the whole friction at any step).
  enum class ViscosityIntegration { Force, EdgeSweep, Implicit };
  ViscosityIntegration viscosityIntegration = ViscosityIntegration::Force;
};

struct MembraneTermEntry {
  const char* name;
  const char* summary;  // one line: what it is, which equation, which parameters it reads
  std::unique_ptr<MembraneForce> (*make)(
      std::shared_ptr<const cells::MembranePopulation> population,
      const cells::RbcParameters& parameters, const MembraneTermOptions& options);
};

const std::vector<MembraneTermEntry>& membraneTermRegistry();
// The entry of that exact name; an unknown name is an error that lists the known ones.
const MembraneTermEntry& membraneTermEntry(const std::string& name);
// "springs, bending" -> {"springs", "bending"}: comma-separated exact names (spaces and empty
// items ignored), each checked against the registry, none twice; returned in the registry's
// order, the order in which the terms' forces are summed.
std::vector<std::string> parseMembraneTerms(const std::string& list);

}  // namespace hemo::forces
