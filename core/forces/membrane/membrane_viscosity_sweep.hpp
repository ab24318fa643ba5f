#pragma once
// Eq. (3)-(4), the membrane viscosity, integrated exactly edge by edge before the step's forces
// instead of as a force (`add_cells{viscosity_integration = "exact"}`; the force is the default).
// For one edge (a, b) the dissipative and random forces of eq. (3)-(4) change only the relative
// velocity w = v_a - v_b: its component along e_ab relaxes at the rate (gammaT + gammaC) M and
// the two across it at gammaT M, with M = 1/m_a + 1/m_b, and the noise of eq. (4) is the one
// that keeps each component at kBT M (its variance per direction is 2 kBT times the rate over M).
// Each component is an Ornstein-Uhlenbeck process with the exact solution over dt
//   w' = w exp(-lambda dt) + sqrt(kBT M (1 - exp(-2 lambda dt))) xi,
// xi a Gaussian number of unit variance (the three of an edge: one Gaussian vector of the lab's
// axes, split into its part along the edge and its part across it), and the change of momentum
// (w' - w) / M goes to a and its opposite to b. The edges are visited one after the other (each
// cell's in the mesh's edge order, from the velocities the earlier ones left): each update is a
// contraction, so the membrane viscosity of the chapter (eta_m = 0.022 Pa s, gammaT in the hundreds
// in model units) runs at the step the other terms allow, where the force needs gammaT M dt well
// below 1. After the drift and before the step's forces, on the half-step velocities (and the
// predicted ones), so that the velocity-dependent forces computed next (the membrane-fluid
// coupling's dissipation) see the velocities it left: run after them (until 2026-12-24), a cell
// beside the explicit no-slip coupling could run away within a few steps, each velocity change of
// one sub-step undone with interest by the other. Cells in parallel (they share no vertex), so the
// result does not depend on the thread count; the noise is a pure function of (seed, step, the
// edge's ids). The equilibrium distribution is the force's; a trajectory is not (other random
// numbers, another splitting). What it falls short of: it relaxes the velocities apart from the
// drift, so where (gammaT + gammaC) M dt is not small a cell's smooth motions (a turn, a strain)
// are braked less than eq. (3) asks (a red cell's rotational friction at the chapter's eta_m, M
// = 2: 0.57 of eq. (3)'s at dt 0.002, 0.93 at 0.0005; tests/validation/
// test_membrane_viscosity_realised.lua, docs/cells.md).
//
// Refused: over several MPI ranks (an edge's two vertices may live on two ranks), a vertex
// species that is not integrated, and vertices of a rigid body (moved by forces, they would not
// see the impulses). Not counted: the term's stress is not in the virial.
#include <memory>
#include <string>
#include <vector>

#include "core/cells/membrane_population.hpp"
#include "core/system/component.hpp"
#include "core/system/particles.hpp"

namespace hemo::forces {

class MembraneViscositySweep : public system::Component {
 public:
  MembraneViscositySweep(std::shared_ptr<const cells::MembranePopulation> population, double gammaT,
                         double gammaC, double kBT);
  std::string name() const override { return "membrane_viscosity_sweep " + population_->name(); }
  std::vector<Slot> slots() const override;
  void act(system::Stage, system::Simulation& sim) override;
  // Throws, saying why, when `sim` runs over several MPI ranks.
  static void refuseOverRanks(const system::Simulation& sim);
  // Throws, naming the integration, over several ranks, for vertices that are not integrated
  // and for vertices of a rigid body (both would not see the velocity changes).
  static void checkVertices(const system::Simulation& sim,
                            const cells::MembranePopulation& population, const char* integration);
  // Throws unless gammaT, gammaC and kBT are >= 0 (shared with the implicit solve).
  static void checkParameters(double gammaT, double gammaC, double kBT);
  // Eq. (4)'s Gaussian numbers of one cell's edges, three an edge (g0, g1, g2: the lab's axes),
  // a pure function of the step's key, the stream and the edge's two vertex ids (`first` plus
  // the mesh's edge ends `a`, `b`), drawn in a loop that vectorises.
  static void edgeNoise(uint64_t key, uint32_t first, const std::vector<uint32_t>& a,
                        const std::vector<uint32_t>& b, double* g0, double* g1, double* g2);
  // One cell's vertices (ids first to first + nv - 1) copied into a thread's arrays in the
  // mesh's order (xyz each): their places in the particle arrays into `index`, positions,
  // half-step velocities and, with `predicted`, predicted velocities. scatterCell writes the
  // velocities back, and the positions too where `x` is given.
  static void gatherCell(const system::Particles& p, uint32_t first, uint32_t nv, const double* v,
                         const double* predicted, uint32_t* index, double* xl, double* vl,
                         double* pl);
  static void scatterCell(const uint32_t* index, uint32_t nv, const double* xl, const double* vl,
                          const double* pl, double* x, double* v, double* predicted);

 private:
  std::shared_ptr<const cells::MembranePopulation> population_;
  double gammaT_, gammaC_, kBT_;
  // the mesh's edges' two vertices, in arrays of their own (the noise loop reads them in vector
  // registers)
  std::vector<uint32_t> edgeA_, edgeB_;
};

}  // namespace hemo::forces
