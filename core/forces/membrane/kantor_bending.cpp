#include "core/forces/membrane/kantor_bending.hpp"

#include <cmath>

#include "core/base/error.hpp"

namespace hemo::forces {

KantorBending::KantorBending(std::shared_ptr<const cells::MembranePopulation> population,
                             double kb, double theta0, bool stressFree)
    : MembraneForce(std::move(population)), kb_(kb) {
  if (!(kb >= 0)) fail("kantor_bending: kb must be >= 0, got ", kb);
  if (stressFree) theta0_ = population_->dihedral0();
  else theta0_.assign(population_->mesh().edgeCount(), theta0);
}

double KantorBending::cellForces(const std::vector<Vec3>& x, const std::vector<Vec3>&, int,
                                 uint64_t, double, std::vector<Vec3>& f) const {
  const auto& edges = population_->mesh().edges();
  double e = 0;
  Vec3 g[4];
  for (size_t k = 0; k < edges.size(); ++k) {
    const auto& edge = edges[k];
    const double theta = cells::dihedralAngle(x[edge.oppositeLeft], x[edge.a], x[edge.b],
                                              x[edge.oppositeRight], g);
    e += kb_ * (1 - std::cos(theta - theta0_[k]));
    const double dV = kb_ * std::sin(theta - theta0_[k]);  // dV / d theta
    f[edge.oppositeLeft] -= dV * g[0];
    f[edge.a] -= dV * g[1];
    f[edge.b] -= dV * g[2];
    f[edge.oppositeRight] -= dV * g[3];
  }
  return e;
}

}  // namespace hemo::forces
