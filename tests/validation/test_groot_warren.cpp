// The Groot-Warren fluid (rho = 3, a = 25, gamma = 4.5, kBT = 1, rc = 1, dt = 0.01, k = 1):
// kinetic temperature 1.00-1.01 and virial pressure within 1% of 23.69, the value LAMMPS
// (pair_style dpd, velocity-Verlet) gives for the same state point.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "core/system/simulation.hpp"

using hemo::Params;
using hemo::system::Simulation;

namespace {
struct Averages {
  double temperature, pressure, pressureError;
};

Averages measure(int threads, long long seed) {
  Params p;
  p.set("box", std::vector<double>{12, 12, 12});
  p.set("dt", 0.01);
  p.set("seed", double(seed));
  p.set("threads", double(threads));
  Simulation sim(p);
  int w = sim.addSpecies("water", 1);
  Params fill;
  fill.set("density", 3.0);
  fill.set("kBT", 1.0);
  sim.fill(w, fill);
  sim.dpd().set(w, w, hemo::forces::DpdCoefficients::make(25, 4.5, 1, 1, 1));
  sim.run(500);  // equilibrate
  // block averages of 100 samples (every 5 steps) give the statistical error
  const int blocks = 10, perBlock = 100;
  std::vector<double> blockP;
  double sumT = 0, sumP = 0;
  for (int b = 0; b < blocks; ++b) {
    double bp = 0;
    for (int k = 0; k < perBlock; ++k) {
      sim.run(5);
      sumT += sim.temperature();
      bp += sim.pressure();
    }
    blockP.push_back(bp / perBlock);
    sumP += bp;
  }
  const double meanP = sumP / (blocks * perBlock);
  double var = 0;
  for (double x : blockP) var += (x - meanP) * (x - meanP);
  Averages a{sumT / (blocks * perBlock), meanP, std::sqrt(var / (blocks - 1) / blocks)};
  std::printf("threads %d: T = %.4f  P = %.4f +- %.4f (LAMMPS: 23.69)\n", threads,
              a.temperature, a.pressure, a.pressureError);
  return a;
}
}  // namespace

TEST_CASE("temperature and pressure of the Groot-Warren fluid") {
  Averages a = measure(2, 17);
  CHECK(a.temperature >= 1.00);
  CHECK(a.temperature <= 1.01);
  CHECK(std::abs(a.pressure - 23.69) < 0.01 * 23.69);
}

TEST_CASE("1 and 2 threads, different seeds: statistically the same state") {
  Averages one = measure(1, 23), two = measure(2, 29);
  CHECK(std::abs(one.temperature - two.temperature) < 0.01);
  CHECK(std::abs(one.pressure - two.pressure) <
        4 * std::sqrt(one.pressureError * one.pressureError + two.pressureError * two.pressureError) + 0.02);
}
