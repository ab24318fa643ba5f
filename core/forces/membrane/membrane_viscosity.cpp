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

double MembraneViscosity::cellForces(const std::vector<Vec3>& x, const std::vector<Vec3>& v, int cell,
                                     uint64_t noiseKey, double dt, std::vector<Vec3>& f) const {
  const auto& edges = population_->mesh().edges();
  const uint32_t first = population_->firstId(cell);
  const double scale = std::sqrt(2 * kBT_ / dt);
  const double symmetric = std::sqrt(2 * gammaT_), trace = std::sqrt(std::max(0.0, 3 * gammaC_ - gammaT_));
  uint64_t keys[9];
  for (int m = 0; m < 9; ++m) keys[m] = mix64(noiseKey + 0x9e3779b97f4a7c15ULL * (m + 1));
  for (const auto& e : edges) {
    const Vec3 d = x[e.a] - x[e.b];
    const Vec3 n = d / d.norm();
    const Vec3 dv = v[e.a] - v[e.b];
    Vec3 force = -gammaT_ * dv - gammaC_ * dv.dot(n) * n;
    // a unit-variance matrix W per edge and step: W dt^(1/2) is the Wiener increment
    double W[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) W[r][c] = pairNoise(keys[3 * r + c], first + e.a, first + e.b);
    const double tr = W[0][0] + W[1][1] + W[2][2];
    Vec3 random = Vec3::Zero();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        double sym = 0.5 * (W[r][c] + W[c][r]) - (r == c ? tr / 3 : 0.0);
        random[r] += symmetric * sym * n[c];
      }
      random[r] += trace * tr / 3 * n[r];
    }
    force += scale * random;
    f[e.a] += force;
    f[e.b] -= force;
  }
  return 0;
}

}  // namespace hemo::forces
