// Relative tolerances for doctest checks.
//
// doctest::Approx(x).epsilon(e) accepts |a - x| < e (1 + max(|a|, |x|)): its default scale of 1
// makes e an absolute tolerance for small x (a temperature of 0.1 checked at "4%" passes at 44%)
// and doubles it near 1. within(x, e) is the relative tolerance |a - x| < e max(|a|, |x|)
// (exact zeros compare equal: the scale is the smallest normal double, not 0).
#pragma once

#include <doctest/doctest.h>

#include <limits>

namespace hemo::testing {

inline doctest::Approx within(double expected, double relative) {
  return doctest::Approx(expected).epsilon(relative).scale(std::numeric_limits<double>::min());
}

}  // namespace hemo::testing
