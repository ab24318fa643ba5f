#include "core/forces/membrane/membrane_viscosity_sweep.hpp"

#include <cmath>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/bodies/rigid_body.hpp"
#include "core/system/simulation.hpp"

namespace hemo::forces {

namespace {
constexpr uint64_t kSweepStream = 0x5a4d11;  // apart from the forces' and the DPD sweep's noise
constexpr int kSweepOrder = 51;              // before_forces (the header says why)
}  // namespace

MembraneViscositySweep::MembraneViscositySweep(
    std::shared_ptr<const cells::MembranePopulation> population, double gammaT, double gammaC,
    double kBT)
    : population_(std::move(population)), gammaT_(gammaT), gammaC_(gammaC), kBT_(kBT) {
  if (!(gammaT >= 0) || !(gammaC >= 0)) fail("membrane_viscosity: gammaT and gammaC must be >= 0");
  if (!(kBT >= 0)) fail("membrane_viscosity: kBT must be >= 0, got ", kBT);
}

std::vector<MembraneViscositySweep::Slot> MembraneViscositySweep::slots() const {
  return {{system::Stage::BeforeForces, kSweepOrder}};
}

void MembraneViscositySweep::refuseOverRanks(const system::Simulation& sim) {
  if (!sim.domain()) return;
  fail(
      "add_cells: viscosity_integration = \"exact\" runs on one rank only: over several, an "
      "edge's two vertices may live on two ranks, and the edges are relaxed one after the other");
}

void MembraneViscositySweep::act(system::Stage, system::Simulation& sim) {
  refuseOverRanks(sim);
  const system::Species& species = sim.species(population_->species());
  if (!species.integrated)
    fail("add_cells: viscosity_integration = \"exact\" needs the vertices' species '", species.name,
         "' integrated (frozen vertices would not see the impulses)");
  system::Particles& p = sim.particles();
  const int cells = population_->cellCount();
  const uint32_t nv = static_cast<uint32_t>(population_->verticesPerCell());
  for (const auto& c : sim.components())
    if (const auto* body = dynamic_cast<const bodies::RigidBody*>(c.get()))
      for (uint32_t memberId : body->memberIds())
        for (int cell = 0; cell < cells; ++cell)
          if (memberId >= population_->firstId(cell) && memberId < population_->firstId(cell) + nv)
            fail("add_cells: viscosity_integration = \"exact\", but vertices of cell ", cell + 1,
                 " belong to a rigid body, which moves by forces and would not see the sweep's "
                 "impulses: use the force (viscosity_integration = \"verlet\")");
  std::vector<double>& velocity = sim.halfStepVelocities();
  // with lambda != 1/2 the predicted velocities (vel) get the same changes
  double* predicted = &velocity == &p.vel ? nullptr : p.vel.data();
  double* v = velocity.data();
  const double* x = p.pos.data();
  const auto& edges = population_->mesh().edges();
  const double inverseMass = 1 / species.mass, M = 2 * inverseMass;
  const double dt = sim.dt();
  // the exact decay of the components along and across the edge, and their noise amplitudes
  const double decayAlong = std::exp(-(gammaT_ + gammaC_) * M * dt);
  const double decayAcross = std::exp(-gammaT_ * M * dt);
  const double noiseAlong = std::sqrt(kBT_ * M * (1 - decayAlong * decayAlong));
  const double noiseAcross = std::sqrt(kBT_ * M * (1 - decayAcross * decayAcross));
  const uint64_t key = stepKey(sim.seed(), static_cast<uint64_t>(sim.step() + 1), kSweepStream);
  uint64_t keys[3];
  for (int m = 0; m < 3; ++m) keys[m] = mix64(key + 0x9e3779b97f4a7c15ULL * (m + 1));
  const system::Box& box = sim.box();
  const double L[3] = {box.length(0), box.length(1), box.length(2)};
  const double inverseL[3] = {box.inversePeriod(0), box.inversePeriod(1), box.inversePeriod(2)};
#pragma omp parallel for schedule(dynamic, 1) num_threads(sim.threads())
  for (int cell = 0; cell < cells; ++cell) {
    const uint32_t first = population_->firstId(cell);
    for (const auto& e : edges) {
      const uint32_t idA = first + e.a, idB = first + e.b;
      const uint32_t a = p.indexOfId[idA], b = p.indexOfId[idB];
      double n[3], w[3];
      for (int k = 0; k < 3; ++k) {
        n[k] = x[3 * a + k] - x[3 * b + k];
        n[k] -= L[k] * std::rint(n[k] * inverseL[k]);  // the minimum image (0 on a closed axis)
        w[k] = v[3 * a + k] - v[3 * b + k];
      }
      const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (!(length > 0)) continue;
      for (double& c : n) c /= length;
      // two unit vectors across the edge: t1 from the axis least aligned with n, t2 = n x t1
      const int least = std::fabs(n[0]) <= std::fabs(n[1])
                            ? (std::fabs(n[0]) <= std::fabs(n[2]) ? 0 : 2)
                            : (std::fabs(n[1]) <= std::fabs(n[2]) ? 1 : 2);
      double t1[3] = {-n[least] * n[0], -n[least] * n[1], -n[least] * n[2]};
      t1[least] += 1;
      const double t1Length = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
      for (double& c : t1) c /= t1Length;
      const double t2[3] = {n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2],
                            n[0] * t1[1] - n[1] * t1[0]};
      const double along = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
      const double across1 = w[0] * t1[0] + w[1] * t1[1] + w[2] * t1[2];
      const double across2 = w[0] * t2[0] + w[1] * t2[1] + w[2] * t2[2];
      // eq. (3)-(4) for w, solved exactly over dt (the header)
      const double dAlong =
          along * (decayAlong - 1) + noiseAlong * gaussianPairNoise(keys[0], idA, idB);
      const double dAcross1 =
          across1 * (decayAcross - 1) + noiseAcross * gaussianPairNoise(keys[1], idA, idB);
      const double dAcross2 =
          across2 * (decayAcross - 1) + noiseAcross * gaussianPairNoise(keys[2], idA, idB);
      for (int k = 0; k < 3; ++k) {
        // the change of w, split between the two vertices by their masses (equal here)
        const double dw = dAlong * n[k] + dAcross1 * t1[k] + dAcross2 * t2[k];
        const double half = dw / M * inverseMass;
        v[3 * a + k] += half;
        v[3 * b + k] -= half;
        if (predicted) {
          predicted[3 * a + k] += half;
          predicted[3 * b + k] -= half;
        }
      }
    }
  }
}

}  // namespace hemo::forces
