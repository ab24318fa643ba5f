#pragma once
// The common loop of the membrane forces: for each cell of a population, gather its vertices
// (unwrapped), evaluate the term on the cell, and add the forces back to the particles.
#include <memory>
#include <vector>

#include "core/cells/membrane_population.hpp"
#include "core/forces/force.hpp"

namespace hemo::forces {

using cells::Vec3;

class MembraneForce : public Force {
 public:
  explicit MembraneForce(std::shared_ptr<const cells::MembranePopulation> population);
  void compute(ForceContext& ctx) override;

  // One cell: adds its forces into f (sized to the cell, zeroed by the caller) and returns the
  // potential energy. v is empty unless needsVelocities().
  // x and v point at the cell's Nv vertices.
  virtual double cellForces(const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey, double dt,
                            Vec3* f) const = 0;
  // The same on vectors (for tests).
  double cellForces(const std::vector<Vec3>& x, const std::vector<Vec3>& v, int cell,
                    uint64_t noiseKey, double dt, std::vector<Vec3>& f) const {
    return cellForces(x.data(), v.empty() ? nullptr : v.data(), cell, noiseKey, dt, f.data());
  }
  virtual bool needsVelocities() const { return false; }
  const cells::MembranePopulation& population() const { return *population_; }

 protected:
  std::shared_ptr<const cells::MembranePopulation> population_;

 private:
  std::vector<double> cellEnergy_, cellVirial_;
};

}  // namespace hemo::forces
