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
  checkParameters(gammaT, gammaC, kBT);
  if (population_)
    for (const auto& e : population_->mesh().edges()) {
      edgeA_.push_back(static_cast<uint32_t>(e.a));
      edgeB_.push_back(static_cast<uint32_t>(e.b));
    }
}

void MembraneViscositySweep::checkParameters(double gammaT, double gammaC, double kBT) {
  if (!(gammaT >= 0) || !(gammaC >= 0)) fail("membrane_viscosity: gammaT and gammaC must be >= 0");
  if (!(kBT >= 0)) fail("membrane_viscosity: kBT must be >= 0, got ", kBT);
}

void MembraneViscositySweep::edgeNoise(uint64_t key, uint32_t first, const std::vector<uint32_t>& a,
                                       const std::vector<uint32_t>& b, double* g0, double* g1,
                                       double* g2) {
  uint64_t keys[2];
  for (int m = 0; m < 2; ++m) keys[m] = mix64(key + 0x9e3779b97f4a7c15ULL * (m + 1));
  const uint32_t* ea = a.data();
  const uint32_t* eb = b.data();
  const size_t ne = a.size();
#pragma omp simd
  for (size_t k = 0; k < ne; ++k) {
    double first0, second0, third0;
    gaussianPairNoise3(keys[0], keys[1], first + ea[k], first + eb[k], first0, second0, third0);
    g0[k] = first0;
    g1[k] = second0;
    g2[k] = third0;
  }
}

void MembraneViscositySweep::gatherCell(const system::Particles& p, uint32_t first, uint32_t nv,
                                        const double* v, const double* predicted, uint32_t* index,
                                        double* xl, double* vl, double* pl) {
  const double* x = p.pos.data();
  for (uint32_t k = 0; k < nv; ++k) {
    const uint32_t i = index[k] = p.indexOfId[first + k];
    for (int a = 0; a < 3; ++a) {
      xl[3 * k + a] = x[3 * size_t(i) + a];
      vl[3 * k + a] = v[3 * size_t(i) + a];
      if (predicted) pl[3 * k + a] = predicted[3 * size_t(i) + a];
    }
  }
}

void MembraneViscositySweep::scatterCell(const uint32_t* index, uint32_t nv, const double* xl,
                                         const double* vl, const double* pl, double* x, double* v,
                                         double* predicted) {
  for (uint32_t k = 0; k < nv; ++k)
    for (int a = 0; a < 3; ++a) {
      if (x) x[3 * size_t(index[k]) + a] = xl[3 * k + a];
      v[3 * size_t(index[k]) + a] = vl[3 * k + a];
      if (predicted) predicted[3 * size_t(index[k]) + a] = pl[3 * k + a];
    }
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

void MembraneViscositySweep::checkVertices(const system::Simulation& sim,
                                           const cells::MembranePopulation& population,
                                           const char* integration) {
  refuseOverRanks(sim);
  const system::Species& species = sim.species(population.species());
  if (!species.integrated)
    fail("add_cells: viscosity_integration = \"", integration, "\" needs the vertices' species '",
         species.name, "' integrated (frozen vertices would not see its velocity changes)");
  const int cells = population.cellCount();
  const uint32_t nv = static_cast<uint32_t>(population.verticesPerCell());
  for (const auto& c : sim.components())
    if (const auto* body = dynamic_cast<const bodies::RigidBody*>(c.get()))
      for (uint32_t memberId : body->memberIds())
        for (int cell = 0; cell < cells; ++cell)
          if (memberId >= population.firstId(cell) && memberId < population.firstId(cell) + nv)
            fail("add_cells: viscosity_integration = \"", integration, "\", but vertices of cell ",
                 cell + 1,
                 " belong to a rigid body, which moves by forces and would not see its velocity "
                 "changes: use the force (viscosity_integration = \"verlet\")");
}

void MembraneViscositySweep::act(system::Stage, system::Simulation& sim) {
  checkVertices(sim, *population_, "exact");
  const system::Species& species = sim.species(population_->species());
  system::Particles& p = sim.particles();
  const int cells = population_->cellCount();
  const uint32_t nv = static_cast<uint32_t>(population_->verticesPerCell());
  std::vector<double>& velocity = sim.halfStepVelocities();
  // with lambda != 1/2 the predicted velocities (vel) get the same changes
  double* predicted = &velocity == &p.vel ? nullptr : p.vel.data();
  double* v = velocity.data();
  const auto& edges = population_->mesh().edges();
  const double inverseMass = 1 / species.mass, M = 2 * inverseMass;
  const double share = inverseMass / M;  // of the change of w, each vertex's (1/2 here)
  const double dt = sim.dt();
  // the exact decay of the components along and across the edge, and their noise amplitudes
  const double decayAlong = std::exp(-(gammaT_ + gammaC_) * M * dt);
  const double decayAcross = std::exp(-gammaT_ * M * dt);
  const double noiseAlong = std::sqrt(kBT_ * M * (1 - decayAlong * decayAlong));
  const double noiseAcross = std::sqrt(kBT_ * M * (1 - decayAcross * decayAcross));
  const uint64_t key = stepKey(sim.seed(), static_cast<uint64_t>(sim.step() + 1), kSweepStream);
  const system::Box& box = sim.box();
  const double L[3] = {box.length(0), box.length(1), box.length(2)};
  const double inverseL[3] = {box.inversePeriod(0), box.inversePeriod(1), box.inversePeriod(2)};
  // each cell's vertices are gathered once into a thread's own arrays (the sweep visits each
  // vertex about six times, from edges in the mesh's order, and the particle arrays are in the
  // neighbour list's order, where a cell's vertices lie far apart), relaxed there edge by edge,
  // and written back; the cell's noise is drawn first, for all of its edges, in a loop that
  // vectorises (it does not depend on the velocities)
  const size_t ne = edges.size();
#pragma omp parallel num_threads(sim.threads())
  {
    std::vector<uint32_t> index(nv);
    std::vector<double> xl(3 * size_t(nv)), vl(3 * size_t(nv)), pl(predicted ? 3 * size_t(nv) : 0);
    std::vector<double> noise0(ne), noise1(ne), noise2(ne);
#pragma omp for schedule(dynamic, 1)
    for (int cell = 0; cell < cells; ++cell) {
      const uint32_t first = population_->firstId(cell);
      gatherCell(p, first, nv, v, predicted, index.data(), xl.data(), vl.data(), pl.data());
      edgeNoise(key, first, edgeA_, edgeB_, noise0.data(), noise1.data(), noise2.data());
      for (size_t edge = 0; edge < ne; ++edge) {
        const auto& e = edges[edge];
        const size_t a = 3 * size_t(e.a), b = 3 * size_t(e.b);
        double n[3], w[3];
        for (int k = 0; k < 3; ++k) {
          n[k] = xl[a + k] - xl[b + k];
          n[k] -= L[k] * std::rint(n[k] * inverseL[k]);  // the minimum image (0 on a closed axis)
          w[k] = vl[a + k] - vl[b + k];
        }
        const double length2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (!(length2 > 0)) continue;
        const double inverseLength = 1 / std::sqrt(length2);
        for (double& c : n) c *= inverseLength;
        // eq. (3)-(4) for w, solved exactly over dt (the header): the component along the edge
        // and the two across it, each with its decay and its Gaussian noise. The noise is one
        // Gaussian vector g of the lab's axes split the same way: its part along the edge and
        // its part across it are independent, of unit variance per direction, as three
        // numbers on the edge's own axes would be.
        const double g[3] = {noise0[edge], noise1[edge], noise2[edge]};
        const double along = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
        const double gAlong = g[0] * n[0] + g[1] * n[1] + g[2] * n[2];
        const double changeAlong = along * (decayAlong - 1) + noiseAlong * gAlong;
        for (int k = 0; k < 3; ++k) {
          // the change of w, split between the two vertices by their masses (equal here)
          const double dw = changeAlong * n[k] + (decayAcross - 1) * (w[k] - along * n[k]) +
                            noiseAcross * (g[k] - gAlong * n[k]);
          const double half = dw * share;
          vl[a + k] += half;
          vl[b + k] -= half;
          if (predicted) {
            pl[a + k] += half;
            pl[b + k] -= half;
          }
        }
      }
      scatterCell(index.data(), nv, xl.data(), vl.data(), pl.data(), nullptr, v, predicted);
    }
  }
}

}  // namespace hemo::forces
