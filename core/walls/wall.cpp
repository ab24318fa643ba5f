#include "core/walls/wall.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <regex>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/system/simulation.hpp"

namespace hemo::walls {

namespace {
const char* kAxis = "xyz";

// Per-axis size of the periodic sample the frozen layer is cut from: a whole fraction of the
// box (so the tiles meet without a seam across periodic boundaries) of at least 10 cutoffs, or
// the whole axis. A larger sample gives a wall with a longer period of its texture.
std::array<double, 3> sampleSides(const system::Box& box, double rc, std::array<int, 3>& tiles) {
  std::array<double, 3> side{};
  for (int a = 0; a < 3; ++a) {
    tiles[a] = std::max(1, static_cast<int>(std::floor(box.length(a) / (10 * rc))));
    side[a] = box.length(a) / tiles[a];
    if (side[a] < 2 * rc) {  // a short bounded axis: one sample, larger than the box
      side[a] = 2 * rc;
      tiles[a] = 1;
    }
  }
  return side;
}

// Shape-specific checks that give the clearest message for the common mistakes.
void checkFits(const Shape& shape, const system::Box& box, double thickness) {
  if (auto* c = dynamic_cast<const Cylinder*>(&shape); c && c->fluidInside()) {
    for (int k = 1; k <= 2; ++k) {
      const int b = (c->axis() + k) % 3;
      const double need = 2 * (c->radius() + thickness);
      if (box.length(b) < need)
        fail("wall: the tube of radius ", c->radius(), " with a wall ", thickness,
             " thick needs the box to be at least ", need, " across along ", kAxis[b], ", it is ",
             box.length(b));
      const double lo = c->center()[b] - c->radius() - thickness,
                   hi = c->center()[b] + c->radius() + thickness;
      if (!box.periodic(b) && (lo < 0 || hi > box.length(b)))
        fail("wall: the tube with its wall reaches outside the box along ", kAxis[b], " (from ", lo,
             " to ", hi, "; the box is 0 to ", box.length(b), ")");
    }
  }
  if (auto* c = dynamic_cast<const Channel*>(&shape)) {
    const int a = c->axis();
    if (box.periodic(a) && c->upper() - c->lower() > box.length(a) - thickness)
      fail("wall: the channel from ", c->lower(), " to ", c->upper(), " along ", kAxis[a],
           " leaves less than the wall thickness ", thickness, " of wall in a periodic box ",
           box.length(a), " long");
  }
}

struct CheckedSetup {
  system::Species fluid;  // a copy: species are added later
  forces::DpdCoefficients self;
  double reach;
};

// The checks of a wall's set-up, before anything changes: returns the fluid's own DPD pair (the
// layer is a sample of that fluid) and the reach of its interactions; sets the gamma factor
// from the viscosity, the thickness from the reach.
CheckedSetup checkSetup(system::Simulation& sim, WallSetup& setup) {
  if (!setup.shape) fail("wall: a shape is required");
  if (setup.fluid < 0 || setup.fluid >= sim.speciesCount())
    fail("wall: 'fluid' must name a species");
  const system::Species fluid = sim.species(setup.fluid);
  if (fluid.frozen) fail("wall: the fluid '", fluid.name, "' is itself a wall species");
  if (!(setup.density > 0) || !std::isfinite(setup.density))
    fail("wall: density must be > 0 (the fluid's number density), got ", setup.density);
  if (setup.equilibrate < 0)
    fail("wall: equilibrate must not be negative, got ", setup.equilibrate);
  if (setup.imageMemory < 1)
    fail("wall: image_memory must be a positive number of steps, got ", setup.imageMemory);
  for (double u : setup.velocity)
    if (!std::isfinite(u)) fail("wall: velocity components must be finite");
  forces::DpdForce& dpd = sim.dpd();
  const forces::DpdCoefficients self = dpd.get(setup.fluid, setup.fluid);
  if (!self.active)
    fail("wall: the fluid '", fluid.name, "' has no dpd interaction with itself yet; add the ",
         "fluid's interactions before the wall (the wall copies them)");
  if (!(setup.gammaFactor > 0) || !std::isfinite(setup.gammaFactor))
    fail("wall: gamma_factor must be > 0, got ", setup.gammaFactor);
  if (setup.viscosity != 0) {
    if (setup.gammaFactor != 1)
      fail("wall: give gamma_factor or viscosity, not both (viscosity sets the gamma factor)");
    if (!(setup.viscosity > 0) || !std::isfinite(setup.viscosity))
      fail("wall: viscosity must be > 0 (the fluid's shear viscosity), got ", setup.viscosity);
    if (!(self.gamma > 0))
      fail("wall: viscosity needs a dissipative fluid, but '", fluid.name, "' has gamma = 0");
    // the images carry only dissipative stress: raise the wall-fluid gamma so that it matches
    // the fluid's whole viscosity (kinetic and conservative parts included)
    setup.gammaFactor = setup.viscosity / self.dissipativeViscosity(setup.density);
  }
  double reach = 0;
  for (int s = 0; s < sim.speciesCount(); ++s)
    for (const forces::PairForce* pair : sim.pairForces())
      reach = std::max(reach, pair->pairCutoff(setup.fluid, s));
  if (setup.thickness == 0) setup.thickness = reach;
  if (!(setup.thickness > 0) || !std::isfinite(setup.thickness))
    fail("wall: thickness must be > 0, got ", setup.thickness);
  if (setup.thickness < self.rc * (1 - 1e-12))
    fail("wall: thickness ", setup.thickness, " is less than the fluid's cutoff ", self.rc,
         ": the fluid near the wall would miss part of the layer");
  const system::Box& box = sim.box();
  for (int a = 0; a < 3; ++a)
    if (setup.velocity[a] != 0 && !box.periodic(a))
      fail("wall: a wall may move only along periodic axes (velocity along ", kAxis[a], ")");
  checkFits(*setup.shape, box, setup.thickness);
  for (int s : setup.bounce)
    if (s < 0 || s >= sim.speciesCount() || sim.species(s).frozen)
      fail("wall: bounce lists an unknown or frozen species");

  return {fluid, self, reach};
}

// A scan of the box: is there fluid, is there wall, does a moving wall move along itself;
// returns the volume the layer takes.
double scanBox(const system::Box& box, const WallSetup& setup, double rc) {
  const Shape& shape = *setup.shape;
  // a scan of the box: is there fluid, is there wall, does a moving wall move along itself, and
  // what volume does the layer take?
  double layerVolume = 0;
  {
    const double spacing = std::max(0.25 * rc, std::cbrt(box.volume() / 2.0e6));
    std::array<int, 3> n{};
    for (int a = 0; a < 3; ++a)
      n[a] = std::max(2, static_cast<int>(std::ceil(box.length(a) / spacing)));
    const double speed =
        std::sqrt(setup.velocity[0] * setup.velocity[0] + setup.velocity[1] * setup.velocity[1] +
                  setup.velocity[2] * setup.velocity[2]);
    long long fluidPoints = 0, wallPoints = 0, layerPoints = 0;
    double worstDrift = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const Point p{(i + 0.5) * box.length(0) / n[0], (j + 0.5) * box.length(1) / n[1],
                        (k + 0.5) * box.length(2) / n[2]};
          const double d = shape.distance(p);
          (d < 0 ? fluidPoints : wallPoints) += 1;
          layerPoints += d > 0 && d <= setup.thickness;
          if (speed > 0 && std::fabs(d) < 2 * setup.thickness) {
            Point q = p;
            for (int a = 0; a < 3; ++a) q[a] += setup.velocity[a] / speed;
            worstDrift = std::max(worstDrift, std::fabs(shape.distance(q) - d));
          }
        }
    layerVolume = box.volume() * double(layerPoints) / (double(n[0]) * n[1] * n[2]);
    if (fluidPoints == 0) fail("wall: the ", shape.describe(), " leaves no fluid in the box");
    if (wallPoints == 0) fail("wall: the ", shape.describe(), " does not reach into the box");
    if (worstDrift > 1e-6)
      fail("wall: the ", shape.describe(), " would change shape moving with velocity (",
           setup.velocity[0], ", ", setup.velocity[1], ", ", setup.velocity[2],
           "): a wall may move only along its own surface");
  }

  return layerVolume;
}

// The wall's frozen species, with the fluid's pair forces (frozen pairs are never listed);
// `name` receives its name.
int addWallSpecies(system::Simulation& sim, const WallSetup& setup, double mass, std::string& name) {
  name = setup.species;
  if (name.empty()) {
    name = "wall";
    for (int k = 2; sim.findSpecies(name) >= 0; ++k) name = "wall" + std::to_string(k);
  }
  if (sim.findSpecies(name) >= 0) fail("wall: a species named '", name, "' exists already");
  const int ws = sim.addSpecies(name, mass);
  sim.freezeSpecies(ws);
  for (int s = 0; s < sim.speciesCount(); ++s) {
    if (s == ws || sim.species(s).frozen) continue;
    for (forces::PairForce* pair : sim.pairForces())
      pair->copyPair(setup.fluid, s, ws, s, setup.gammaFactor);
  }

  return ws;
}

// An equilibrated periodic sample of the fluid, tiled over the box, kept in the layer: the
// positions of the wall particles.
std::vector<double> sampleLayer(const system::Simulation& sim, const WallSetup& setup,
                                const forces::DpdCoefficients& self, double mass, int ws,
                                double layerVolume) {
  const system::Box& box = sim.box();
  const Shape& shape = *setup.shape;
  std::array<int, 3> tiles{};
  const std::array<double, 3> side = sampleSides(box, self.rc, tiles);
  Params sp("wall sample");
  sp.set("box", std::vector<double>{side[0], side[1], side[2]});
  sp.set("dt", sim.dt());
  sp.set("seed", static_cast<double>(mix64(sim.seed() * 0x9e3779b97f4a7c15ULL + ws) >> 12));
  sp.set("threads", static_cast<double>(sim.threads()));
  system::Simulation sample(sp);
  sample.addSpecies("fluid", mass);
  sample.dpd().set(0, 0, self);
  Params fill("wall sample fill");
  fill.set("density", setup.density);
  fill.set("kBT", self.kBT);
  sample.fill(0, fill);
  sample.run(setup.equilibrate);
  const std::vector<double> xs = sample.positions(0);
  // The tiling may be shifted by any vector (the sample is periodic): of a few shifts, the one
  // whose layer holds the number of particles closest to density x layer volume is kept, so
  // that the layer's density is the fluid's even though the tiles repeat one sample.
  auto cut = [&](const Point& shift, std::vector<double>* keep) {
    size_t count = 0;
    for (int tk = 0; tk < tiles[2]; ++tk)
      for (int tj = 0; tj < tiles[1]; ++tj)
        for (int ti = 0; ti < tiles[0]; ++ti)
          for (size_t q = 0; q < xs.size() / 3; ++q) {
            Point p{};
            bool inBox = true;
            const int t[3] = {ti, tj, tk};
            for (int a = 0; a < 3; ++a) {
              double u = xs[3 * q + a] + shift[a];
              u -= side[a] * std::floor(u / side[a]);
              p[a] = u + t[a] * side[a];
              inBox = inBox && p[a] >= 0 && p[a] < box.length(a);
            }
            if (!inBox) continue;
            const double d = shape.distance(p);
            if (d > 0 && d <= setup.thickness) {
              ++count;
              if (keep) keep->insert(keep->end(), p.begin(), p.end());
            }
          }
    return count;
  };
  const double target = setup.density * layerVolume;
  std::mt19937_64 shifts(mix64(sim.seed() + 0x5a11ULL * (ws + 1)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Point best{0, 0, 0};
  double bestError = std::fabs(double(cut(best, nullptr)) - target);
  for (int attempt = 0; attempt < 24 && bestError > 0.005 * target; ++attempt) {
    const Point shift{unit(shifts) * side[0], unit(shifts) * side[1], unit(shifts) * side[2]};
    const double error = std::fabs(double(cut(shift, nullptr)) - target);
    if (error < bestError) {
      bestError = error;
      best = shift;
    }
  }
  std::vector<double> positions;
  cut(best, &positions);
  if (positions.empty())
    fail("wall: the ", shape.describe(), " leaves no room for wall particles in the box");
  return positions;
}

}  // namespace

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
  std::vector<std::vector<uint32_t>> near(threads);
  std::vector<std::vector<std::pair<uint32_t, double>>> sampled(threads);
#pragma omp parallel num_threads(threads)
  {
    auto& mine = near[omp_get_thread_num()];
    auto& fluid = sampled[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (size_t i = 0; i < n; ++i) {
      const int s = p.species[i];
      if (!bounced_[s] && s != imaged) continue;
      const double d = distance(&p.pos[3 * i]);
      if (bounced_[s] && d > -margin_) mine.push_back(static_cast<uint32_t>(i));
      if (s == imaged && d > -imageReach && d <= 0) fluid.emplace_back(static_cast<uint32_t>(i), d);
    }
  }
  for (auto& part : near) candidates_.insert(candidates_.end(), part.begin(), part.end());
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
  impulse_[0] += ix / dt;
  impulse_[1] += iy / dt;
  impulse_[2] += iz / dt;
  bounces_ += count;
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
}

void Wall::accumulate(const system::Simulation& sim) {
  const double* f = sim.particles().force.data();
  double fx = 0, fy = 0, fz = 0;
  for (uint32_t i : frozen_) {
    fx += f[3 * size_t(i)];
    fy += f[3 * size_t(i) + 1];
    fz += f[3 * size_t(i) + 2];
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
