#include "core/system/integrator.hpp"

#include <algorithm>
#include <cmath>

namespace hemo::system {

bool VelocityVerlet::kickAndDrift(const IntegratorArrays& arrays, size_t begin, size_t end,
                                  const float* ref, double threshold2, int threads) const {
  const bool modified = this->modified(), check = ref != nullptr;
  const double h = 0.5 * dt_, ldt = lambda_ * dt_, dt = dt_;
  double* x = arrays.x;
  double* v = arrays.v;
  double* vh = arrays.vHalf;
  double* f = arrays.f;
  const double* x0 = arrays.x0 ? arrays.x0 : x;
  const double* v0 = arrays.v0 ? arrays.v0 : v;
  const double* f0 = arrays.f0 ? arrays.f0 : f;
  const uint8_t* sp = arrays.species;
  const double* inverseMass = arrays.inverseMass;
  const auto* body = arrays.body;
  const uint8_t* ghost = arrays.ghost;
  int rebuild = 0;
#pragma omp parallel for schedule(static) reduction(| : rebuild) num_threads(threads)
  for (size_t i = begin; i < end; ++i) {
    const double im = inverseMass[sp[i]];
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const size_t k = 3 * i + a;
      const double vOld = v0[k], fOld = f0[k];
      vh[k] = vOld + h * fOld * im;
      if (modified) v[k] = vOld + ldt * fOld * im;
      x[k] = x0[k] + dt * vh[k];
      f[k] = body[sp[i]][a];  // the force of the next evaluation starts from the body force
      if (check) {
        const double d = x[k] - ref[k];
        d2 += d * d;
      }
    }
    if (d2 > threshold2 && !(ghost && ghost[i])) rebuild = 1;
  }
  return rebuild != 0;
}

size_t VelocityVerlet::finalKick(const IntegratorArrays& arrays, size_t begin, size_t end,
                                 double limit2, int threads) const {
  const double h = 0.5 * dt_;
  const double* x = arrays.x;
  double* v = arrays.v;
  const double* vh = arrays.vHalf;
  const double* f = arrays.f;
  const uint8_t* sp = arrays.species;
  const double* inverseMass = arrays.inverseMass;
  const uint8_t* ghost = arrays.ghost;
  size_t bad = end;
#pragma omp parallel for schedule(static) reduction(min : bad) num_threads(threads)
  for (size_t i = begin; i < end; ++i) {
    const double im = inverseMass[sp[i]];
    double v2 = 0;
    for (int a = 0; a < 3; ++a) {
      const size_t k = 3 * i + a;
      v[k] = vh[k] + h * f[k] * im;
      v2 += v[k] * v[k];
    }
    if ((!(v2 <= limit2) || !std::isfinite(x[3 * i] + x[3 * i + 1] + x[3 * i + 2])) &&
        !(ghost && ghost[i]))
      bad = std::min(bad, i);
  }
  return bad;
}

}  // namespace hemo::system
