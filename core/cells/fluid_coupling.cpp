#include "core/cells/fluid_coupling.hpp"

#include <cmath>

#include "core/base/error.hpp"

namespace hemo::cells {

double planarDissipationIntegral(double rc, double k) {
  const double m = 2 * k;  // w^D = (1 - r/rc)^(2k): the Beta function B(4, 2k + 1)
  return M_PI / 4 * std::pow(rc, 4) * 6 / ((m + 1) * (m + 2) * (m + 3) * (m + 4));
}

double noSlipGamma(double viscosity, double fluidDensity, double vertexDensity, double rc, double k) {
  if (!(viscosity > 0)) fail("no-slip gamma: the fluid viscosity must be positive, got ", viscosity);
  if (!(fluidDensity > 0)) fail("no-slip gamma: the fluid density must be positive, got ", fluidDensity);
  if (!(vertexDensity > 0)) fail("no-slip gamma: the membrane's vertex density must be positive, got ", vertexDensity);
  if (!(rc > 0)) fail("no-slip gamma: the cutoff must be positive, got ", rc);
  if (!(k > 0)) fail("no-slip gamma: the weight exponent k must be positive, got ", k);
  return viscosity / (fluidDensity * vertexDensity * planarDissipationIntegral(rc, k));
}

}  // namespace hemo::cells
