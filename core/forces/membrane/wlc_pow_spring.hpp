#pragma once
// Eq. (2): worm-like-chain + power springs on every edge,
//   V = kBT lm (3x^2 - 2x^3) / (4p (1 - x)) + kp / ((n - 1) l^(n - 1)),  x = l / lm,
// in the stress-free form: each spring's equilibrium length l0 is its edge length in the
// reference mesh, lm = l0 / x0 (x0 = l0 / lm, the convention of eq. (7); lm / l0 = 2.2 is
// x0 = 1 / 2.2), kp makes the spring force-free at l0, and p follows from eq. (7) for the
// shear modulus mu0.
#include "core/forces/membrane/membrane_force.hpp"

namespace hemo::forces {

struct WlcPowParameters {
  double kBT, mu0, x0 = 1 / 2.2, n = 2;
  // false: every spring takes the mean reference edge length as l0 (the plain model, whose
  // irregular triangulation leaves stress in the reference shape)
  bool stressFree = true;
};

class WlcPowSpring : public MembraneForce {
 public:
  WlcPowSpring(std::shared_ptr<const cells::MembranePopulation> population, WlcPowParameters params);
  std::string name() const override { return "wlc_pow_spring"; }
  using MembraneForce::cellForces;
  double cellForces(const CellGeometry& g, const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey, double dt,
                    Vec3* f) const override;

  // Per spring: the persistence length p, maximum length lm and power constant kp.
  struct Spring {
    double lm, p, kp;
  };
  // Spring constants for a spring of equilibrium length l0 (the stress-free choice above).
  static Spring springFor(double l0, const WlcPowParameters& params);
  // Energy and tension dV/dl of a spring at length l.
  static double energy(const Spring& s, double l, const WlcPowParameters& params);
  static double tension(const Spring& s, double l, const WlcPowParameters& params);
  const std::vector<Spring>& springs() const { return springs_; }

 private:
  WlcPowParameters params_;
  std::vector<Spring> springs_;
};

}  // namespace hemo::forces
