#pragma once
// Eq. (3)-(4): membrane viscosity on every edge, with its fluctuation-dissipation partner:
//   F^D = -gammaT v_ij - gammaC (v_ij . e_ij) e_ij,
//   F^R dt = sqrt(2 kBT) (sqrt(2 gammaT) dW^S_traceless + sqrt(3 gammaC - gammaT) tr[dW]/3 1) . e_ij,
// dW a 3x3 matrix of independent Wiener increments per edge and step (counter-based noise,
// symmetric in the two vertices, so the pair forces stay equal and opposite).
#include "core/forces/membrane/membrane_force.hpp"

namespace hemo::forces {

class MembraneViscosity : public MembraneForce {
 public:
  MembraneViscosity(std::shared_ptr<const cells::MembranePopulation> population, double gammaT,
                    double gammaC, double kBT);
  std::string name() const override { return "membrane_viscosity"; }
  bool needsVelocities() const override { return true; }
  using MembraneForce::cellForces;
  double cellForces(const CellGeometry& g, const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey, double dt,
                    Vec3* f) const override;

 private:
  double gammaT_, gammaC_, kBT_;
};

}  // namespace hemo::forces
