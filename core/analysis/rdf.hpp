#pragma once
// Radial distribution function g(r) between two species (or all particles, -1).
#include <vector>

namespace hemo::system {
class Simulation;
}

namespace hemo::analysis {

struct Rdf {
  std::vector<double> r;  // bin centres
  std::vector<double> g;
};

// Histogram of minimum-image pair distances up to rMax in `bins` bins, normalised by the ideal
// gas of the same density: g = count / (N_a rho_b V_shell). rMax must not exceed half of the
// shortest periodic box length.
Rdf radialDistribution(const system::Simulation& sim, int speciesA, int speciesB, double rMax,
                       int bins);

}  // namespace hemo::analysis
