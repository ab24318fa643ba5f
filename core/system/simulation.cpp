#include "core/system/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/forces/pair/pair_registry.hpp"
#include "core/parallel/communicator.hpp"

namespace hemo::system {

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
  const double shortest = std::min({L[0], L[1], L[2]});
  if (skin_ >= 0.5 * shortest)
    fail("Simulation: skin ", skin_, " is half the box's shortest side (", shortest,
         ") or more, so every particle would list nearly every other: give a few tenths of the ",
         "interaction cutoff");
  maxDisplacement_ = p.number("max_displacement", 0.5);
  if (!(maxDisplacement_ > 0)) fail("Simulation: max_displacement must be > 0, got ", maxDisplacement_);
  blowUpCheckpoint_ = p.string("blowup_checkpoint", "blowup_last_good_step.h5");
  undo_ = p.boolean("undo", true);
  domain_ = Domain::fromKeys(box_, p);  // over several MPI ranks (else none)
  p.checkAllUsed();
}

// ---------------------------------------------------------------- set-up

void Simulation::checkNotFailed(const char* what) const {
  if (failedStep_ >= 0)
    fail(what, ": step ", failedStep_, " failed part-way and the simulation was made with ",
         "undo = false, so it was not undone and the state is unusable; restore a checkpoint ",
         "(sim:restore) to go on");
}

const std::vector<double>& Simulation::stepStartForces() const {
  if (inStep_ && !undo_)
    fail("the forces a step started from are kept only with undo = true (hd.Simulation's key; ",
         "a rigid body needs them)");
  return inStep_ ? backup_.force : particles_.force;
}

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
  Species& sp = species_[s];
  sp.frozen = true;
  sp.integrated = sp.pairsAmongThemselves = sp.counted = sp.bounced = false;
  ++speciesVersion_;
  bodyForce_[s] = {0, 0, 0};
  invalidate();
}

bool Simulation::anyFrozen() const {
  for (const auto& sp : species_)
    if (sp.frozen) return true;
  return false;
}

void Simulation::setSpeciesFlags(int s, bool integrated, bool paired, bool counted, bool bounced) {
  checkSpecies(s, "species flags");
  if (s < 0) fail("species flags: a species is required");
  checkNotMidStep("species flags");
  Species& sp = species_[s];
  sp.integrated = integrated;
  sp.pairsAmongThemselves = paired;
  sp.counted = counted;
  sp.bounced = bounced;
  sp.frozen = !integrated && !paired && !counted && !bounced;
  if (!integrated) bodyForce_[s] = {0, 0, 0};
  ++speciesVersion_;
  invalidate();
}

bool Simulation::anyUnpaired() const {
  for (const auto& sp : species_)
    if (!sp.pairsAmongThemselves) return true;
  return false;
}

bool Simulation::anyNotIntegrated() const {
  for (const auto& sp : species_)
    if (!sp.integrated) return true;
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

void Simulation::checkCoordinate(const char* what, const char* item, size_t number, int a,
                                 double x) const {
  if (box_.acceptable(a, x)) return;
  if (!std::isfinite(x))
    fail(what, ": ", item, " ", number, " has a position that is not finite (", "xyz"[a], " = ", x,
         ")");
  if (!box_.periodic(a))
    fail(what, ": ", item, " ", number, " lies outside the box along the bounded axis ", "xyz"[a],
         " (", x, ", the box is [0, ", box_.length(a), "])");
  fail(what, ": ", item, " ", number, " has ", "xyz"[a], " = ", x, ", more than ",
       Box::kMaxBoxLengths,
       " box lengths outside the periodic box: not a position a simulation can hold");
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
      checkCoordinate("add_particles", "particle", i + 1, a, x[3 * i + a]);
      if (!std::isfinite(v[3 * i + a]))
        fail("add_particles: particle ", i + 1, " has a velocity that is not finite (", "xyz"[a],
             " = ", v[3 * i + a], ")");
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
  if (domain_) {
    // every rank is given all the particles (the script runs on each): it keeps its own
    if (!particles_.ghost.empty()) particles_.ghost.resize(particles_.size(), 0);
    if (!particles_.outside.empty()) particles_.outside.resize(particles_.size(), 0);
    std::vector<bool> keep(particles_.size(), true);
    for (size_t k = first; k < first + n; ++k)
      keep[k] = domain_->ownerOf(box_, &particles_.pos[3 * k]) == parallel::rank();
    particles_.compact(keep);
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
  if (s >= 0 && !species_[s].integrated)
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
  addComponent(boundary);  // first: if it throws, the boundary is in neither list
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
  // each population's mesh edges, and each body's first id and mesh
  bodyTopology_ = BodyTopology{};
  for (const auto& p : populations_) {
    BodyTopology::Mesh m;
    const auto& mesh = p->mesh();
    std::vector<std::vector<uint32_t>> rows(mesh.vertexCount());
    for (const auto& e : mesh.edges()) {
      rows[e.a].push_back(static_cast<uint32_t>(e.b));
      rows[e.b].push_back(static_cast<uint32_t>(e.a));
    }
    m.start.push_back(0);
    for (const auto& row : rows) {
      m.neighbours.insert(m.neighbours.end(), row.begin(), row.end());
      m.start.push_back(static_cast<uint32_t>(m.neighbours.size()));
    }
    const uint32_t index = static_cast<uint32_t>(bodyTopology_.meshes.size());
    bodyTopology_.meshes.push_back(std::move(m));
    for (int c = 0; c < p->cellCount(); ++c) {
      bodyTopology_.firstId.push_back(p->firstId(c));
      bodyTopology_.mesh.push_back(index);
    }
  }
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
    if (domain_) {
      // over several ranks, once more: the ghosts are then sent in the order a restart sends
      // them (from the sorted order), so the same ranks continue bitwise
      neighbors_.invalidate();
      rebuildNeighbors();
    }
  }
}

void Simulation::restoreState(const State& state, Particles particles,
                              const std::vector<std::vector<uint32_t>>& firstIds) {
  checkNotMidStep("restore");
  if (!firstIds.empty() && firstIds.size() != populations_.size())
    fail("restore: ", firstIds.size(), " populations' ids for ", populations_.size(),
         " populations");
  // the checkpoint's particles replace whatever the simulation holds (its free particles need
  // no rebuilding; cells and walls are checked against the file by the reader)
  for (size_t i = 0; i < particles.size(); ++i)
    if (particles.species[i] >= species_.size())
      fail("restore: particle ", particles.id[i], " has an unknown species index");
  particles.velHalf.clear();
  particles.ghost.clear();
  particles.outside.clear();
  if (domain_) {
    // every rank reads the whole file (written from any number of ranks): it keeps its own
    std::vector<bool> keep(particles.size());
    for (size_t i = 0; i < particles.size(); ++i) {
      keep[i] = domain_->ownerOf(box_, &particles.pos[3 * i]) == parallel::rank();
    }
    particles.compact(keep);
  }
  particles.body.assign(particles.size(), -1);  // derived: numbered again from the populations
  particles.reindex();
  particles_ = std::move(particles);
  for (size_t k = 0; k < firstIds.size(); ++k) populations_[k]->setFirstIds(firstIds[k]);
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
  failedStep_ = -1;  // a step that failed without undo is forgotten: the file's state replaces it
}

// ---------------------------------------------------------------- components

int Simulation::addComponent(std::shared_ptr<Component> component) {
  return components_.add(std::move(component));
}

bool Simulation::removeComponent(int id) {
  if (auto c = components_.find(id); c && std::dynamic_pointer_cast<Boundary>(c))
    fail("remove: '", c->name(), "' is a wall or bounce-back; boundaries stay for the whole run");
  return components_.remove(id);
}

int Simulation::addHook(Stage stage, long every, Hook hook, int order, const std::string& name) {
  return addComponent(std::make_shared<Callback>(name, stage, every, order, std::move(hook)));
}

std::vector<TimingRecord> Simulation::timings() const {
  std::vector<TimingRecord> out;
  auto record = [&](const std::string& name, const char* stage, const Timer& t) {
    if (t.calls) out.push_back({name, stage, t.seconds, t.calls});
  };
  record("integrator", "integrate", integratorTime_);
  record("neighbor_list", "rebuild", neighborTime_);
  for (size_t k = 0; k < forces_.size() && k < forceTimes_.size(); ++k)
    record(forces_[k]->name(), "forces", forceTimes_[k]);
  for (size_t k = 0; k < boundaries_.size() && k < boundaryTimes_.size(); ++k)
    record(boundaries_[k]->name(), "after_drift", boundaryTimes_[k]);
  for (auto& t : components_.timings()) out.push_back(std::move(t));
  return out;
}

void Simulation::resetTimings() {
  integratorTime_ = neighborTime_ = Timer{};
  for (auto& t : forceTimes_) t = Timer{};
  for (auto& t : boundaryTimes_) t = Timer{};
  components_.resetTimings();
}

std::vector<double>& Simulation::halfStepVelocities() {
  if (!midStep_)
    fail(
        "the half-step velocities exist only within a step (between the drift and the final kick)");
  return lambda_ != 0.5 ? particles_.velHalf : particles_.vel;
}

}  // namespace hemo::system
