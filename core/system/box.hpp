#pragma once
// Rectangular simulation box [0, L) per axis, each axis periodic or bounded.
#include <array>
#include <climits>
#include <cmath>

namespace hemo::system {

class Box {
 public:
  Box() = default;
  Box(std::array<double, 3> lengths, std::array<bool, 3> periodic);

  const std::array<double, 3>& lengths() const { return length_; }
  double length(int a) const { return length_[a]; }
  bool periodic(int a) const { return periodic_[a]; }
  const std::array<bool, 3>& periodicFlags() const { return periodic_; }
  double volume() const { return length_[0] * length_[1] * length_[2]; }

  // Minimum-image component: on a periodic axis the nearest image, else unchanged.
  double minimumImage(int a, double d) const { return d - length_[a] * std::rint(d * inverse_[a]); }

  // How far outside a periodic box a coordinate may be given (in box lengths): further than this
  // is not a position a simulation can hold, and the entry points refuse it.
  static constexpr double kMaxBoxLengths = 1e6;

  // Wraps a coordinate into [0, L) on periodic axes and counts the images crossed (the count
  // saturates at the int range). A coordinate that is not finite is left for the blow-up watch
  // to report; one too far out to count its images is folded into the box all the same.
  void wrap(int a, double& x, int& image) const {
    if (!periodic_[a]) return;
    double shift = std::floor(x * inverse_[a]);
    if (shift == 0 || !std::isfinite(shift)) return;
    if (std::fabs(shift) > kMaxBoxLengths) {
      x = std::fmod(x, length_[a]);
      if (x < 0) x += length_[a];
      if (!(x < length_[a])) x = 0;
      return;
    }
    x -= shift * length_[a];
    const long long counted = static_cast<long long>(image) + static_cast<long long>(shift);
    image = static_cast<int>(counted > INT_MAX ? INT_MAX : counted < INT_MIN ? INT_MIN : counted);
    if (x >= length_[a]) x -= length_[a];  // round-off at the upper edge
    if (x < 0) x = 0;
  }

  // The cell of a coordinate among n cells of size 1/inverse along an axis, clamped to [0, n)
  // (a coordinate that is not finite or far outside gives an edge cell, never an overflow).
  static int cellIndex(double x, double inverse, int n) {
    const double c = std::floor(x * inverse);
    if (!(c > 0)) return 0;
    return c >= n - 1 ? n - 1 : static_cast<int>(c);
  }

  // Whether a coordinate may enter the simulation along axis a: finite, inside a bounded axis,
  // and within kMaxBoxLengths of a periodic one.
  bool acceptable(int a, double x) const {
    if (!std::isfinite(x)) return false;
    if (!periodic_[a]) return x >= 0 && x <= length_[a];
    return std::fabs(x) <= kMaxBoxLengths * length_[a];
  }

  // 1/L on periodic axes and 0 on bounded ones (so minimumImage leaves them alone).
  double inversePeriod(int a) const { return inverse_[a]; }

 private:
  std::array<double, 3> length_{1, 1, 1};
  std::array<bool, 3> periodic_{true, true, true};
  std::array<double, 3> inverse_{1, 1, 1};
};

}  // namespace hemo::system
