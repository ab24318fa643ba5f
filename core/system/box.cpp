#include "core/system/box.hpp"

#include "core/base/error.hpp"

namespace hemo::system {

Box::Box(std::array<double, 3> lengths, std::array<bool, 3> periodic)
    : length_(lengths), periodic_(periodic) {
  const char* axis = "xyz";
  for (int a = 0; a < 3; ++a) {
    if (!(length_[a] > 0) || !std::isfinite(length_[a]))
      fail("box length along ", axis[a], " must be a positive number, got ", length_[a]);
    inverse_[a] = periodic_[a] ? 1.0 / length_[a] : 0.0;
  }
}

}  // namespace hemo::system
