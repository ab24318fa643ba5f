#include "core/system/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/forces/pair/pair_registry.hpp"

namespace hemo::system {

Stage stageFromName(const std::string& name) {
  if (name == "before_forces") return Stage::BeforeForces;
  if (name == "after_forces") return Stage::AfterForces;
  if (name == "end_of_step") return Stage::EndOfStep;
  fail("unknown stage '", name, "' (stages: before_forces, after_forces, end_of_step)");
}

const char* stageName(Stage s) {
  switch (s) {
    case Stage::BeforeForces: return "before_forces";
    case Stage::AfterForces: return "after_forces";
    default: return "end_of_step";
  }
}

Simulation::Simulation(Params p) {
  if (p.context().empty()) p.setContext("Simulation");
  std::vector<double> L = p.numbers("box", 3);
  std::vector<bool> periodic = p.booleans("periodic", 3, {true, true, true});
  box_ = Box({L[0], L[1], L[2]}, {periodic[0], periodic[1], periodic[2]});
  dt_ = p.number("dt", 0.01);
  if (!(dt_ > 0) || !std::isfinite(dt_)) fail("Simulation: dt must be a positive number, got ", dt_);
  long long seed = p.integer("seed", 1);
  if (seed < 0) fail("Simulation: seed must not be negative, got ", seed);
  seed_ = static_cast<uint64_t>(seed);
  long long threads = p.integer("threads", omp_get_max_threads());
  if (threads < 1 || threads > 1024) fail("Simulation: threads must be between 1 and 1024, got ", threads);
  threads_ = static_cast<int>(threads);
  lambda_ = p.number("lambda", 0.5);
  if (!(lambda_ >= 0 && lambda_ <= 1)) fail("Simulation: lambda must be in [0, 1], got ", lambda_);
  skin_ = p.number("skin", 0.35);
  if (!(skin_ >= 0) || !std::isfinite(skin_)) fail("Simulation: skin must be >= 0, got ", skin_);
  maxDisplacement_ = p.number("max_displacement", 0.5);
  if (!(maxDisplacement_ > 0)) fail("Simulation: max_displacement must be > 0, got ", maxDisplacement_);
  p.checkAllUsed();
}

// ---------------------------------------------------------------- set-up

void Simulation::checkNotMidStep(const char* what) const {
  if (midStep_)
    fail(what, ": not allowed in the middle of a step (a before_forces or after_forces ",
         "callback); do it in an end_of_step callback or between runs");
}

int Simulation::addSpecies(const std::string& name, double mass) {
  checkNotMidStep("add_species");
  if (name.empty()) fail("add_species: name must not be empty");
  if (findSpecies(name) >= 0) fail("add_species: a species named '", name, "' exists already");
  if (!(mass > 0) || !std::isfinite(mass)) fail("add_species: mass must be > 0, got ", mass);
  if (species_.size() >= 255) fail("add_species: at most 255 species");
  species_.push_back({name, mass});
  bodyForce_.push_back({0, 0, 0});
  for (auto* pair : pairForces_) pair->resize(speciesCount());
  return speciesCount() - 1;
}

void Simulation::freezeSpecies(int s) {
  checkSpecies(s, "freeze");
  if (s < 0) fail("freeze: a species is required");
  checkNotMidStep("freeze");
  for (const auto& p : populations_)
    if (p->species() == s) fail("freeze: species '", species_[s].name, "' holds cell membranes");
  species_[s].frozen = true;
  bodyForce_[s] = {0, 0, 0};
  invalidate();
}

bool Simulation::anyFrozen() const {
  for (const auto& sp : species_)
    if (sp.frozen) return true;
  return false;
}

int Simulation::findSpecies(const std::string& name) const {
  for (size_t s = 0; s < species_.size(); ++s)
    if (species_[s].name == name) return static_cast<int>(s);
  return -1;
}

void Simulation::checkSpecies(int s, const char* what) const {
  if (s < -1 || s >= speciesCount()) fail(what, ": no species with index ", s);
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
    if (!(density >= 0) || !std::isfinite(density)) fail("fill: density must be >= 0, got ", density);
    n = std::llround(density * box_.volume());
  }
  if (n < 0) fail("fill: count must not be negative, got ", n);
  if (!p.has("kBT")) fail("fill: missing required key 'kBT'");
  if (!(kBT >= 0) || !std::isfinite(kBT)) fail("fill: kBT must be >= 0, got ", kBT);
  if (n + double(particles_.size()) > 2.0e9) fail("fill: too many particles (", n, "), at most 2e9");

  std::mt19937_64 gen(mix64(seed_ ^ mix64(0x5eedULL + uint64_t(++fills_))));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, std::sqrt(kBT / species_[s].mass));
  // candidates are drawn over the whole box and those inside a boundary dropped, so that a
  // density is the density of the free volume; a count is met by drawing on
  std::vector<double> x, v;
  x.reserve(3 * n);
  v.reserve(3 * n);
  double mean[3] = {0, 0, 0};
  auto excluded = [&](const double* point) {
    for (const auto& b : boundaries_)
      if (b->excludes(s, point)) return true;
    return false;
  };
  if (hasDensity && !boundaries_.empty() && n > 0) {
    // the density is that of the free volume: its fraction of the box from a Halton sequence
    // (bases 2, 3, 5: an error near 1/M rather than the 1/sqrt(M) of random points), then
    // exactly density x free volume particles, drawn below as for a count
    const long long m = std::max<long long>(20000, 4 * n);
    long long free = 0;
    auto radical = [](long long k, int base) {
      double r = 0, f = 1.0 / base;
      for (; k > 0; k /= base, f /= base) r += f * double(k % base);
      return r;
    };
#pragma omp parallel for schedule(static) reduction(+ : free) num_threads(threads_)
    for (long long k = 1; k <= m; ++k) {
      const double point[3] = {radical(k, 2) * box_.length(0), radical(k, 3) * box_.length(1),
                               radical(k, 5) * box_.length(2)};
      if (!excluded(point)) ++free;
    }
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

uint32_t Simulation::addParticles(int s, const std::vector<double>& x, const std::vector<double>& v) {
  checkSpecies(s, "add_particles");
  checkNotMidStep("add_particles");
  if (x.size() % 3 || v.size() != x.size())
    fail("add_particles: need 3 position and 3 velocity values per particle");
  const size_t n = x.size() / 3, first = particles_.size();
  if (double(n) + first > 2.0e9) fail("add_particles: at most 2e9 particles");
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(x[3 * i + a]) || !std::isfinite(v[3 * i + a]))
        fail("add_particles: particle ", i + 1, " has a non-finite position or velocity");
      if (!box_.periodic(a) && (x[3 * i + a] < 0 || x[3 * i + a] > box_.length(a)))
        fail("add_particles: particle ", i + 1, " lies outside the box along the bounded axis ",
             "xyz"[a]);
    }
  particles_.resize(first + n);
  for (size_t i = 0; i < n; ++i) {
    size_t k = first + i;
    for (int a = 0; a < 3; ++a) {
      particles_.pos[3 * k + a] = x[3 * i + a];
      particles_.vel[3 * k + a] = v[3 * i + a];
      particles_.force[3 * k + a] = 0;
      particles_.image[3 * k + a] = 0;
      box_.wrap(a, particles_.pos[3 * k + a], particles_.image[3 * k + a]);
    }
    particles_.species[k] = static_cast<uint8_t>(s);
    particles_.id[k] = nextId_++;
    particles_.body[k] = -1;
  }
  particles_.reindex();
  invalidate();
  return nextId_ - static_cast<uint32_t>(n);
}

forces::PairForce* Simulation::findPairForce(const std::string& kind) const {
  for (auto* pair : pairForces_)
    if (pair->name() == kind) return pair;
  return nullptr;
}

forces::PairForce& Simulation::pairForce(const std::string& kind) {
  forces::PairForce* pair = findPairForce(kind);
  if (!pair) {
    auto made = forces::pairForceEntry(kind).make(speciesCount());
    pair = made.get();
    pairForces_.push_back(pair);
    forces_.push_back(std::move(made));
  }
  invalidate();
  return *pair;
}

forces::DpdForce& Simulation::dpd() { return static_cast<forces::DpdForce&>(pairForce("dpd")); }

void Simulation::addForce(std::unique_ptr<forces::Force> force) {
  forces_.push_back(std::move(force));
  invalidate();
}

void Simulation::setBodyForce(int s, std::array<double, 3> f) {
  checkSpecies(s, "body_force");
  if (s >= 0 && species_[s].frozen)
    fail("body_force: species '", species_[s].name, "' is frozen (a wall): it feels no force");
  for (double c : f)
    if (!std::isfinite(c)) fail("body_force: components must be finite numbers");
  bodyForce_[s] = f;
  invalidate();
}

std::array<double, 3> Simulation::bodyForce(int s) const {
  checkSpecies(s, "body_force");
  return bodyForce_[s];
}

void Simulation::addBoundary(std::shared_ptr<Boundary> boundary) {
  checkNotMidStep("add a wall");
  boundaries_.push_back(std::move(boundary));
  invalidate();
}

void Simulation::checkRemovable(int s) const {
  for (const auto& p : populations_)
    if (p->species() == s)
      fail("cannot remove particles of species '", species_[s].name, "': they are vertices of cells in '",
           p->name(), "' (place the cells outside the wall)");
}

void Simulation::compact(const std::vector<bool>& keep) {
  particles_.compact(keep);
  particles_.reindex(threads_);
  invalidate();
}

void Simulation::addPopulation(std::shared_ptr<cells::MembranePopulation> population) {
  populations_.push_back(std::move(population));
  assignBodies();
}

void Simulation::assignBodies() {
  bodiesAssigned_ = 0;
  for (const auto& p : populations_) bodiesAssigned_ += p->cellCount();
  std::fill(particles_.body.begin(), particles_.body.end(), -1);
  int32_t body = 0;
  for (const auto& p : populations_)
    for (int c = 0; c < p->cellCount(); ++c, ++body)
      for (int v = 0; v < p->verticesPerCell(); ++v) {
        const uint32_t id = p->firstId(c) + static_cast<uint32_t>(v);
        if (id < particles_.indexOfId.size() && particles_.indexOfId[id] != UINT32_MAX)
          particles_.body[particles_.indexOfId[id]] = body;
      }
}

void Simulation::settleForCheckpoint() {
  checkNotMidStep("checkpoint");
  prepare();
  if (neighbors_.built()) {
    neighbors_.invalidate();
    rebuildNeighbors();  // permutes the particles with their forces: still valid
  }
}

void Simulation::restoreState(const State& state, Particles particles) {
  checkNotMidStep("restore");
  if (particles.size() != particles_.size())
    fail("restore: the checkpoint has ", particles.size(), " particles, the simulation ",
         particles_.size(), " (rebuild the same set-up before restoring)");
  for (size_t i = 0; i < particles.size(); ++i)
    if (particles.species[i] >= species_.size())
      fail("restore: particle ", particles.id[i], " has an unknown species index");
  particles.velHalf.clear();
  particles.body.assign(particles.size(), -1);  // derived: numbered again from the populations
  particles.reindex();
  particles_ = std::move(particles);
  assignBodies();
  step_ = state.step;
  time_ = state.time;
  fills_ = state.fills;
  nextId_ = state.nextId;
  neighbors_.invalidate();
  rebuildNeighbors();  // the stored order is sorted already: the same list as when written
  energy_ = state.energy;
  virial_ = state.virial;
  forcesValid_ = true;
}

// ---------------------------------------------------------------- hooks

int Simulation::addHook(Stage stage, long every, Hook hook) {
  if (every < 1) fail("every: the period must be a positive number of steps, got ", every);
  hooks_.push_back({nextHookId_, stage, every, std::move(hook)});
  return nextHookId_++;
}

bool Simulation::removeHook(int id) {
  for (auto& h : hooks_)
    if (h.id == id && !h.removed) {
      h.removed = true;
      if (!inHooks_)
        hooks_.erase(std::remove_if(hooks_.begin(), hooks_.end(), [](auto& e) { return e.removed; }),
                     hooks_.end());
      return true;
    }
  return false;
}

void Simulation::runHooks(Stage stage) {
  if (hooks_.empty()) return;
  struct Guard {
    Simulation& s;
    bool previous;
    ~Guard() {
      s.inHooks_ = previous;
      if (!previous)
        s.hooks_.erase(std::remove_if(s.hooks_.begin(), s.hooks_.end(),
                                      [](auto& e) { return e.removed; }),
                       s.hooks_.end());
    }
  } guard{*this, inHooks_};
  inHooks_ = true;
  const size_t n = hooks_.size();  // hooks added during this pass wait for the next one
  for (size_t k = 0; k < n; ++k) {
    if (hooks_[k].removed || hooks_[k].stage != stage || step_ % hooks_[k].every != 0) continue;
    Hook hook = hooks_[k].hook;  // a copy: the hook may add hooks and reallocate the list
    hook(*this);
  }
}

// ---------------------------------------------------------------- running

double Simulation::pairCutoff() const {
  double rc = 0;
  for (const auto& f : forces_) rc = std::max(rc, f->cutoff());
  return rc;
}

void Simulation::invalidate() {
  forcesValid_ = false;
  neighbors_.invalidate();
}

void Simulation::rebuildNeighbors() {
  long cells = 0;  // cells added to a population since it was added here get their numbers
  for (const auto& p : populations_) cells += p->cellCount();
  if (cells != bodiesAssigned_) assignBodies();
  double rc = pairCutoff();
  if (rc > 0) {
    frozenMask_.assign(species_.size(), 0);
    for (size_t k = 0; k < species_.size(); ++k) frozenMask_[k] = species_[k].frozen;
    neighbors_.build(box_, particles_, rc, skin_, threads_, anyFrozen() ? &frozenMask_ : nullptr);
  }
  for (const auto& b : boundaries_) b->afterRebuild(*this);
}

void Simulation::computeForces(uint64_t noiseStep, bool startFromBodyForce) {
  const size_t n = particles_.size();
  double* f = particles_.force.data();
  const uint8_t* sp = particles_.species.data();
  const auto* body = bodyForce_.data();
  if (!startFromBodyForce) {
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (size_t i = 0; i < n; ++i) {
      f[3 * i] = body[sp[i]][0];
      f[3 * i + 1] = body[sp[i]][1];
      f[3 * i + 2] = body[sp[i]][2];
    }
  }
  forces::ForceContext ctx{box_, particles_, neighbors_, stepKey(seed_, noiseStep), dt_, threads_};
  ctx.evaluation = ++evaluations_;
  for (auto& force : forces_) force->compute(ctx);
  energy_ = ctx.energy;
  virial_ = ctx.virial;
  forcesValid_ = true;
}

void Simulation::prepare() {
  if (!neighbors_.built()) rebuildNeighbors();
  if (!forcesValid_) computeForces(static_cast<uint64_t>(step_));
}

void Simulation::run(long steps, const RunControl& control) {
  if (steps < 0) fail("run: the number of steps must not be negative, got ", steps);
  if (midStep_) fail("run: cannot start a run from inside a step (a before_forces or after_forces callback)");
  const bool modified = lambda_ != 0.5;
  const double h = 0.5 * dt_, ldt = lambda_ * dt_, dt = dt_;
  const double limit2 = maxDisplacement_ * maxDisplacement_ / (dt_ * dt_);
  std::vector<double> inverseMass;
  std::vector<uint32_t> moved;
  std::vector<double> before;  // positions at the start of the drift, for the boundaries
  struct MidStep {  // cleared however the step ends
    bool& flag;
    ~MidStep() { flag = false; }
  } midStepGuard{midStep_};

  for (long done = 0; done < steps; ++done) {
    if (control.interrupt && control.interrupt->load())
      throw Interrupted(message("run interrupted at step ", step_, " (", done, " of ", steps,
                                " steps done); the simulation is intact"));
    // end_of_step callbacks may add species or particles: take the sizes afresh
    const size_t n = particles_.size();
    if (inverseMass.size() != species_.size()) {
      inverseMass.resize(species_.size());
      // frozen (wall) particles: no kick, so they drift with their own velocity
      for (size_t s = 0; s < species_.size(); ++s)
        inverseMass[s] = species_[s].frozen ? 0 : 1 / species_[s].mass;
    }
    if (modified && particles_.velHalf.size() != 3 * n) particles_.velHalf.resize(3 * n);
    prepare();
    double* x = particles_.pos.data();
    double* v = particles_.vel.data();
    double* vh = modified ? particles_.velHalf.data() : v;
    double* f = particles_.force.data();
    const uint8_t* sp = particles_.species.data();
    const auto* body = bodyForce_.data();
    const float* ref = neighbors_.reference().data();
    const bool check = neighbors_.built() && neighbors_.reference().size() == 3 * n;
    const double threshold2 = neighbors_.rebuildThreshold2();
    int rebuild = 0;

    if (!boundaries_.empty()) before.assign(particles_.pos.begin(), particles_.pos.end());
    // modified velocity-Verlet (Groot & Warren): half kick, drift, predicted velocity
#pragma omp parallel for schedule(static) reduction(| : rebuild) num_threads(threads_)
    for (size_t i = 0; i < n; ++i) {
      const double im = inverseMass[sp[i]];
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        const size_t k = 3 * i + a;
        const double vOld = v[k];
        vh[k] = vOld + h * f[k] * im;
        if (modified) v[k] = vOld + ldt * f[k] * im;
        x[k] += dt * vh[k];
        f[k] = body[sp[i]][a];  // the force of the next evaluation starts from the body force
        if (check) {
          const double d = x[k] - ref[k];
          d2 += d * d;
        }
      }
      if (d2 > threshold2) rebuild = 1;
    }
    if (!boundaries_.empty()) {
      // bounce-back: the boundaries move particles that ended inside them
      moved.clear();
      Boundary::Drift drift{dt, before.data(), vh, modified ? v : nullptr, moved};
      for (const auto& b : boundaries_) b->afterDrift(*this, drift);
      if (check)
        for (uint32_t i : moved) {
          double d2 = 0;
          for (int a = 0; a < 3; ++a) {
            const double d = x[3 * size_t(i) + a] - ref[3 * size_t(i) + a];
            d2 += d * d;
          }
          if (d2 > threshold2) rebuild = 1;
        }
    }
    if (rebuild || !check) neighbors_.invalidate();
    midStep_ = true;  // until the final kick, particles and species must not change

    runHooks(Stage::BeforeForces);  // a hook that changes the state invalidates the forces
    const bool reset = forcesValid_;
    if (!neighbors_.built()) rebuildNeighbors();
    computeForces(static_cast<uint64_t>(step_ + 1), reset);
    runHooks(Stage::AfterForces);

    // final half kick, and a watch for blow-ups
    f = particles_.force.data();
    x = particles_.pos.data();
    v = particles_.vel.data();
    vh = modified ? particles_.velHalf.data() : v;
    sp = particles_.species.data();
    size_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad) num_threads(threads_)
    for (size_t i = 0; i < n; ++i) {
      const double im = inverseMass[sp[i]];
      double v2 = 0;
      for (int a = 0; a < 3; ++a) {
        const size_t k = 3 * i + a;
        v[k] = vh[k] + h * f[k] * im;
        v2 += v[k] * v[k];
      }
      if (!(v2 <= limit2) || !std::isfinite(x[3 * i] + x[3 * i + 1] + x[3 * i + 2])) bad = std::min(bad, i);
    }
    midStep_ = false;
    ++step_;
    time_ += dt_;
    if (bad < n) {
      // name the worst particle: a non-finite one first, else the fastest
      double worst = -1;
      for (size_t i = 0; i < n; ++i) {
        const double* vi = &v[3 * i];
        double v2 = vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2];
        bool finite = std::isfinite(v2 + x[3 * i] + x[3 * i + 1] + x[3 * i + 2]);
        double score = finite ? v2 : HUGE_VAL;
        if (score > worst) {
          worst = score;
          bad = i;
        }
      }
      const double* vb = &v[3 * bad];
      double speed = std::sqrt(vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]);
      const char* what = std::isfinite(speed) ? "a runaway velocity" : "a non-finite velocity or position";
      fail("run stopped at step ", step_, ": particle ", particles_.id[bad], " (species '",
           species_[particles_.species[bad]].name, "') has ", what, ", |v| = ", speed,
           ", so |v| dt = ", speed * dt_, " exceeds max_displacement = ", maxDisplacement_,
           "; reduce dt or check the forces");
    }
    runHooks(Stage::EndOfStep);
    if (control.progress && control.progressEvery > 0 &&
        ((done + 1) % control.progressEvery == 0 || done + 1 == steps))
      control.progress(done + 1, steps);
  }
}

// ---------------------------------------------------------------- state

size_t Simulation::count(int s) const {
  checkSpecies(s, "count");
  if (s < 0) return particles_.size();
  return static_cast<size_t>(std::count(particles_.species.begin(), particles_.species.end(), s));
}

std::vector<uint32_t> Simulation::indicesById(int s) const {
  checkSpecies(s, "positions");
  std::vector<uint32_t> out;
  out.reserve(s < 0 ? particles_.size() : count(s));
  for (uint32_t k : particles_.indexOfId)
    if (k != UINT32_MAX && (s < 0 || particles_.species[k] == s)) out.push_back(k);
  return out;
}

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
  return out;
}

std::vector<double> Simulation::velocities(int s) const {
  std::vector<uint32_t> idx = indicesById(s);
  std::vector<double> out(3 * idx.size());
  for (size_t i = 0; i < idx.size(); ++i)
    for (int a = 0; a < 3; ++a) out[3 * i + a] = particles_.vel[3 * size_t(idx[i]) + a];
  return out;
}

std::vector<uint32_t> Simulation::ids(int s) const {
  std::vector<uint32_t> idx = indicesById(s), out(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) out[i] = particles_.id[idx[i]];
  return out;
}

void Simulation::setPositions(int s, const std::vector<double>& xyz) {
  std::vector<uint32_t> idx = indicesById(s);
  if (xyz.size() != 3 * idx.size())
    fail("set_positions: expected ", idx.size(), " positions, got ", xyz.size() / 3);
  for (size_t i = 0; i < idx.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      double x = xyz[3 * i + a];
      if (!std::isfinite(x)) fail("set_positions: position ", i + 1, " is not finite");
      if (!box_.periodic(a) && (x < 0 || x > box_.length(a)))
        fail("set_positions: position ", i + 1, " lies outside the box along the bounded axis ", "xyz"[a]);
      particles_.pos[3 * size_t(idx[i]) + a] = x;
      particles_.image[3 * size_t(idx[i]) + a] = 0;
      box_.wrap(a, particles_.pos[3 * size_t(idx[i]) + a], particles_.image[3 * size_t(idx[i]) + a]);
    }
  invalidate();
}

void Simulation::setVelocities(int s, const std::vector<double>& xyz) {
  std::vector<uint32_t> idx = indicesById(s);
  if (xyz.size() != 3 * idx.size())
    fail("set_velocities: expected ", idx.size(), " velocities, got ", xyz.size() / 3);
  for (size_t i = 0; i < idx.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(xyz[3 * i + a])) fail("set_velocities: velocity ", i + 1, " is not finite");
      particles_.vel[3 * size_t(idx[i]) + a] = xyz[3 * i + a];
    }
  invalidate();
}

// ---------------------------------------------------------------- observables

double Simulation::kineticEnergy(int s) const {
  checkSpecies(s, "kinetic_energy");
  double e = 0;
  for (size_t i = 0; i < particles_.size(); ++i) {
    if (s >= 0 ? particles_.species[i] != s : species_[particles_.species[i]].frozen) continue;
    const double* v = &particles_.vel[3 * i];
    e += 0.5 * species_[particles_.species[i]].mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  return e;
}

double Simulation::temperature(int s) const {
  size_t n = count(s);
  if (s < 0)
    for (size_t k = 0; k < species_.size(); ++k)
      if (species_[k].frozen) n -= count(static_cast<int>(k));
  if (n == 0) return 0;
  bool allPeriodic = box_.periodic(0) && box_.periodic(1) && box_.periodic(2) && !anyFrozen();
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
    if (s >= 0 ? particles_.species[i] != s : species_[particles_.species[i]].frozen) continue;
    double m = species_[particles_.species[i]].mass;
    for (int a = 0; a < 3; ++a) p[a] += m * particles_.vel[3 * i + a];
  }
  return p;
}

}  // namespace hemo::system
