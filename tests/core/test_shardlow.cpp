// The Shardlow sweep (shardlow_sweep.hpp): one pair's exact relaxation by hand, stability where
// the velocity-Verlet force breaks down, the temperature of a fluid thermostatted by the sweep
// alone, thread independence, and the errors.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "core/base/error.hpp"
#include "core/forces/pair/dpd.hpp"
#include "core/forces/pair/shardlow_sweep.hpp"
#include "core/system/simulation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::forces::DpdCoefficients;
using hemo::forces::ShardlowSweep;
using hemo::system::Simulation;
using hemo::testing::within;
using Dissipation = DpdCoefficients::Dissipation;

namespace {

Simulation box(double side, double dt, int threads) {
  hemo::Params p;
  p.set("box", std::vector<double>{side, side, side});
  p.set("dt", dt);
  p.set("seed", 5.0);
  p.set("threads", double(threads));
  return Simulation(p);
}

// two particles of masses 1 and 2 across the periodic boundary, coupled by a pair without a
// conservative force and without noise
Simulation twoParticles(double gamma, Dissipation dissipation) {
  Simulation sim = box(5, 0.01, 1);
  int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 2);
  sim.addParticles(a, {4.8, 1.0, 1.0}, {0.3, -0.1, 0.2});
  sim.addParticles(b, {0.2, 1.3, 0.8}, {-0.4, 0.5, 0.1});
  sim.dpd().set(a, b, DpdCoefficients::make(0, gamma, 0, 1, 0.25, dissipation));
  ShardlowSweep::attachIfNeeded(sim);
  return sim;
}

// (v_i - v_j) . e_ij of particles 0 and 1, with e_ij from the minimum image
double relativeAlongPair(const Simulation& sim) {
  const auto& p = sim.particles();
  const size_t i = p.indexOfId[0], j = p.indexOfId[1];
  double d[3], u = 0, r2 = 0;
  for (int k = 0; k < 3; ++k) {
    d[k] = p.pos[3 * i + k] - p.pos[3 * j + k];
    d[k] -= 5 * std::rint(d[k] / 5);
    r2 += d[k] * d[k];
  }
  for (int k = 0; k < 3; ++k) u += (p.vel[3 * i + k] - p.vel[3 * j + k]) * d[k] / std::sqrt(r2);
  return u;
}

}  // namespace

TEST_CASE("shardlow: one pair's relative velocity along e_ij relaxes exactly, momentum kept") {
  const double gamma = 20, dt = 0.01;
  Simulation sim = twoParticles(gamma, Dissipation::Shardlow);
  sim.run(1);
  const auto& p = sim.particles();
  const size_t i = p.indexOfId[0], j = p.indexOfId[1];
  // by hand: no force, so the drift is x + dt v; then the sweep from there
  const double v0i[3] = {0.3, -0.1, 0.2}, v0j[3] = {-0.4, 0.5, 0.1};
  double d[3], r2 = 0;
  const double xi[3] = {4.8, 1.0, 1.0}, xj[3] = {0.2, 1.3, 0.8};
  for (int k = 0; k < 3; ++k) {
    d[k] = (xi[k] + dt * v0i[k]) - (xj[k] + dt * v0j[k]);
    d[k] -= 5 * std::rint(d[k] / 5);
    r2 += d[k] * d[k];
  }
  const double r = std::sqrt(r2);
  double u = 0;
  for (int k = 0; k < 3; ++k) u += (v0i[k] - v0j[k]) * d[k] / r;
  const double wD = std::sqrt(1 - r), imSum = 1 + 0.5;  // w^D = (1 - r)^(2k), k = 0.25
  const double uNew = u * std::exp(-gamma * wD * imSum * dt);
  const double dp = (uNew - u) / imSum;
  for (int k = 0; k < 3; ++k) {
    CHECK(p.vel[3 * i + k] == within(v0i[k] + dp * d[k] / r, 1e-12));
    CHECK(p.vel[3 * j + k] == within(v0j[k] - 0.5 * dp * d[k] / r, 1e-12));
    CHECK(p.vel[3 * i + k] + 2 * p.vel[3 * j + k] == within(v0i[k] + 2 * v0j[k], 1e-14));
  }
  CHECK(p.force[3 * i] == 0);  // the pair's force has no dissipative part left
}

TEST_CASE("shardlow: stable where the velocity-Verlet force is not (gamma w^D dt / mu = 50)") {
  // r = 0.412 at the start: w^D = 0.767; gamma = 4350 makes gamma w^D (1/m_i + 1/m_j) dt = 50
  const double gamma = 4350;
  Simulation swept = twoParticles(gamma, Dissipation::Shardlow);
  const double u0 = relativeAlongPair(swept);
  swept.run(1);
  const double u1 = relativeAlongPair(swept);
  CHECK(std::abs(u1) < 1e-15 * std::abs(u0) + 1e-15);  // relaxed at once, no overshoot
  swept.run(20);
  CHECK(std::abs(relativeAlongPair(swept)) < 1e-12);

  Simulation explicitForce = twoParticles(gamma, Dissipation::Verlet);
  explicitForce.run(1);
  CHECK(std::abs(relativeAlongPair(explicitForce)) > 10 * std::abs(u0));  // overshoots
}

TEST_CASE(
    "shardlow: a fluid thermostatted by the sweep alone keeps kBT, the same on 1 and 2 threads") {
  std::vector<double> positions[2];
  for (int threads : {1, 2}) {
    Simulation sim = box(8, 0.01, threads);
    int w = sim.addSpecies("w", 1);
    hemo::Params fill;
    fill.set("density", 3.0);
    fill.set("kBT", 1.0);
    sim.fill(w, fill);
    sim.dpd().set(w, w, DpdCoefficients::make(25, 4.5, 1, 1, 1, Dissipation::Shardlow));
    ShardlowSweep::attachIfNeeded(sim);
    sim.run(300);
    double T = 0;
    const int samples = 400;
    for (int s = 0; s < samples; ++s) {
      sim.run(5);
      T += sim.temperature() / samples;
    }
    INFO("threads ", threads, ": T = ", T);
    // over 20 time units, four seeds gave 0.991-1.005 (the velocity-Verlet force 0.999-1.010)
    CHECK(T == doctest::Approx(1).epsilon(0.02));
    const auto m = sim.momentum();
    for (double c : m) CHECK(std::abs(c) < 1e-10);
    positions[threads - 1] = sim.positions(-1);
  }
  CHECK(positions[0] == positions[1]);  // bitwise
}

TEST_CASE("shardlow: errors name what is wrong") {
  hemo::Params p("dpd");
  p.set("a", 0.0);
  p.set("gamma", 4.5);
  p.set("kBT", 1.0);
  p.set("dissipation", std::string("implicit"));
  CHECK_THROWS_WITH_AS(DpdCoefficients::fromParams(p), doctest::Contains("dissipation"),
                       hemo::Error);
  // a frozen species cannot take the sweep's impulses
  Simulation sim = twoParticles(20, Dissipation::Shardlow);
  sim.freezeSpecies(1);
  CHECK_THROWS_WITH_AS(sim.run(1), doctest::Contains("b is not integrated"), hemo::Error);
}
