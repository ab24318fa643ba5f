// Benchmark: particle-steps per second of a DPD fluid, and peak memory per particle. Two
// fluids: the Groot-Warren fluid (rho = 3, a = 25, gamma = 4.5, kBT = 1, rc = 1, k = 1,
// dt = 0.01), the system of ../shared/tools/lammps-baseline, and the blood model's solvent
// (rho = 3, a = 4, gamma = 30, kBT = 0.0945, rc = 1.5, k = 0.25, dt = 0.005; hemodpd.fluids'
// blood_solvent). Each configuration runs in its own child process so that its peak resident
// memory is its own.
//
//   bench_dpd                      # 32k and 256k particles, 1 and 2 threads, 1e6 memory
//   bench_dpd N THREADS [STEPS] [REPEATS] [SKIN] [gw|blood] [undo|no_undo]
//
// no_undo makes the simulation with undo = false: the integrator works in place and keeps no
// copy of the step's starting state (88 bytes a particle; the same trajectory).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "core/system/simulation.hpp"

using hemo::Params;
using hemo::system::Simulation;

namespace {

double residentMiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

double peakMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

struct Fluid {
  const char* name;
  double a, gamma, kBT, rc, k, dt;
};
const Fluid kGrootWarren{"gw", 25, 4.5, 1, 1, 1, 0.01};
const Fluid kBloodSolvent{"blood", 4, 30, 0.0945, 1.5, 0.25, 0.005};

void runOne(long n, int threads, long steps, int repeats, double skin, const Fluid& fluid,
            bool undo) {
  const double before = residentMiB();
  const double L = std::cbrt(n / 3.0);
  Params p;
  p.set("box", std::vector<double>{L, L, L});
  p.set("dt", fluid.dt);
  p.set("seed", 7.0);
  p.set("threads", double(threads));
  p.set("skin", skin);
  p.set("undo", undo);
  Simulation sim(p);
  int w = sim.addSpecies("water", 1);
  Params fill;
  fill.set("count", double(n));
  fill.set("kBT", fluid.kBT);
  sim.fill(w, fill);
  sim.dpd().set(
      w, w,
      hemo::forces::DpdCoefficients::make(fluid.a, fluid.gamma, fluid.kBT, fluid.rc, fluid.k));
  sim.run(200);  // warm-up: the random start relaxes, the list settles
  std::vector<double> rates;
  long builds0 = sim.neighborList().buildCount();
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(double(n) * steps / s);
  }
  std::sort(rates.begin(), rates.end());
  double median = rates[rates.size() / 2];
  double perStep = double(sim.neighborList().buildCount() - builds0) / (double(steps) * repeats);
  std::printf(
      "hemodpd fluid: %s particles: %ld threads: %d particle-steps/s: %.4g (median of %d x %ld "
      "steps, "
      "min %.4g max %.4g)  ms/step: %.3f  list builds/step: %.3f  T: %.4f  P: %.3f  "
      "peak bytes/particle: %.0f (%.0f above start)  skin: %.2f  undo: %s\n",
      fluid.name, n, threads, median, repeats, steps, rates.front(), rates.back(), 1e3 * n / median,
      perStep, sim.temperature(), sim.pressure(), peakMiB() * 1048576.0 / n,
      (peakMiB() - before) * 1048576.0 / n, skin, undo ? "yes" : "no");
  std::fflush(stdout);
}

// Runs the configuration in a child process (for a clean peak-memory figure).
void runChild(long n, int threads, long steps, int repeats, double skin = 0.35,
              const Fluid& fluid = kGrootWarren, bool undo = true) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    runOne(n, threads, steps, repeats, skin, fluid, undo);
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3) {
    long n = std::atol(argv[1]);
    int threads = std::atoi(argv[2]);
    long steps = argc > 3 ? std::atol(argv[3]) : 1000;
    int repeats = argc > 4 ? std::atoi(argv[4]) : 3;
    double skin = argc > 5 ? std::atof(argv[5]) : 0.35;
    const std::string name = argc > 6 ? argv[6] : "gw";
    if (name != "gw" && name != "blood") {
      std::fprintf(stderr, "bench_dpd: unknown fluid '%s' (gw or blood)\n", name.c_str());
      return 2;
    }
    const std::string undo = argc > 7 ? argv[7] : "undo";
    if (undo != "undo" && undo != "no_undo") {
      std::fprintf(stderr, "bench_dpd: the 7th argument must be undo or no_undo, got '%s'\n",
                   undo.c_str());
      return 2;
    }
    runChild(n, threads, steps, repeats, skin, name == "gw" ? kGrootWarren : kBloodSolvent,
             undo == "undo");
    return 0;
  }
  for (long n : {32000L, 256000L})
    for (int threads : {1, 2}) runChild(n, threads, n > 100000 ? 200 : 1000, 3);
  runChild(1000000, 2, 50, 1);
  return 0;
}
