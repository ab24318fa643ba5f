#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::system {

// ---------------------------------------------------------------- state

size_t Simulation::count(int s) const {
  checkSpecies(s, "count");
  if (!domain_) {
    if (s < 0) return particles_.size();
    return static_cast<size_t>(std::count(particles_.species.begin(), particles_.species.end(), s));
  }
  long long n = 0;
  for (size_t i = 0; i < particles_.size(); ++i)
    n += !isGhost(i) && (s < 0 || particles_.species[i] == s);
  parallel::sum(&n, 1);
  return static_cast<size_t>(n);
}

Particles Simulation::gatheredOnRoot() const {
  if (!domain_) return particles_;
  Particles all = ownedParticles();
  all.velHalf.clear();
  all.forEachField([&](const FieldInfo& f, auto& array) {
    if (!f.optional) array = parallel::gatherToRoot(array);
  });
  if (parallel::rank() != 0) all.resize(0);
  all.reindex();
  return all;
}

Particles Simulation::ownedParticles() const {
  if (!domain_) return particles_;
  Particles out = particles_;
  std::vector<bool> keep(out.size());
  for (size_t i = 0; i < out.size(); ++i) keep[i] = !isGhost(i);
  out.compact(keep);
  out.ghost.clear();
  out.outside.clear();
  out.reindex();
  return out;
}

size_t Simulation::ownedCount() const {
  if (particles_.ghost.empty()) return particles_.size();
  return static_cast<size_t>(std::count(particles_.ghost.begin(), particles_.ghost.end(), 0));
}

std::vector<uint32_t> Simulation::indicesById(int s) const {
  checkSpecies(s, "positions");
  std::vector<uint32_t> out;
  for (uint32_t k : particles_.indexOfId)
    if (k != UINT32_MAX && !isGhost(k) && (s < 0 || particles_.species[k] == s)) out.push_back(k);
  return out;
}

namespace {
// Over several ranks: every rank's values (`width` per particle) in the order of the particles'
// ids, on every rank.
std::vector<double> inIdOrder(const std::vector<uint32_t>& ids, const std::vector<double>& values,
                              int width) {
  const std::vector<uint32_t> allIds = parallel::gatherAll(ids);
  const std::vector<double> all = parallel::gatherAll(values);
  std::vector<uint32_t> order(allIds.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<uint32_t>(k);
  std::sort(order.begin(), order.end(),
            [&](uint32_t a, uint32_t b) { return allIds[a] < allIds[b]; });
  std::vector<double> out(all.size());
  for (size_t k = 0; k < order.size(); ++k)
    for (int c = 0; c < width; ++c) out[width * k + c] = all[width * size_t(order[k]) + c];
  return out;
}
}  // namespace

std::vector<double> Simulation::positions(int s, bool unwrapped) const {
  std::vector<uint32_t> idx = indicesById(s);
  std::vector<double> out(3 * idx.size());
  for (size_t i = 0; i < idx.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      double x = particles_.pos[3 * size_t(idx[i]) + a];
      int image = particles_.image[3 * size_t(idx[i]) + a];
      if (unwrapped) {
        x += image * box_.length(a);
      } else {
        box_.wrap(a, x, image);
      }
      out[3 * i + a] = x;
    }
  if (domain_) return inIdOrder(localIds(s), out, 3);
  return out;
}

std::vector<double> Simulation::velocities(int s) const {
  std::vector<uint32_t> idx = indicesById(s);
  std::vector<double> out(3 * idx.size());
  for (size_t i = 0; i < idx.size(); ++i)
    for (int a = 0; a < 3; ++a) out[3 * i + a] = particles_.vel[3 * size_t(idx[i]) + a];
  if (domain_) return inIdOrder(localIds(s), out, 3);
  return out;
}

std::vector<uint32_t> Simulation::localIds(int s) const {
  std::vector<uint32_t> idx = indicesById(s), out(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) out[i] = particles_.id[idx[i]];
  return out;
}

std::vector<uint32_t> Simulation::ids(int s) const {
  std::vector<uint32_t> out = localIds(s);
  if (!domain_) return out;
  out = parallel::gatherAll(out);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint32_t> Simulation::globalRanks(int s, std::vector<uint32_t>& idx) const {
  // the place of each of this rank's particles (idx, by id) among every rank's, by id
  idx = indicesById(s);
  std::vector<uint32_t> place(idx.size());
  if (!domain_) {
    for (size_t i = 0; i < idx.size(); ++i) place[i] = static_cast<uint32_t>(i);
    return place;
  }
  const std::vector<uint32_t> all = ids(s);
  for (size_t i = 0; i < idx.size(); ++i)
    place[i] = static_cast<uint32_t>(
        std::lower_bound(all.begin(), all.end(), particles_.id[idx[i]]) - all.begin());
  return place;
}

void Simulation::setPositions(int s, const std::vector<double>& xyz) {
  std::vector<uint32_t> idx;
  const std::vector<uint32_t> place = globalRanks(s, idx);
  const size_t total = domain_ ? count(s) : idx.size();
  if (xyz.size() != 3 * total)
    fail("set_positions: expected ", total, " positions, got ", xyz.size() / 3);
  // every value checked before any is taken: a refused call changes nothing
  for (size_t i = 0; i < total; ++i)
    for (int a = 0; a < 3; ++a)
      checkCoordinate("set_positions", "position", i + 1, a, xyz[3 * i + a]);
  for (size_t i = 0; i < idx.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      particles_.pos[3 * size_t(idx[i]) + a] = xyz[3 * size_t(place[i]) + a];
      particles_.image[3 * size_t(idx[i]) + a] = 0;
      box_.wrap(a, particles_.pos[3 * size_t(idx[i]) + a],
                particles_.image[3 * size_t(idx[i]) + a]);
    }
  invalidate();
}

void Simulation::setVelocities(int s, const std::vector<double>& xyz) {
  std::vector<uint32_t> idx;
  const std::vector<uint32_t> place = globalRanks(s, idx);
  const size_t total = domain_ ? count(s) : idx.size();
  if (xyz.size() != 3 * total)
    fail("set_velocities: expected ", total, " velocities, got ", xyz.size() / 3);
  for (size_t i = 0; i < total; ++i)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(xyz[3 * i + a]))
        fail("set_velocities: velocity ", i + 1, " is not finite (", "xyz"[a], " = ",
             xyz[3 * i + a], ")");
  for (size_t i = 0; i < idx.size(); ++i)
    for (int a = 0; a < 3; ++a)
      particles_.vel[3 * size_t(idx[i]) + a] = xyz[3 * size_t(place[i]) + a];
  invalidate();
}

// ---------------------------------------------------------------- observables

double Simulation::kineticEnergy(int s) const {
  checkSpecies(s, "kinetic_energy");
  double e = 0;
  for (size_t i = 0; i < particles_.size(); ++i) {
    if (s >= 0 ? particles_.species[i] != s : !species_[particles_.species[i]].counted) continue;
    if (isGhost(i)) continue;
    const double* v = &particles_.vel[3 * i];
    e += 0.5 * species_[particles_.species[i]].mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  if (domain_) parallel::sum(&e, 1);
  return e;
}

double Simulation::temperature(int s) const {
  size_t n = count(s);
  if (s < 0)
    for (size_t k = 0; k < species_.size(); ++k)
      if (!species_[k].counted) n -= count(static_cast<int>(k));
  if (n == 0) return 0;
  bool allPeriodic =
      box_.periodic(0) && box_.periodic(1) && box_.periodic(2) && !anyNotIntegrated();
  double dof = (s < 0 && allPeriodic && n > 1) ? 3.0 * n - 3 : 3.0 * n;
  return 2 * kineticEnergy(s) / dof;
}

double Simulation::pressure() const {
  return (2 * kineticEnergy() + virial_) / (3 * box_.volume());
}

std::array<double, 3> Simulation::momentum(int s) const {
  checkSpecies(s, "momentum");
  std::array<double, 3> p{0, 0, 0};
  for (size_t i = 0; i < particles_.size(); ++i) {
    if (s >= 0 ? particles_.species[i] != s : !species_[particles_.species[i]].counted) continue;
    if (isGhost(i)) continue;
    double m = species_[particles_.species[i]].mass;
    for (int a = 0; a < 3; ++a) p[a] += m * particles_.vel[3 * i + a];
  }
  if (domain_) parallel::sum(p.data(), 3);
  return p;
}

}  // namespace hemo::system
