// Benchmark: membrane forces of a population of 100 cells of 500 vertices (springs, bending,
// area and volume, viscosity with noise), in vertex-steps per second, next to the plain
// Groot-Warren fluid (32,000 particles) in particle-steps per second, in the same run.
//
//   bench_membrane [THREADS] [STEPS] [REPEATS]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/base/units.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/cells/rbc_model.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"

using namespace hemo;

namespace {

double timeRun(system::Simulation& sim, long steps) {
  auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  const long steps = argc > 2 ? std::atol(argv[2]) : 300;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;

  // the fluid of bench_dpd
  Params fp;
  const double L = std::cbrt(32000 / 3.0);
  fp.set("box", std::vector<double>{L, L, L});
  fp.set("threads", double(threads));
  system::Simulation fluid(fp);
  int w = fluid.addSpecies("water", 1);
  Params fill;
  fill.set("count", 32000.0);
  fill.set("kBT", 1.0);
  fluid.fill(w, fill);
  fluid.dpd().set(w, w, forces::DpdCoefficients::make(25, 4.5, 1, 1, 1));
  fluid.run(200);

  // 100 cells of 500 vertices on a 5 x 5 x 4 grid, healthy-cell parameters
  Params mp;
  mp.set("box", std::vector<double>{60, 60, 48});
  mp.set("dt", 0.002);
  mp.set("threads", double(threads));
  system::Simulation cells(mp);
  int s = cells.addSpecies("membrane", 1);
  auto mesh = mesh::biconcave(500);
  Units units = Units::fromScales(1e-6, 1, 310, 0.0945, 1e-2);
  auto q = cells::rbcParameters(cells::RbcProperties{}, units, mesh);
  cells::CellSetup setup;  // as sim:add_cells does: the four terms evaluated together
  setup.name = "rbc";
  setup.mesh = mesh;
  setup.species = s;
  setup.parameters = q;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k) setup.centers.emplace_back(12 * i + 6, 12 * j + 6, 12 * k + 6);
  cells::addCells(cells, setup);
  cells.run(50);

  std::vector<double> fluidRate, membraneRate;
  for (int r = 0; r < repeats; ++r) {  // alternate, so both see the same machine
    fluidRate.push_back(32000.0 * steps / timeRun(fluid, steps));
    membraneRate.push_back(50000.0 * steps / timeRun(cells, steps));
  }
  const double f = median(fluidRate), m = median(membraneRate);
  std::printf("threads %d: fluid particle-steps/s %.4g (%.1f ns each), membrane vertex-steps/s %.4g "
              "(%.1f ns each); a vertex-step costs %.2f fluid particle-steps\n",
              threads, f, 1e9 / f, m, 1e9 / m, f / m);
  return 0;
}
