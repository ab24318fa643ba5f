#include "core/walls/wall.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <regex>

#include "core/base/error.hpp"
#include "core/base/parallel_failure.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/wall_setup.hpp"

namespace hemo::walls {

double Wall::distance(const double* x) const {
  Point p;
  wrap(x, p);
  return setup_.shape->distance(p);
}

void Wall::wrap(const double* x, Point& out) const {
  for (int a = 0; a < 3; ++a) {
    double c = x[a];
    if (periodic_[a]) c -= boxLength_[a] * std::floor(c / boxLength_[a]);
    out[a] = c;
  }
}

std::shared_ptr<Wall> Wall::add(system::Simulation& sim, WallSetup setup) {
  using namespace detail;
  const CheckedSetup checked = checkSetup(sim, setup);
  const double reach = checked.reach;
  const double layerVolume = scanBox(sim.box(), setup, checked.self.rc);
  std::shared_ptr<Wall> wall(new Wall(setup));
  wall->boxLength_ = sim.box().lengths();
  wall->periodic_ = sim.box().periodicFlags();
  const int ws = addWallSpecies(sim, setup, checked.fluid.mass, wall->speciesName_);
  wall->species_ = ws;
  const std::vector<double> positions = sampleLayer(sim, setup, checked.self, checked.fluid.mass, ws, layerVolume);
  std::vector<double> velocities;
  for (size_t q = 0; q < positions.size() / 3; ++q)
    velocities.insert(velocities.end(), setup.velocity.begin(), setup.velocity.end());

  // fluid already inside the wall goes; then the layer is added
  wall->bounced_.assign(256, 0);
  if (setup.bounce.empty()) {
    for (int s = 0; s < sim.speciesCount(); ++s) wall->bounced_[s] = sim.species(s).bounced;
  } else {
    for (int s : setup.bounce) wall->bounced_[s] = 1;  // checked by checkSetup
  }
  system::Particles& particles = sim.particles();
  sim.removeParticles([&](size_t i) {
    const int s = particles.species[i];
    return !sim.species(s).frozen && wall->distance(&particles.pos[3 * i]) > 0;
  });
  sim.addParticles(ws, positions, velocities);
  wall->frozenCount_ = positions.size() / 3;
  wall->margin_ = 0.5 * sim.skin() + sim.maxDisplacement() + 1e-9;
  if (setup.imageVelocities) {
    ImageVelocities::Setup is;
    is.fluid = setup.fluid;
    is.reach = reach;
    is.memory = setup.imageMemory;
    is.velocity = setup.velocity;
    wall->images_ = std::make_unique<ImageVelocities>(sim, is);
  }
  wall->reach_ = reach;
  sim.addBoundary(wall);
  return wall;
}

std::string Wall::name() const { return "wall " + speciesName_; }

std::vector<system::Component::Slot> Wall::slots() const {
  // (a run's first force evaluation, when the forces were invalid, comes before any stage: that
  // one sees the layer at the wall velocity)
  std::vector<Slot> s{{system::Stage::AfterForces, system::order::kWalls}};
  if (images_) s.push_back({system::Stage::BeforeForces, system::order::kWalls});
  return s;
}

void Wall::act(system::Stage stage, system::Simulation& sim) {
  if (stage == system::Stage::BeforeForces) {
    images_->apply(sim, frozen_);
  } else if (stage == system::Stage::AfterForces) {
    accumulate(sim);
    if (images_) images_->restore(sim, frozen_);
  }
}

void Wall::beginStep() {
  beforeStep_ = {forceSum_, impulse_, samples_, bounces_};
  if (images_) images_->beginStep();
}

void Wall::undoStep(system::Simulation&, bool) {
  forceSum_ = beforeStep_.force;
  impulse_ = beforeStep_.impulse;
  samples_ = beforeStep_.samples;
  bounces_ = beforeStep_.bounces;
  if (images_) images_->undoStep();
}

bool Wall::excludes(int species, const double* x) const {
  if (species >= 0 && species < 256 && !bounced_[species]) return false;
  return distance(x) > 0;
}

void Wall::afterRebuild(system::Simulation& sim) {
  const system::Particles& p = sim.particles();
  const size_t n = p.size();
  // species added after the wall are bounced too, unless the wall was told which to bounce
  if (setup_.bounce.empty())
    for (int s = 0; s < sim.speciesCount(); ++s) bounced_[s] = sim.species(s).bounced;
  candidates_.clear();
  frozen_.clear();
  const int threads = sim.threads();
  // one distance per particle: bounce-back candidates, and the fluid that the image
  // velocities sample (within the reach of the layer plus the margin)
  const int imaged = images_ ? setup_.fluid : -1;
  const double imageReach = reach_ + margin_;
  // over several ranks, a ghost is bounced and sampled by the rank that owns it
  const uint8_t* ghost = p.ghost.empty() ? nullptr : p.ghost.data();
  std::vector<std::vector<uint32_t>> near(threads);
  std::vector<std::vector<std::pair<uint32_t, double>>> sampled(threads);
  ParallelFailure failure;  // (the lists grow)
#pragma omp parallel num_threads(threads)
  {
    auto& mine = near[omp_get_thread_num()];
    auto& fluid = sampled[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (size_t i = 0; i < n; ++i) {
      const int s = p.species[i];
      if ((!bounced_[s] && s != imaged) || (ghost && ghost[i])) continue;
      const double d = distance(&p.pos[3 * i]);
      failure.run([&] {
        if (bounced_[s] && d > -margin_) mine.push_back(static_cast<uint32_t>(i));
        if (s == imaged && d > -imageReach && d <= 0)
          fluid.emplace_back(static_cast<uint32_t>(i), d);
      });
    }
  }
  failure.rethrow();
  for (auto& part : near) candidates_.insert(candidates_.end(), part.begin(), part.end());
  // (the ghosts among them too: they take image velocities for the pairs listed here)
  for (size_t i = 0; i < n; ++i)
    if (p.species[i] == species_) frozen_.push_back(static_cast<uint32_t>(i));
  if (images_) {
    std::vector<std::pair<uint32_t, double>> fluid;
    for (auto& part : sampled) fluid.insert(fluid.end(), part.begin(), part.end());
    images_->rebuild(sim, *this, frozen_, fluid);
  }
}

void Wall::afterDrift(system::Simulation& sim, Drift& drift) {
  if (images_) images_->recover(sim, frozen_, drift.dt, drift.velocityHalf);
  system::Particles& p = sim.particles();
  const Shape& shape = *setup_.shape;
  const auto& u = setup_.velocity;
  const double dt = drift.dt;
  double* vh = drift.velocityHalf;
  double* vp = drift.velocityPredicted;
  double ix = 0, iy = 0, iz = 0;
  long long count = 0;
  std::vector<uint32_t> moved;
  moved.reserve(candidates_.size());  // so that the parallel loop's push_back never allocates
  const int threads = candidates_.size() > 4096 ? sim.threads() : 1;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : ix, iy, iz, count)
  for (size_t k = 0; k < candidates_.size(); ++k) {
    const size_t i = candidates_[k];
    double* x = &p.pos[3 * i];
    Point w;
    wrap(x, w);
    const double dNew = shape.distance(w);
    if (!(dNew > 0)) continue;
    // the wrapped frame: w = x + shift
    const double shift[3] = {w[0] - x[0], w[1] - x[1], w[2] - x[2]};
    double* v = &vh[3 * i];
    // the path of this step, from where the particle was (in the same frame) to where it is
    const double* b = &drift.positionBefore[3 * i];
    Point start{b[0] + shift[0], b[1] + shift[1], b[2] + shift[2]};
    const double path[3] = {w[0] - start[0], w[1] - start[1], w[2] - start[2]};
    Point end = w;
    double vNew[3];
    for (int a = 0; a < 3; ++a)
      vNew[a] = 2 * u[a] - v[a];  // no slip: reversed relative to the wall
    if (shape.distance(start) > 0) {
      // already inside at the start of the step (placed there, or a corner of two walls):
      // straight out along the normal
      Point g = shape.gradient(w);
      for (int a = 0; a < 3; ++a) end[a] = w[a] - (dNew + 1e-9) * g[a];
      if (shape.distance(end) > 0) end = start;
    } else {
      // where the path crossed the surface (bisection on the fraction of the step)
      double lo = 0, hi = 1;
      for (int it = 0; it < 30; ++it) {
        const double mid = 0.5 * (lo + hi);
        const Point q{start[0] + mid * path[0], start[1] + mid * path[1], start[2] + mid * path[2]};
        (shape.distance(q) > 0 ? hi : lo) = mid;
      }
      const Point hit{start[0] + lo * path[0], start[1] + lo * path[1], start[2] + lo * path[2]};
      for (int a = 0; a < 3; ++a) end[a] = hit[a] + (1 - lo) * dt * vNew[a];
      if (shape.distance(end) > 0) end = hit;  // a corner: stay at the surface
    }
    const double m = sim.species(p.species[i]).mass;
    ix += m * (v[0] - vNew[0]);
    iy += m * (v[1] - vNew[1]);
    iz += m * (v[2] - vNew[2]);
    for (int a = 0; a < 3; ++a) {
      x[a] = end[a] - shift[a];
      v[a] = vNew[a];
      if (vp) vp[3 * i + a] = 2 * u[a] - vp[3 * i + a];
    }
    ++count;
#pragma omp critical(wall_moved)
    moved.push_back(static_cast<uint32_t>(i));
  }
  std::sort(moved.begin(), moved.end());
  drift.moved.insert(drift.moved.end(), moved.begin(), moved.end());
  // over several ranks, this rank's share waits for the sum over ranks after the forces
  auto& into = sim.domain() ? pendingImpulse_ : impulse_;
  into[0] += ix / dt;
  into[1] += iy / dt;
  into[2] += iz / dt;
  (sim.domain() ? pendingBounces_ : bounces_) += count;
}

system::Boundary::SavedState Wall::checkpointState() const {
  SavedState s;
  s.integers = {1, samples_, static_cast<int64_t>(bounces_), images_ ? 1 : 0};
  s.reals = {forceSum_[0], forceSum_[1], forceSum_[2], impulse_[0], impulse_[1], impulse_[2]};
  if (images_) images_->save(s.integers, s.reals);
  return s;
}

std::string Wall::checkpointSignature() const {
  return message("wall of species ", species_, " (", frozenCount_, " particles, ",
                 setup_.shape->describe(), ", ", images_ ? "image velocities" : "a plain layer",
                 ")");
}

bool Wall::acceptsSignature(const std::string& stored) const {
  const std::regex count("\\(\\d+ particles, ");
  return std::regex_replace(stored, count, "(") ==
         std::regex_replace(checkpointSignature(), count, "(");
}

namespace {
void badWallState() {
  fail("restore: the checkpoint's state of a wall is malformed");
}
}  // namespace

ImageVelocities::Table Wall::parseCheckpointState(const SavedState& s) const {
  if (s.integers.size() < 4 || s.integers[0] != 1 || s.reals.size() < 6 || s.integers[1] < 0 ||
      s.integers[2] < 0)
    badWallState();
  if ((s.integers[3] != 0) != bool(images_))
    fail("restore: the checkpoint's wall ", images_ ? "has no" : "has", " image velocities, this ",
         "simulation's wall ", images_ ? "has" : "has not", " (image_velocities differs)");
  size_t at = 4, realAt = 6;  // after the counters and the force sums
  ImageVelocities::Table table;
  if (images_) table = images_->parse(s.integers, at, s.reals, realAt);
  if (at != s.integers.size() || realAt != s.reals.size()) badWallState();
  return table;
}

void Wall::checkCheckpointState(const SavedState& s) const {
  parseCheckpointState(s);
}

void Wall::restoreCheckpointState(system::Simulation& sim, const SavedState& s) {
  ImageVelocities::Table table = parseCheckpointState(s);
  if (images_) images_->take(std::move(table));
  samples_ = static_cast<long>(s.integers[1]);
  bounces_ = s.integers[2];
  for (int a = 0; a < 3; ++a) {
    forceSum_[a] = s.reals[a];
    impulse_[a] = s.reals[3 + a];
  }
  // the wall particles' entries in the restored table, and the fluid near the surface; the
  // wall's particles are the file's (a wall rebuilt for the restart may have had other ones)
  afterRebuild(sim);
  frozenCount_ = frozen_.size();
  if (sim.domain()) {  // the owned ones, over all ranks
    const std::vector<uint8_t>& ghost = sim.particles().ghost;
    long long owned = 0;
    for (uint32_t i : frozen_) owned += (!ghost.empty() && ghost[i]) ? 0 : 1;
    parallel::sum(&owned, 1);
    frozenCount_ = static_cast<size_t>(owned);
  }
}

void Wall::accumulate(const system::Simulation& sim) {
  const double* f = sim.particles().force.data();
  // (over several ranks the owned particles only: the ghosts' forces went to their owners)
  const std::vector<uint8_t>& ghost = sim.particles().ghost;
  double fx = 0, fy = 0, fz = 0;
  for (uint32_t i : frozen_) {
    if (!ghost.empty() && ghost[i]) continue;
    fx += f[3 * size_t(i)];
    fy += f[3 * size_t(i) + 1];
    fz += f[3 * size_t(i) + 2];
  }
  if (sim.domain()) {
    // this step's forces and bounces summed over the ranks, so that every rank holds the whole
    // wall's sums
    double step[7] = {fx,
                      fy,
                      fz,
                      pendingImpulse_[0],
                      pendingImpulse_[1],
                      pendingImpulse_[2],
                      double(pendingBounces_)};
    parallel::sum(step, 7);
    fx = step[0], fy = step[1], fz = step[2];
    for (int a = 0; a < 3; ++a) impulse_[a] += step[3 + a];
    bounces_ += static_cast<long long>(step[6]);
    pendingImpulse_ = {0, 0, 0};
    pendingBounces_ = 0;
  }
  forceSum_[0] += fx;
  forceSum_[1] += fy;
  forceSum_[2] += fz;
  ++samples_;
}

std::array<double, 3> Wall::meanForce() const {
  if (samples_ == 0) return {0, 0, 0};
  return {(forceSum_[0] + impulse_[0]) / samples_, (forceSum_[1] + impulse_[1]) / samples_,
          (forceSum_[2] + impulse_[2]) / samples_};
}

void Wall::resetForce() {
  forceSum_ = {0, 0, 0};
  impulse_ = {0, 0, 0};
  samples_ = 0;
  bounces_ = 0;
}

}  // namespace hemo::walls
