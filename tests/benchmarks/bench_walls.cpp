// Benchmark: the cost of walls per fluid particle-step. A channel between two frozen-particle
// plates (fluid 24 x 24 x 24 between plates one cutoff thick) against a periodic box with the
// same number of fluid particles, alternating in the same run; medians of the repeats. The walls
// run twice: with image velocities (the default) and as a plain frozen layer.
//
//   bench_walls [THREADS] [STEPS] [REPEATS] [KIND]    KIND: channel (default) or tube
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/system/simulation.hpp"
#include "core/walls/wall.hpp"

using hemo::Params;
using hemo::system::Simulation;

namespace {

std::unique_ptr<Simulation> make(std::vector<double> box, int threads) {
  Params p;
  p.set("box", box);
  p.set("dt", 0.01);
  p.set("seed", 7.0);
  p.set("threads", double(threads));
  auto sim = std::make_unique<Simulation>(p);
  int w = sim->addSpecies("fluid", 1);
  sim->dpd().set(w, w, hemo::forces::DpdCoefficients::make(25, 4.5, 1, 1, 1));
  return sim;
}

void fill(Simulation& sim, double density) {
  Params f;
  f.set("density", density);
  f.set("kBT", 1.0);
  sim.fill(0, f);
}

double fluidRate(Simulation& sim, long steps) {
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return double(sim.count(0)) * steps / s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  const long steps = argc > 2 ? std::atol(argv[2]) : 300;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const std::string kind = argc > 4 ? argv[4] : "channel";

  auto build = [&](bool images, std::shared_ptr<hemo::walls::Wall>& wall) {
    std::unique_ptr<Simulation> sim;
    hemo::walls::WallSetup setup;
    if (kind == "tube") {
      sim = make({24, 30, 30}, threads);
      setup.shape =
          std::make_shared<hemo::walls::Cylinder>(0, hemo::walls::Point{0, 15, 15}, 13.5, true);
    } else {
      sim = make({24, 24, 28}, threads);
      setup.shape = std::make_shared<hemo::walls::Channel>(2, 2, 26);
    }
    setup.fluid = 0;
    setup.density = 3;
    setup.imageVelocities = images;
    wall = hemo::walls::Wall::add(*sim, setup);
    fill(*sim, 3);
    sim->setBodyForce(0, {0.02, 0, 0});
    sim->run(200);
    return sim;
  };
  std::shared_ptr<hemo::walls::Wall> wall, plainWall;
  auto frozenOnly = build(false, plainWall);
  auto walled = build(true, wall);
  const double n = double(walled->count(0));
  auto plain = make({std::cbrt(n / 3), std::cbrt(n / 3), std::cbrt(n / 3)}, threads);
  fill(*plain, 3);
  plain->run(200);
  std::vector<double> withWalls, withPlainWalls, without;
  for (int r = 0; r < repeats; ++r) {
    without.push_back(fluidRate(*plain, steps));
    withPlainWalls.push_back(fluidRate(*frozenOnly, steps));
    withWalls.push_back(fluidRate(*walled, steps));
  }
  const double a = median(without), b = median(withWalls), c = median(withPlainWalls);
  auto buildsPerStep = [&](const Simulation& sim) {
    return double(sim.neighborList().buildCount()) / double(sim.step());
  };
  std::printf("%s: %.0f fluid + %zu wall particles, %d thread(s), %ld steps x %d\n", kind.c_str(),
              n, wall->particleCount(), threads, steps, repeats);
  std::printf("  periodic fluid, same count: %.3e fluid particle-steps/s (%.2f ms/step)\n", a,
              n / a * 1e3);
  std::printf("  with walls:                 %.3e fluid particle-steps/s (%.2f ms/step)\n", b,
              n / b * 1e3);
  std::printf("  plain frozen walls:         %.3e fluid particle-steps/s (%.2f ms/step)\n", c,
              n / c * 1e3);
  std::printf(
      "  walls add %.1f%% to the cost of a fluid particle-step (plain frozen walls %.1f%%)\n",
      100 * (a / b - 1), 100 * (a / c - 1));
  std::printf("  neighbour-list builds per step: periodic %.3f, walls %.3f, plain walls %.3f\n",
              buildsPerStep(*plain), buildsPerStep(*walled), buildsPerStep(*frozenOnly));
  return 0;
}
