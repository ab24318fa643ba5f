#include <algorithm>
#include <cmath>
#include <random>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/system/simulation.hpp"

namespace hemo::system {

// Random positions outside every boundary's excluded region, Maxwell velocities.
bool Simulation::excludedFor(int s, const double* point) const {
  for (const auto& b : boundaries_)
    if (b->excludes(s, point)) return true;
  return false;
}

long long Simulation::freePoints(int s, long long m) const {
  // the free fraction of the box from a Halton sequence (bases 2, 3, 5: an error near 1/M rather
  // than the 1/sqrt(M) of random points)
  auto radical = [](long long k, int base) {
    double r = 0, f = 1.0 / base;
    for (; k > 0; k /= base, f /= base) r += f * double(k % base);
    return r;
  };
  long long free = 0;
#pragma omp parallel for schedule(static) reduction(+ : free) num_threads(threads_)
  for (long long k = 1; k <= m; ++k) {
    const double point[3] = {radical(k, 2) * box_.length(0), radical(k, 3) * box_.length(1),
                             radical(k, 5) * box_.length(2)};
    if (!excludedFor(s, point)) ++free;
  }
  return free;
}

void Simulation::fill(int s, Params p) {
  if (p.context().empty()) p.setContext("fill");
  checkSpecies(s, "fill");
  if (s < 0) fail("fill: a species is required");
  // read every key first, so that a misspelt one is the error reported
  bool hasDensity = p.has("density"), hasCount = p.has("count");
  double density = p.number("density", 0.0);
  long long n = p.integer("count", 0);
  double kBT = p.has("kBT") ? p.number("kBT") : -1;
  p.accept("kBT");
  p.checkAllUsed();
  if (hasDensity == hasCount) fail("fill: give exactly one of 'density' or 'count'");
  if (hasDensity) {
    if (!(density >= 0) || !std::isfinite(density))
      fail("fill: density must be >= 0, got ", density);
    n = std::llround(density * box_.volume());
  }
  if (n < 0) fail("fill: count must not be negative, got ", n);
  if (!p.has("kBT")) fail("fill: missing required key 'kBT'");
  if (!(kBT >= 0) || !std::isfinite(kBT)) fail("fill: kBT must be >= 0, got ", kBT);
  if (n + double(particles_.size()) > 2.0e9)
    fail("fill: too many particles (", n, "), at most 2e9");

  std::mt19937_64 gen(mix64(seed_ ^ mix64(0x5eedULL + uint64_t(++fills_))));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, std::sqrt(kBT / species_[s].mass));
  // candidates are drawn over the whole box and those inside a boundary dropped, so that a
  // density is the density of the free volume; a count is met by drawing on
  std::vector<double> x, v;
  x.reserve(3 * n);
  v.reserve(3 * n);
  double mean[3] = {0, 0, 0};
  auto excluded = [&](const double* point) { return excludedFor(s, point); };
  if (hasDensity && !boundaries_.empty() && n > 0) {
    // the density is that of the free volume, then exactly density x free volume particles,
    // drawn below as for a count
    const long long m = std::max<long long>(20000, 4 * n);
    const long long free = freePoints(s, m);
    if (free == 0) fail("fill: the boundaries leave no free volume in the box");
    n = std::llround(density * box_.volume() * double(free) / double(m));
    hasCount = true;
  }
  const long long draws = hasCount ? -1 : n;
  long long kept = 0, drawn = 0;
  while (draws >= 0 ? drawn < draws : kept < n) {
    double point[3];
    for (int a = 0; a < 3; ++a) point[a] = uniform(gen) * box_.length(a);
    ++drawn;
    if (!boundaries_.empty() && excluded(point)) {
      if (draws < 0 && drawn > 1000 * (n + 1000))
        fail("fill: the boundaries leave (almost) no free volume for ", n, " particles");
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      x.push_back(point[a]);
      v.push_back(normal(gen));
      mean[a] += v.back();
    }
    ++kept;
  }
  n = kept;
  if (n > 1)
    for (long long i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) v[3 * i + a] -= mean[a] / n;
  addParticles(s, x, v);
}

}  // namespace hemo::system
