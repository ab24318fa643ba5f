#pragma once
// The Shardlow sweep: the dissipative and random parts of the DPD pairs marked
// `dissipation = "shardlow"` (dpd.hpp), integrated pair by pair after the step's forces
// (Shardlow 2003, the S1 splitting of the DPD equations). For one pair the two forces of
// eq. (17)-(18) change only u = (v_i - v_j) . e_ij, by an Ornstein-Uhlenbeck process:
//   du = -gamma w^D (1/m_i + 1/m_j) u dt + sigma w^R (1/m_i + 1/m_j) dW,
// whose exact solution over dt is
//   u' = u exp(-lambda dt) + sqrt(kBT (1/m_i + 1/m_j) (1 - exp(-2 lambda dt))) xi,
//   lambda = gamma w^D (1/m_i + 1/m_j),  xi a Gaussian number of unit variance,
// and the change of momentum mu (u' - u) e_ij (mu the reduced mass) goes to i and -mu (u' - u)
// e_ij to j. The pairs are visited one after the other, each from the velocities the earlier ones
// left: every pair's update is a contraction, so the sweep is stable at any gamma dt / m, where
// the velocity-Verlet force breaks down once gamma w^D dt / m approaches 1 (the no-slip
// coupling of a membrane at a short reach: fluid_coupling.hpp). Momentum is conserved pair by
// pair; the temperature kBT is exact for each pair on its own.
//
// Where in the step: between the after_forces stage's start and the final half kick, on the
// half-step velocities, with the positions of the new step (B(dt/2) A(dt) O(dt) B(dt/2): the
// half kick, the drift, the sweep, the half kick). Order: the list's even slabs, then its odd
// slabs (pairs of two slabs of the same parity share no particle), each slab's rows in order, so
// the result does not depend on the thread count. The noise is a pure function of (seed, step,
// the pair's ids).
//
// Refused: over several MPI ranks (the pairs of two ranks that share a particle would be relaxed
// side by side, from the same velocities, and their changes added: unstable at large gamma dt /
// m); a species that is not integrated, or particles of a rigid body (walls and bodies move by
// forces and would not see the sweep's impulses). Not counted: the swept pairs' dissipative and
// random stress is not in the virial (the pressure has the conservative and Verlet pairs only).
#include <string>
#include <vector>

#include "core/forces/pair/pair_loop.hpp"
#include "core/system/component.hpp"

namespace hemo::forces {

class DpdForce;

class ShardlowSweep : public system::Component {
 public:
  explicit ShardlowSweep(const DpdForce& dpd) : dpd_(dpd) {}
  std::string name() const override { return "shardlow_sweep"; }
  std::vector<Slot> slots() const override;
  void act(system::Stage, system::Simulation& sim) override;

  // Adds the sweep to `sim` if its DPD table has Shardlow pairs and it has none yet.
  static void attachIfNeeded(system::Simulation& sim);
  // Throws, saying why, when `sim` runs over several MPI ranks.
  static void refuseOverRanks(const system::Simulation& sim);
  // Pairs swept in the last step (for the tests).
  size_t lastPairs() const { return lastPairs_; }

 private:
  const DpdForce& dpd_;
  ShortPairList list_;
  size_t lastPairs_ = 0;
};

}  // namespace hemo::forces
