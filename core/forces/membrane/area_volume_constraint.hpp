#pragma once
// Eq. (6): local area, global area and volume constraints,
//   V = sum_j k_d (A_j - A_0j)^2 / (2 A_0j) + k_a (A - A0tot)^2 / (2 A0tot)
//       + k_v (V - V0tot)^2 / (2 V0tot),
// with A_0j each triangle's reference area (scaled to the population's area target).
#include "core/forces/membrane/membrane_force.hpp"

namespace hemo::forces {

class AreaVolumeConstraint : public MembraneForce {
 public:
  AreaVolumeConstraint(std::shared_ptr<const cells::MembranePopulation> population, double kd,
                       double ka, double kv);
  std::string name() const override { return "area_volume_constraint"; }
  using MembraneForce::cellForces;
  double cellForces(const CellGeometry& g, const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey, double dt,
                    Vec3* f) const override;

 private:
  double kd_, ka_, kv_;
};

}  // namespace hemo::forces
