#include "core/analysis/flow_profile.hpp"

#include <cmath>

#include "core/base/error.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::analysis {

FlowProfile::FlowProfile(const system::Simulation& sim, Setup s)
    : setup_(s), decomposed_(sim.domain() != nullptr) {
  const system::Box& box = sim.box();
  if (s.species < 0 || s.species >= sim.speciesCount())
    fail("profile: no species with index ", s.species);
  if (s.axis < 0 || s.axis > 2) fail("profile: axis must be x, y or z");
  if (s.bins < 1 || s.bins > 100000)
    fail("profile: bins must be between 1 and 100000, got ", s.bins);
  for (int a = 0; a < 3; ++a) length_[a] = box.length(a);
  if (s.upper == 0 && s.lower == 0) {
    if (s.radial) {
      const int b = (s.axis + 1) % 3, c = (s.axis + 2) % 3;
      setup_.upper = 0.5 * std::min(box.length(b), box.length(c));
    } else {
      setup_.upper = box.length(s.axis);
    }
  }
  if (!(setup_.upper > setup_.lower) || !std::isfinite(setup_.upper) ||
      !std::isfinite(setup_.lower))
    fail("profile: the range must have upper > lower, got ", setup_.lower, " to ", setup_.upper);
  if (s.radial && setup_.lower < 0) fail("profile: a radial range starts at r >= 0");
  const double width = (setup_.upper - setup_.lower) / setup_.bins;
  binVolume_.resize(setup_.bins);
  for (int k = 0; k < setup_.bins; ++k) {
    if (s.radial) {
      const double r0 = setup_.lower + k * width, r1 = r0 + width;
      binVolume_[k] = M_PI * (r1 * r1 - r0 * r0) * box.length(s.axis);
    } else {
      binVolume_[k] = width * box.volume() / box.length(s.axis);
    }
  }
  reset();
}

void FlowProfile::reset() {
  count_.assign(setup_.bins, 0);
  for (auto& v : velocitySum_) v.assign(setup_.bins, 0);
  samples_ = 0;
}

void FlowProfile::sample(const system::Simulation& sim) {
  const system::Particles& p = sim.particles();
  const uint8_t* ghost = p.ghost.empty() ? nullptr : p.ghost.data();  // (their owners count them)
  const int b = (setup_.axis + 1) % 3, c = (setup_.axis + 2) % 3;
  const double inverseWidth = setup_.bins / (setup_.upper - setup_.lower);
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.species[i] != setup_.species || (ghost && ghost[i])) continue;
    double coordinate;
    auto wrapped = [&](int a) {
      double x = p.pos[3 * i + a];
      if (sim.box().periodic(a)) x -= length_[a] * std::floor(x / length_[a]);
      return x;
    };
    if (setup_.radial) {
      double db = wrapped(b) - setup_.center[b], dc = wrapped(c) - setup_.center[c];
      if (sim.box().periodic(b)) db -= length_[b] * std::rint(db / length_[b]);
      if (sim.box().periodic(c)) dc -= length_[c] * std::rint(dc / length_[c]);
      coordinate = std::sqrt(db * db + dc * dc);
    } else {
      coordinate = wrapped(setup_.axis);
    }
    const double s = (coordinate - setup_.lower) * inverseWidth;
    if (!(s >= 0) || s >= setup_.bins) continue;
    const int k = static_cast<int>(s);
    count_[k] += 1;
    for (int a = 0; a < 3; ++a) velocitySum_[a][k] += p.vel[3 * i + a];
  }
  ++samples_;
}

FlowProfile::Result FlowProfile::result() const {
  Result r;
  const double width = (setup_.upper - setup_.lower) / setup_.bins;
  r.samples = samples_;
  // over several ranks each holds the sums of its own particles: the profile is their total
  // (collective: every rank asks for it)
  std::vector<double> count = count_;
  std::array<std::vector<double>, 3> velocitySum = velocitySum_;
  if (decomposed_) {
    parallel::sum(count.data(), static_cast<int>(count.size()));
    for (auto& v : velocitySum) parallel::sum(v.data(), static_cast<int>(v.size()));
  }
  for (int k = 0; k < setup_.bins; ++k) {
    r.position.push_back(setup_.lower + (k + 0.5) * width);
    const double n = count[k];
    r.count.push_back(samples_ ? n / samples_ : 0);
    r.density.push_back(samples_ ? n / (samples_ * binVolume_[k]) : 0);
    for (int a = 0; a < 3; ++a) r.velocity[a].push_back(n > 0 ? velocitySum[a][k] / n : 0);
  }
  return r;
}

FlowProfile::Sums FlowProfile::sums() const {
  if (decomposed_)
    fail("profile: its sums over several MPI ranks are each rank's own particles' only");
  return Sums{samples_, count_, velocitySum_};
}

void FlowProfile::setSums(const Sums& sums) {
  if (decomposed_)
    fail("profile: its sums over several MPI ranks are each rank's own particles' only");
  const size_t bins = static_cast<size_t>(setup_.bins);
  auto checkBins = [&](const std::vector<double>& v, const char* name) {
    if (v.size() != bins) fail("profile: ", name, " has ", v.size(), " bins, the profile ", bins);
  };
  checkBins(sums.count, "count");
  const char* names[3] = {"velocity_sum_x", "velocity_sum_y", "velocity_sum_z"};
  for (int a = 0; a < 3; ++a) checkBins(sums.velocitySum[a], names[a]);
  if (sums.samples < 0) fail("profile: samples must not be negative, got ", sums.samples);
  for (size_t k = 0; k < bins; ++k) {
    if (!(sums.count[k] >= 0) || !std::isfinite(sums.count[k]))
      fail("profile: count[", k + 1, "] must be a finite number >= 0, got ", sums.count[k]);
    if (sums.samples == 0 && sums.count[k] != 0)
      fail("profile: count[", k + 1, "] is ", sums.count[k], " with no samples");
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(sums.velocitySum[a][k]))
        fail("profile: ", names[a], "[", k + 1, "] must be finite, got ", sums.velocitySum[a][k]);
    }
  }
  samples_ = sums.samples;
  count_ = sums.count;
  velocitySum_ = sums.velocitySum;
}

}  // namespace hemo::analysis
