#include "core/walls/image_velocity.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/wall.hpp"

namespace hemo::walls {

ImageVelocities::ImageVelocities(const system::Simulation& sim, Setup setup) : setup_(setup) {
  cell_ = 2 * setup_.reach;
  length_ = sim.box().lengths();
  periodic_ = sim.box().periodicFlags();
  for (int a = 0; a < 3; ++a)
    cellsPerAxis_[a] = periodic_[a] ? std::max<int64_t>(1, int64_t(std::floor(length_[a] / cell_)))
                                    : int64_t(std::ceil(length_[a] / cell_)) + 2;
}

int ImageVelocities::band(double depth) const {
  return std::min(setup_.bands - 1, static_cast<int>(depth / setup_.reach * setup_.bands));
}

uint64_t ImageVelocities::cellKey(const Wall& wall, const double* x, double signedDistance,
                                  Point* normal) const {
  // the foot point on the surface: from x along the normal by the distance
  Point w = wall.wrapped(x);
  // (forward differences are enough: the foot need only fall in the right cell)
  const Point g = wall.shape().forwardGradient(w, signedDistance);
  if (normal) *normal = g;
  uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double foot = w[a] - signedDistance * g[a];
    int64_t c;
    if (periodic_[a]) {
      c = int64_t(std::floor(foot / length_[a] * double(cellsPerAxis_[a])));
      c %= cellsPerAxis_[a];
      if (c < 0) c += cellsPerAxis_[a];
    } else {
      c = std::clamp<int64_t>(int64_t(std::floor(foot / cell_)) + 1, 0, cellsPerAxis_[a] - 1);
    }
    key = key * uint64_t(cellsPerAxis_[a]) + uint64_t(c);
  }
  return key;
}

uint32_t ImageVelocities::entry(uint64_t key) {
  auto it = cellBase_.find(key);
  if (it != cellBase_.end()) return it->second;
  const uint32_t base = static_cast<uint32_t>(samples_.size());
  cellBase_.emplace(key, base);
  const size_t entries = samples_.size() + setup_.bands;
  mean_.resize(3 * entries, 0.0);
  samples_.resize(entries, 0);
  sum_.resize(3 * entries, 0.0);
  count_.resize(entries, 0);
  return base;
}

void ImageVelocities::rebuild(const system::Simulation& sim, const Wall& wall,
                              const std::vector<uint32_t>& frozen,
                              const std::vector<std::pair<uint32_t, double>>& fluid) {
  const system::Particles& p = sim.particles();
  // the wall's particles first: the cells they mirror are the ones worth sampling
  // (a resting wall's particles keep their entries: they are looked up by id; a moving wall's
  // particles move through the cells)
  const bool moving = setup_.velocity[0] != 0 || setup_.velocity[1] != 0 || setup_.velocity[2] != 0;
  // Over several ranks every rank keeps the same table (the same entries at the same places),
  // so that the step's sums can be added over the ranks entry by entry: the cells new to any
  // rank are made on all, in the order of their keys, after this loop.
  const bool cut = sim.domain() != nullptr;
  struct Deferred {
    size_t k;
    uint64_t key;
    int band;
  };
  std::vector<Deferred> deferred;
  std::vector<uint64_t> newKeys;
  frozenEntry_.assign(frozen.size(), -1);
  for (size_t k = 0; k < frozen.size(); ++k) {
    const size_t i = frozen[k];
    const uint32_t id = p.id[i];
    // the wall's particles were added together: their ids are contiguous from the first
    if (firstId_ > id) {
      if (!entryById_.empty())
        entryById_.insert(entryById_.begin(), size_t(firstId_ - id), kUnknown);
      firstId_ = id;
    }
    const size_t slot = size_t(id - firstId_);
    if (!moving && slot < entryById_.size() && entryById_[slot] != kUnknown) {
      frozenEntry_[k] = entryById_[slot];
      continue;
    }
    const double* x = &p.pos[3 * i];
    const double d = wall.distance(x);
    if (cut && d > 0 && d < setup_.reach) {
      const uint64_t key = cellKey(wall, x, d);
      auto it = cellBase_.find(key);
      if (it == cellBase_.end()) {
        deferred.push_back({k, key, band(d)});
        newKeys.push_back(key);
        continue;
      }
      frozenEntry_[k] = int64_t(it->second) + band(d);
    } else if (d > 0 && d < setup_.reach) {
      frozenEntry_[k] = int64_t(entry(cellKey(wall, x, d))) + band(d);
    }
    if (!moving) {
      if (slot >= entryById_.size()) entryById_.resize(slot + 1, kUnknown);
      entryById_[slot] = frozenEntry_[k];
    }
  }
  if (cut) {
    std::vector<uint64_t> keys = parallel::gatherAll(newKeys);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (uint64_t key : keys) entry(key);
    for (const Deferred& q : deferred) {
      frozenEntry_[q.k] = int64_t(cellBase_.at(q.key)) + q.band;
      if (moving) continue;
      const size_t slot = size_t(p.id[frozen[q.k]] - firstId_);
      if (slot >= entryById_.size()) entryById_.resize(slot + 1, kUnknown);
      entryById_[slot] = frozenEntry_[q.k];
    }
  }
  // the fluid near the surface: its cell (looked up on all threads; the table is only read)
  // and the tangent plane; until the next rebuild a particle moves less than the margin, so
  // its depth is taken from that plane, depth = -(d + g . (x - x_then)): exact for planes, off
  // by under margin^2 / (2 R) for a surface of radius of curvature R
  const size_t m = fluid.size();
  std::vector<int64_t> base(m, -1);
  nearPlane_.resize(4 * m);
#pragma omp parallel for schedule(static) num_threads(sim.threads())
  for (size_t k = 0; k < m; ++k) {
    const double* x = &p.pos[3 * size_t(fluid[k].first)];
    const double d = fluid[k].second;
    Point g;
    auto it = cellBase_.find(cellKey(wall, x, d, &g));
    if (it == cellBase_.end()) continue;  // no wall particle mirrors this place
    base[k] = it->second;
    double* plane = &nearPlane_[4 * k];
    plane[0] = g[0];
    plane[1] = g[1];
    plane[2] = g[2];
    plane[3] = d - (g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
  }
  near_.clear();
  nearBase_.clear();
  size_t kept = 0;
  for (size_t k = 0; k < m; ++k) {
    if (base[k] < 0) continue;
    near_.push_back(fluid[k].first);
    nearBase_.push_back(static_cast<uint32_t>(base[k]));
    for (int a = 0; a < 4; ++a) nearPlane_[4 * kept + a] = nearPlane_[4 * k + a];
    ++kept;
  }
  nearPlane_.resize(4 * kept);
}

void ImageVelocities::apply(system::Simulation& sim, const std::vector<uint32_t>& frozen) {
  system::Particles& p = sim.particles();
  applied_ = true;
  std::fill(sum_.begin(), sum_.end(), 0.0);
  std::fill(count_.begin(), count_.end(), 0u);
  for (size_t k = 0; k < near_.size(); ++k) {
    const size_t i = near_[k];
    const double* x = &p.pos[3 * i];
    const double* plane = &nearPlane_[4 * k];
    const double depth = -(plane[3] + plane[0] * x[0] + plane[1] * x[1] + plane[2] * x[2]);
    if (!(depth > 0 && depth < setup_.reach)) continue;
    const size_t e = nearBase_[k] + band(depth);
    for (int a = 0; a < 3; ++a) sum_[3 * e + a] += p.vel[3 * i + a];
    ++count_[e];
  }
  if (sim.domain()) {
    // over several ranks: each sampled its own fluid; the sums of all, entry by entry (the
    // tables are the same on every rank, see rebuild)
    const size_t entries = count_.size();
    reduced_.resize(4 * entries);
    std::copy(sum_.begin(), sum_.end(), reduced_.begin());
    for (size_t e = 0; e < entries; ++e) reduced_[3 * entries + e] = double(count_[e]);
    parallel::sum(reduced_.data(), static_cast<int>(reduced_.size()));
    std::copy(reduced_.begin(), reduced_.begin() + 3 * entries, sum_.begin());
    for (size_t e = 0; e < entries; ++e)
      count_[e] = static_cast<uint32_t>(reduced_[3 * entries + e]);
  }
  const double rate = 1.0 / double(std::max<long>(1, setup_.memory));
  for (size_t e = 0; e < count_.size(); ++e) {
    if (count_[e] == 0) continue;
    ++samples_[e];
    const double w = std::max(rate, 1.0 / double(samples_[e]));
    for (int a = 0; a < 3; ++a)
      mean_[3 * e + a] += w * (sum_[3 * e + a] / count_[e] - mean_[3 * e + a]);
  }
  const auto& u = setup_.velocity;
  for (size_t k = 0; k < frozen.size(); ++k) {
    const int64_t e = frozenEntry_[k];
    if (e < 0 || samples_[size_t(e)] == 0) continue;
    double* v = &p.vel[3 * size_t(frozen[k])];
    for (int a = 0; a < 3; ++a) v[a] = 2 * u[a] - mean_[3 * size_t(e) + a];
  }
}

void ImageVelocities::beginStep() {
  meanBeforeStep_.assign(mean_.begin(), mean_.end());
  samplesBeforeStep_.assign(samples_.begin(), samples_.end());
}

void ImageVelocities::undoStep() {
  std::fill(mean_.begin(), mean_.end(), 0.0);
  std::fill(samples_.begin(), samples_.end(), 0L);
  std::copy(meanBeforeStep_.begin(), meanBeforeStep_.end(), mean_.begin());
  std::copy(samplesBeforeStep_.begin(), samplesBeforeStep_.end(), samples_.begin());
  applied_ = false;  // the velocities are the ones from before the step
}

void ImageVelocities::restore(system::Simulation& sim, const std::vector<uint32_t>& frozen) {
  system::Particles& p = sim.particles();
  const auto& u = setup_.velocity;
  for (uint32_t i : frozen)
    for (int a = 0; a < 3; ++a) p.vel[3 * size_t(i) + a] = u[a];
  applied_ = false;
}

void ImageVelocities::recover(system::Simulation& sim, const std::vector<uint32_t>& frozen,
                              double dt, double* velocityHalf) {
  if (!applied_) return;
  // the last step stopped between apply and restore (an error in a force or a callback, caught
  // by the caller): this drift moved the wall particles with their image velocities; take that
  // back and put them at the wall velocity again
  system::Particles& p = sim.particles();
  const auto& u = setup_.velocity;
  for (uint32_t i : frozen)
    for (int a = 0; a < 3; ++a) {
      const size_t k = 3 * size_t(i) + a;
      p.pos[k] -= dt * (velocityHalf[k] - u[a]);
      velocityHalf[k] = u[a];
      p.vel[k] = u[a];
    }
  applied_ = false;
}

void ImageVelocities::save(std::vector<int64_t>& integers, std::vector<double>& reals) const {
  integers.push_back(static_cast<int64_t>(samples_.size()));
  integers.push_back(static_cast<int64_t>(cellBase_.size()));
  for (const auto& [key, base] : cellBase_) {
    integers.push_back(static_cast<int64_t>(key));
    integers.push_back(base);
  }
  integers.insert(integers.end(), samples_.begin(), samples_.end());
  reals.insert(reals.end(), mean_.begin(), mean_.end());
}

ImageVelocities::Table ImageVelocities::parse(const std::vector<int64_t>& integers, size_t& at,
                                              const std::vector<double>& reals,
                                              size_t& realAt) const {
  auto bad = [] { fail("restore: the checkpoint's image velocities of a wall are malformed"); };
  if (at > integers.size() || integers.size() - at < 2) bad();
  const int64_t entries = integers[at], cells = integers[at + 1];
  // sizes checked by division first, so that no product can overflow
  const size_t left = integers.size() - at - 2;
  if (entries < 0 || cells < 0 || size_t(cells) > left / 2 ||
      entries != cells * int64_t(setup_.bands) || left != 2 * size_t(cells) + size_t(entries) ||
      realAt > reals.size() || (reals.size() - realAt) / 3 < size_t(entries))
    bad();
  at += 2;
  Table t;
  // the cells' first entries are 0, bands, 2 bands, ... each once
  std::vector<bool> taken(size_t(cells), false);
  for (int64_t c = 0; c < cells; ++c, at += 2) {
    const int64_t base = integers[at + 1];
    if (base < 0 || base % setup_.bands != 0 || base / setup_.bands >= cells ||
        taken[size_t(base / setup_.bands)])
      bad();
    taken[size_t(base / setup_.bands)] = true;
    if (!t.cellBase.emplace(static_cast<uint64_t>(integers[at]), static_cast<uint32_t>(base))
             .second)
      bad();
  }
  t.samples.assign(integers.begin() + at, integers.begin() + at + entries);
  at += size_t(entries);
  for (long s : t.samples)
    if (s < 0) bad();
  t.mean.assign(reals.begin() + realAt, reals.begin() + realAt + 3 * entries);
  realAt += 3 * size_t(entries);
  return t;
}

void ImageVelocities::take(Table t) {
  cellBase_.swap(t.cellBase);
  samples_.swap(t.samples);
  mean_.swap(t.mean);
  sum_.assign(mean_.size(), 0.0);
  count_.assign(samples_.size(), 0);
  // the cache of entries by id belongs to the table just replaced
  entryById_.clear();
}

bool ImageVelocities::meanAt(const Wall& wall, const double* x, double depth,
                             std::array<double, 3>& out) const {
  if (!(depth > 0 && depth < setup_.reach)) return false;
  auto it = cellBase_.find(cellKey(wall, x, wall.distance(x)));
  if (it == cellBase_.end()) return false;
  const size_t e = it->second + band(depth);
  if (samples_[e] == 0) return false;
  for (int a = 0; a < 3; ++a) out[a] = mean_[3 * e + a];
  return true;
}

}  // namespace hemo::walls
