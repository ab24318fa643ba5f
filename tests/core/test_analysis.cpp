// RDF and MSD against cases with known answers.
#include <doctest/doctest.h>

#include <cmath>

#include "core/analysis/msd.hpp"
#include "core/analysis/rdf.hpp"
#include "core/base/error.hpp"
#include "core/system/simulation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using hemo::Params;
using hemo::system::Simulation;

namespace {
Simulation idealGas(double L, long count, bool periodic = true) {
  Params p;
  p.set("box", std::vector<double>{L, L, L});
  p.set("periodic", std::vector<bool>{periodic, periodic, periodic});
  p.set("threads", 1.0);
  p.set("seed", 4.0);
  Simulation sim(p);
  int w = sim.addSpecies("gas", 1);
  Params fill;
  fill.set("count", double(count));
  fill.set("kBT", 1.0);
  sim.fill(w, fill);
  return sim;
}
}  // namespace

TEST_CASE("g(r) of uniformly random points is 1") {
  Simulation sim = idealGas(10, 6000);
  auto g = hemo::analysis::radialDistribution(sim, 0, 0, 3.0, 10);
  // each bin holds >= 6000 * 6 * 4 pi r^2 dr ~ 1.4e4 pairs at the first bin: 1% noise
  for (size_t b = 0; b < g.g.size(); ++b) CHECK(g.g[b] == within(1.0, 0.05));
  CHECK(g.r[0] == doctest::Approx(0.15));
  CHECK_THROWS_WITH_AS(hemo::analysis::radialDistribution(sim, 0, 0, 6.0, 10),
                       doctest::Contains("exceeds half the box"), hemo::Error);
}

TEST_CASE("g(r) of a simple cubic lattice has its peak at the lattice spacing") {
  Params p;
  p.set("box", std::vector<double>{8, 8, 8});
  p.set("threads", 1.0);
  Simulation sim(p);
  int w = sim.addSpecies("crystal", 1);
  std::vector<double> x, v;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) {
        x.insert(x.end(), {i + 0.5, j + 0.5, k + 0.5});
        v.insert(v.end(), {0, 0, 0});
      }
  sim.addParticles(w, x, v);
  auto g = hemo::analysis::radialDistribution(sim, w, w, 1.5, 15);
  // 6 neighbours at r = 1 in the bin [1.0, 1.1): g = 6 / (rho 4/3 pi (1.1^3 - 1))
  CHECK(g.g[10] == doctest::Approx(6 / (4.0 / 3.0 * M_PI * (1.331 - 1.0))));
  for (int b = 0; b < 10; ++b) CHECK(g.g[b] == 0);
}

TEST_CASE("MSD of free particles is (v t)^2, across periodic boundaries") {
  Simulation sim = idealGas(5, 200);
  std::vector<double> v0 = sim.velocities(-1);
  double meanV2 = 0;
  for (size_t i = 0; i < v0.size(); ++i) meanV2 += v0[i] * v0[i];
  meanV2 /= 200;
  hemo::analysis::MsdTracker msd(sim, 0);
  sim.run(1000);  // t = 10: every particle crosses the box several times
  CHECK(msd.value(sim) == within(meanV2 * 100, 1e-9));
  msd.reset(sim);
  CHECK(msd.value(sim) == 0);
}
