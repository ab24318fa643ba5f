#pragma once
// Eq. (3)-(4), the membrane viscosity, with each cell's edge network solved at once
// (`add_cells{viscosity_integration = "implicit"}`): the Gronbech-Jensen-Farago scheme for one
// particle with friction, written for a network of edge dashpots. With the friction matrix
//   Gamma = sum over edges of B_e^T (gammaT 1 + gammaC e e^T) B_e   (B_e v = v_a - v_b),
// the half-step velocities v* that the drift used become v' from
//   (m + dt/2 Gamma) v' = (m - dt/2 Gamma) v* + beta,   beta ~ N(0, 2 kBT dt Gamma)
// (Crank-Nicolson for the friction with eq. (4)'s random force over the step, which keeps a
// linear Ornstein-Uhlenbeck process's stationary velocities at kBT/m whatever dt Gamma / m), and
// the vertices move by dt/2 (v' - v*) more, so that over the step they moved with the mean of
// the two: a steady force F then drifts the network at Gamma^-1 F, the whole friction of eq. (3)
// at any step, where the edge-by-edge sweep (membrane_viscosity_sweep.hpp) realises only part
// of it once (gammaT + gammaC) (2/m) dt is not small.
//
// It acts right after the drift, as a boundary does, and before the boundaries added after it
// (a population's bounce-back, added after its cells), so that bounce-back sees the vertices
// where this step leaves them; the vertices it moves are listed for the neighbour list's check.
// Each cell's system is solved by conjugate gradients (each vertex's 3x3 block as the
// preconditioner, to 1e-5 of the right-hand side: 13 iterations at the chapter's eta_m and dt
// 0.002, 19 in the central form), the change's mean removed, so that the cell's momentum is kept to
// round-off. Cells in parallel (they share no vertex): the result does not depend on the thread
// count; the noise is a pure function of (seed, step, the edge's ids). Refused: over several MPI
// ranks, a vertex species that is not integrated, vertices of a rigid body. Not counted: the term's
// stress is not in the virial.
#include <memory>
#include <string>
#include <vector>

#include "core/cells/membrane_population.hpp"
#include "core/system/boundary.hpp"

namespace hemo::forces {

class MembraneViscosityImplicit : public system::Boundary {
 public:
  MembraneViscosityImplicit(std::shared_ptr<const cells::MembranePopulation> population,
                            double gammaT, double gammaC, double kBT);
  std::string name() const override { return "membrane_viscosity_implicit " + population_->name(); }
  std::vector<Slot> slots() const override { return {}; }
  void afterDrift(system::Simulation& sim, Drift& drift) override;
  void afterRebuild(system::Simulation&) override {}
  bool excludes(int, const double*) const override { return false; }

 private:
  std::shared_ptr<const cells::MembranePopulation> population_;
  double gammaT_, gammaC_, kBT_;
  std::vector<uint32_t> edgeA_, edgeB_;  // the mesh's edges' ends, for the noise loop
};

}  // namespace hemo::forces
