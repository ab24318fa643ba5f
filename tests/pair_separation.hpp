// The separation of two particles for the brute-force sums that tests check pair forces
// against, written once: d = x_i - x_j, by the minimum image in a cubic periodic box of side
// `period` (0: no image), and its length.
#pragma once

#include <cmath>
#include <cstddef>

#include "core/system/particles.hpp"

namespace hemo::testing {

inline double separation(const system::Particles& q, size_t i, size_t j, double period,
                         double d[3]) {
  double r2 = 0;
  for (int k = 0; k < 3; ++k) {
    d[k] = q.pos[3 * i + k] - q.pos[3 * j + k];
    if (period > 0) d[k] -= period * std::round(d[k] / period);
    r2 += d[k] * d[k];
  }
  return std::sqrt(r2);
}

}  // namespace hemo::testing
