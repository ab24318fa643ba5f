#include "core/forces/membrane/membrane_viscosity.hpp"

#include <cmath>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"

namespace hemo::forces {

MembraneViscosity::MembraneViscosity(std::shared_ptr<const cells::MembranePopulation> population,
                                     double gammaT, double gammaC, double kBT)
    : MembraneForce(std::move(population)), gammaT_(gammaT), gammaC_(gammaC), kBT_(kBT) {
  if (!(gammaT >= 0) || !(gammaC >= 0)) fail("membrane_viscosity: gammaT and gammaC must be >= 0");
  if (3 * gammaC < gammaT - 1e-12 * gammaT)
    fail("membrane_viscosity: eq. (4) needs 3 gammaC >= gammaT, got gammaC = ", gammaC,
         ", gammaT = ", gammaT);
  if (!(kBT >= 0)) fail("membrane_viscosity: kBT must be >= 0, got ", kBT);
}

double MembraneViscosity::cellForces(const CellGeometry& g, const Vec3*, const Vec3* v, int cell,
                                     uint64_t noiseKey, double dt, Vec3* f) const {
  const auto& edges = population_->mesh().edges();
  const uint32_t first = population_->firstId(cell);
  const double scale = std::sqrt(2 * kBT_ / dt);
  const double symmetric = std::sqrt(2 * gammaT_), trace = std::sqrt(std::max(0.0, 3 * gammaC_ - gammaT_));
  uint64_t keys[3];
  for (int m = 0; m < 3; ++m) keys[m] = mix64(noiseKey + 0x9e3779b97f4a7c15ULL * (m + 1));
  const double halfVariance = std::sqrt(0.5);
  for (size_t k = 0; k < edges.size(); ++k) {
    const auto& e = edges[k];
    const Vec3 n = g.edge[k] * g.inverseLength[k];
    const Vec3 dv = v[e.a] - v[e.b];
    Vec3 force = -gammaT_ * dv - gammaC_ * dv.dot(n) * n;
    // the symmetric part of a matrix of independent unit-variance increments: diagonal entries
    // of variance 1, off-diagonal ones of variance 1/2 (six numbers from three hashes)
    double d0, d1, d2, s01, s02, s12;
    pairNoise2(keys[0], first + e.a, first + e.b, d0, d1);
    pairNoise2(keys[1], first + e.a, first + e.b, d2, s01);
    pairNoise2(keys[2], first + e.a, first + e.b, s02, s12);
    s01 *= halfVariance;
    s02 *= halfVariance;
    s12 *= halfVariance;
    const double tr = d0 + d1 + d2;
    // traceless symmetric part times n, plus the trace term of eq. (4)
    const Vec3 sym(d0 * n[0] + s01 * n[1] + s02 * n[2], s01 * n[0] + d1 * n[1] + s12 * n[2],
                   s02 * n[0] + s12 * n[1] + d2 * n[2]);
    const Vec3 random = symmetric * (sym - tr / 3 * n) + trace * tr / 3 * n;
    force += scale * random;
    f[e.a] += force;
    f[e.b] -= force;
  }
  return 0;
}

}  // namespace hemo::forces
