#include "core/cells/cell_assembly.hpp"

#include <algorithm>

#include "core/base/error.hpp"
#include "core/forces/membrane/membrane_viscosity_implicit.hpp"
#include "core/forces/membrane/membrane_viscosity_sweep.hpp"
#include "core/system/simulation.hpp"

namespace hemo::cells {

Eigen::Matrix3d rotationAbout(double ax, double ay, double az, double angle) {
  Eigen::Vector3d axis(ax, ay, az);
  if (axis.norm() == 0) fail("a rotation axis must not be zero");
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

std::shared_ptr<MembranePopulation> addCells(system::Simulation& sim, const CellSetup& setup) {
  // everything that can fail comes before the simulation changes
  if (setup.species < 0 || setup.species >= sim.speciesCount())
    fail("add_cells: no species with index ", setup.species);
  if (setup.centers.empty()) fail("centers must list at least one cell centre");
  if (!setup.rotations.empty() && setup.rotations.size() != setup.centers.size())
    fail("rotations and centers differ in count");
  if (!setup.positions.empty() &&
      setup.positions.size() != setup.centers.size() * setup.mesh.vertices().size())
    fail("positions must hold ", setup.mesh.vertices().size(), " vertices for each of the ",
         setup.centers.size(), " cells, got ", setup.positions.size());
  // each term once, in the registry's order (the order their forces are summed)
  std::string list;
  for (const auto& term : setup.terms) list += term + ",";
  const std::vector<std::string> terms = forces::parseMembraneTerms(list);
  using Integration = forces::MembraneTermOptions::ViscosityIntegration;
  const Integration integration = setup.options.viscosityIntegration;
  const bool viscositySweep =
      integration != Integration::Force &&
      std::find(terms.begin(), terms.end(), std::string("viscosity")) != terms.end();
  if (viscositySweep) forces::MembraneViscositySweep::refuseOverRanks(sim);
  auto population = std::make_shared<MembranePopulation>(setup.name, setup.mesh, setup.species);
  // targets of 0: the mesh's own area and volume
  if (setup.parameters.area0 != 0 || setup.parameters.volume0 != 0)
    population->setTargets(setup.parameters.area0, setup.parameters.volume0);
  auto force = std::make_unique<forces::MembraneTerms>(population);
  for (const auto& term : terms)
    if (!(viscositySweep && term == "viscosity"))
      force->add(forces::membraneTermEntry(term).make(population, setup.parameters, setup.options));

  const auto& ref = setup.mesh.vertices();
  const Vec3 centroid = setup.mesh.centroid();
  std::vector<double> x;
  x.reserve(3 * ref.size() * setup.centers.size());
  for (const auto& y : setup.positions) x.insert(x.end(), {y.x(), y.y(), y.z()});
  for (size_t c = 0; c < setup.centers.size() && setup.positions.empty(); ++c) {
    const Eigen::Matrix3d R =
        setup.rotations.empty() ? Eigen::Matrix3d::Identity() : setup.rotations[c];
    for (const auto& r : ref) {
      const Vec3 y = setup.centers[c] + R * (r - centroid);
      x.insert(x.end(), {y.x(), y.y(), y.z()});
    }
  }
  // one call: it checks every position before adding any
  const uint32_t first = sim.addParticles(setup.species, x, std::vector<double>(x.size(), 0.0));
  for (size_t c = 0; c < setup.centers.size(); ++c)
    population->addCell(first + static_cast<uint32_t>(c * ref.size()));
  sim.addPopulation(population);
  if (force->size() > 0) sim.addForce(std::move(force));
  if (viscositySweep && integration == Integration::Implicit)
    sim.addBoundary(std::make_shared<forces::MembraneViscosityImplicit>(
        population, setup.parameters.gammaT, setup.parameters.gammaC, setup.parameters.kBT));
  else if (viscositySweep)
    sim.addComponent(std::make_shared<forces::MembraneViscositySweep>(
        population, setup.parameters.gammaT, setup.parameters.gammaC, setup.parameters.kBT));
  return population;
}

}  // namespace hemo::cells
