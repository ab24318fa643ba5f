#pragma once
// Eq. (5): bending, V = sum over edges k_b [1 - cos(theta - theta0)], theta the angle between
// the normals of the two triangles on the edge. theta0 is one constant for every edge (the
// spontaneous angle), as the chapter has it; with `perEdgeAngles` (a named departure) each
// edge takes its own angle in the reference shape instead.
#include "core/forces/membrane/membrane_force.hpp"

namespace hemo::forces {

class KantorBending : public MembraneForce {
 public:
  KantorBending(std::shared_ptr<const cells::MembranePopulation> population, double kb,
                double theta0, bool perEdgeAngles = false);
  std::string name() const override { return "kantor_bending"; }
  using MembraneForce::cellForces;
  double cellForces(const CellGeometry& g, const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey, double dt,
                    Vec3* f) const override;

 private:
  double kb_;
  std::vector<double> cos0_, sin0_;  // of each edge's theta0
};

}  // namespace hemo::forces
