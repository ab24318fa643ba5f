#include "core/forces/membrane/kantor_bending.hpp"

#include <cmath>

#include "core/base/error.hpp"

namespace hemo::forces {

KantorBending::KantorBending(std::shared_ptr<const cells::MembranePopulation> population, double kb,
                             double theta0, bool perEdgeAngles)
    : MembraneForce(std::move(population)), kb_(kb) {
  if (!(kb >= 0)) fail("kantor_bending: kb must be >= 0, got ", kb);
  if (!std::isfinite(theta0)) fail("kantor_bending: theta0 must be finite, got ", theta0);
  std::vector<double> theta = perEdgeAngles
                                  ? population_->dihedral0()
                                  : std::vector<double>(population_->mesh().edgeCount(), theta0);
  for (double t : theta) {
    cos0_.push_back(std::cos(t));
    sin0_.push_back(std::sin(t));
  }
}

double KantorBending::cellForces(const CellGeometry& geo, const Vec3* x, const Vec3*, int, uint64_t, double,
                                 Vec3* f) const {
  const auto& edges = population_->mesh().edges();
  double e = 0;
  Vec3 g[4];
  for (size_t k = 0; k < edges.size(); ++k) {
    const auto& edge = edges[k];
    double c, s;
    cells::dihedralCosSinFromGeometry(x[edge.oppositeLeft], x[edge.a], x[edge.b], x[edge.oppositeRight],
                                      geo.normal[edge.left], geo.normal[edge.right],
                                      geo.inverseNormalLength[edge.left], geo.inverseNormalLength[edge.right],
                                      geo.edge[k], geo.length[k], geo.inverseLength[k], c, s, g);
    // cos(theta - theta0) and sin(theta - theta0) by the angle-difference identities
    e += kb_ * (1 - (c * cos0_[k] + s * sin0_[k]));
    const double dV = kb_ * (s * cos0_[k] - c * sin0_[k]);  // dV / d theta
    f[edge.oppositeLeft] -= dV * g[0];
    f[edge.a] -= dV * g[1];
    f[edge.b] -= dV * g[2];
    f[edge.oppositeRight] -= dV * g[3];
  }
  return e;
}

}  // namespace hemo::forces
