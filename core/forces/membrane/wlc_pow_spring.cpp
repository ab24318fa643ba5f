#include "core/forces/membrane/wlc_pow_spring.hpp"

#include <cmath>

#include "core/base/error.hpp"

namespace hemo::forces {

namespace {
// l^e, by multiplication when e is a small whole number (n = 2 in the published model)
inline double power(double l, double e) {
  if (e == 1) return l;
  if (e == 2) return l * l;
  if (e == 3) return l * l * l;
  return std::pow(l, e);
}
}  // namespace

WlcPowSpring::Spring WlcPowSpring::springFor(double l0, const WlcPowParameters& q) {
  const double x0 = q.x0, n = q.n;
  // C: the WLC tension at l0 in units of kBT / p; kp = l0^n kBT C / p cancels it
  const double C = 1 / (4 * (1 - x0) * (1 - x0)) - 0.25 + x0;
  // eq. (7) with lm x0 = l0 and that kp: mu0 = sqrt(3) kBT / (4 p l0) [W + (n + 1) C]
  const double W = x0 / (2 * std::pow(1 - x0, 3)) - 1 / (4 * (1 - x0) * (1 - x0)) + 0.25;
  Spring s;
  s.lm = l0 / x0;
  s.p = std::sqrt(3.0) * q.kBT / (4 * q.mu0 * l0) * (W + (n + 1) * C);
  s.kp = std::pow(l0, n) * q.kBT * C / s.p;
  return s;
}

double WlcPowSpring::energy(const Spring& s, double l, const WlcPowParameters& q) {
  const double x = l / s.lm;
  return q.kBT * s.lm * (3 * x * x - 2 * x * x * x) / (4 * s.p * (1 - x)) +
         s.kp / ((q.n - 1) * power(l, q.n - 1));
}

double WlcPowSpring::tension(const Spring& s, double l, const WlcPowParameters& q) {
  const double x = l / s.lm;
  return q.kBT / s.p * (1 / (4 * (1 - x) * (1 - x)) - 0.25 + x) - s.kp / power(l, q.n);
}

WlcPowSpring::WlcPowSpring(std::shared_ptr<const cells::MembranePopulation> population,
                           WlcPowParameters params)
    : MembraneForce(std::move(population)), params_(params) {
  if (!(params_.kBT > 0)) fail("wlc_pow_spring: kBT must be positive, got ", params_.kBT);
  if (!(params_.mu0 > 0)) fail("wlc_pow_spring: mu0 must be positive, got ", params_.mu0);
  if (!(params_.x0 > 0 && params_.x0 < 1)) fail("wlc_pow_spring: x0 = l0/lm must be in (0, 1), got ", params_.x0);
  if (!(params_.n > 1)) fail("wlc_pow_spring: the power n must be > 1, got ", params_.n);
  const auto& l0 = population_->edgeLength0();
  double mean = 0;
  for (double l : l0) mean += l;
  mean /= l0.size();
  for (double l : l0) springs_.push_back(springFor(params_.stressFree ? l : mean, params_));
}

double WlcPowSpring::cellForces(const CellGeometry& g, const Vec3*, const Vec3*, int cell, uint64_t, double,
                                Vec3* f) const {
  const auto& edges = population_->mesh().edges();
  const bool square = params_.n == 2;
  double e = 0;
  for (size_t k = 0; k < edges.size(); ++k) {
    const Spring& s = springs_[k];
    const Vec3& d = g.edge[k];
    const double l = g.length[k], inverseL = g.inverseLength[k];
    const double xr = l / s.lm;  // x of eq. (2)
    if (xr >= 1)
      fail("wlc_pow_spring: edge ", edges[k].a, "-", edges[k].b, " of cell ", cell,
           " is stretched to its maximum length (", l, " >= lm = ", s.lm, ")");
    const double wlc = params_.kBT / s.p, inverseSlack = 1 / (1 - xr);
    double tension, powEnergy;
    if (square) {  // n = 2: kp / l^2 and kp / l
      powEnergy = s.kp * inverseL;
      tension = wlc * (0.25 * inverseSlack * inverseSlack - 0.25 + xr) - powEnergy * inverseL;
    } else {
      powEnergy = s.kp / ((params_.n - 1) * power(l, params_.n - 1));
      tension = wlc * (0.25 * inverseSlack * inverseSlack - 0.25 + xr) - s.kp / power(l, params_.n);
    }
    e += 0.25 * wlc * s.lm * xr * xr * (3 - 2 * xr) * inverseSlack + powEnergy;
    const Vec3 force = -tension * inverseL * d;  // on a
    f[edges[k].a] += force;
    f[edges[k].b] -= force;
  }
  return e;
}

}  // namespace hemo::forces
