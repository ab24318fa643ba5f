#pragma once
// Rectangular simulation box [0, L) per axis, each axis periodic or bounded.
#include <array>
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

  // Wraps a coordinate into [0, L) on periodic axes and counts the images crossed.
  void wrap(int a, double& x, int& image) const {
    if (!periodic_[a]) return;
    double shift = std::floor(x * inverse_[a]);
    if (shift != 0) {
      x -= shift * length_[a];
      image += static_cast<int>(shift);
      if (x >= length_[a]) x -= length_[a];  // round-off at the upper edge
      if (x < 0) x = 0;
    }
  }

  // 1/L on periodic axes and 0 on bounded ones (so minimumImage leaves them alone).
  double inversePeriod(int a) const { return inverse_[a]; }

 private:
  std::array<double, 3> length_{1, 1, 1};
  std::array<bool, 3> periodic_{true, true, true};
  std::array<double, 3> inverse_{1, 1, 1};
};

}  // namespace hemo::system
