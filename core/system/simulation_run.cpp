// The run loop: one step is the integrator's half kick and drift, the boundaries' bounce-back,
// the before_forces components, the forces, the after_forces components, the final half kick
// (with the blow-up watch) and the end_of_step components. Everything up to the final kick is
// all or nothing: a step that throws is undone (beginStep/undoStep). Also here: the neighbour
// list's rebuild and the force evaluation that every step and prepare() share.
#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/integrator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::system {

void Simulation::run(long steps, const RunControl& control) {
  if (steps < 0) fail("run: the number of steps must not be negative, got ", steps);
  if (midStep_)
    fail("run: cannot start a run from inside a step (a before_forces or after_forces callback)");
  checkNotFailed("run");
  const VelocityVerlet integrator(dt_, lambda_);
  const bool modified = integrator.modified();
  const double limit2 = maxDisplacement_ * maxDisplacement_ / (dt_ * dt_);
  std::vector<double> inverseMass;
  long massesOf = -1;  // the species version the inverse masses were taken at
  std::vector<uint32_t> moved;
  struct MidStep {             // cleared however the step ends
    bool& flag;
    bool& inStep;
    ~MidStep() { flag = inStep = false; }
  } midStepGuard{midStep_, inStep_};

  for (long done = 0; done < steps; ++done) {
    if (control.interrupt && control.interrupt->load())
      throw Interrupted(message("run interrupted at step ", step_, " (", done, " of ", steps,
                                " steps done); the simulation is intact"));
    // end_of_step callbacks may add species or particles, and over several ranks the list's
    // build moves particles between them: take the sizes afresh, after prepare
    prepare();
    const size_t n = particles_.size();
    if (inverseMass.size() != species_.size() || massesOf != speciesVersion_) {
      massesOf = speciesVersion_;
      inverseMass.resize(species_.size());
      for (size_t s = 0; s < species_.size(); ++s)
        inverseMass[s] = species_[s].integrated ? 1 / species_[s].mass : 0;
    }
    if (modified && particles_.velHalf.size() != 3 * n) particles_.velHalf.resize(3 * n);
    auto arrays = [&] {
      return IntegratorArrays{particles_.pos.data(),
                              particles_.vel.data(),
                              modified ? particles_.velHalf.data() : particles_.vel.data(),
                              particles_.force.data(),
                              nullptr,
                              nullptr,
                              nullptr,
                              particles_.species.data(),
                              inverseMass.data(),
                              bodyForce_.data(),
                              particles_.ghost.empty() ? nullptr : particles_.ghost.data()};
    };
    const bool check = neighbors_.built() && neighbors_.reference().size() == 3 * n;
    const double threshold2 = neighbors_.rebuildThreshold2();

    // From here to the final kick the step is all or nothing: an exception (a callback, a
    // force, a blow-up, Ctrl-C in a callback) puts the simulation back as it was before the step.
    beginStep();
    try {
      StopWatch watch;
      IntegratorArrays a = arrays();
      // the step's starting arrays, swapped out by beginStep: all three for the undo; without
      // it the positions only where a boundary needs them (the integrator works in place)
      if (!backup_.pos.empty()) a.x0 = backup_.pos.data();
      if (undo_) {
        a.v0 = backup_.vel.data();
        a.f0 = backup_.force.data();
      }
      bool rebuild = integrator.kickAndDrift(
          a, 0, n, check ? neighbors_.reference().data() : nullptr, threshold2, threads_);
      driftBodyForces_ = true;  // the force array holds the body forces, until something else
      integratorTime_.add(watch.lap());
      // the boundaries move particles that ended inside them, each from where it started
      if (!boundaries_.empty() && bounceBack(a, backup_.pos, moved, modified, check))
        rebuild = true;
      // over several ranks, one rank's rebuild is every rank's (migration is collective)
      if (domain_) rebuild = parallel::any(rebuild || !check);
      if (rebuild || !check) neighbors_.invalidate();
      midStep_ = true;  // until the final kick, particles and species must not change

      runStage(Stage::BeforeForces);  // a component that changes the state invalidates the forces
      // over several ranks, a component that moved particles (a rigid body) on one rank needs
      // the list rebuilt on all (the build is collective)
      if (domain_ && parallel::any(!neighbors_.built()) && neighbors_.built())
        neighbors_.invalidate();
      if (domain_ && neighbors_.built()) domain_->forward(particles_);  // the ghosts' new state
      // the re-sort may gather the particles through the force array (it holds only the drift's
      // body forces here; the undo takes the step's starting forces from the backup)
      if (!neighbors_.built()) rebuildNeighbors(true);
      // the evaluation starts from the drift's body forces unless a component or a callback
      // changed the state (invalidate), evaluated the forces (prepare: a measurement) or the
      // re-sort used the array: then it writes them again
      computeForces(static_cast<uint64_t>(step_ + 1), driftBodyForces_);
      runStage(Stage::AfterForces);

      // final half kick, and a watch for blow-ups
      watch.lap();
      const size_t now = particles_.size();  // over several ranks, migration changes the count
      const size_t bad = integrator.finalKick(arrays(), 0, now, limit2, threads_);
      integratorTime_.add(watch.lap());
      bool blownUp = bad < now;
      if (domain_) blownUp = parallel::any(blownUp);
      if (blownUp) reportBlowUp(now);
    } catch (...) {
      // over several ranks the step cannot be undone on one rank alone: the bindings end the run
      if (!domain_ && undo_) undoStep();
      // without the undo the state is part of a step: refused from now on, until a restore
      if (!undo_) failedStep_ = step_ + 1;
      throw;
    }
    midStep_ = inStep_ = false;
    ++step_;
    time_ += dt_;
    runStage(Stage::EndOfStep);
    if (control.progress && control.progressEvery > 0 &&
        ((done + 1) % control.progressEvery == 0 || done + 1 == steps))
      control.progress(done + 1, steps);
  }
}

void Simulation::beginStep() {
  // the starting arrays are swapped out (the integrator writes fresh ones from them); without
  // the undo only the positions, and only where a boundary bounces particles from where they
  // started the step
  const size_t n3 = particles_.pos.size();
  if (undo_ || !boundaries_.empty()) {
    backup_.pos.swap(particles_.pos);
    particles_.pos.resize(n3);
  }
  if (undo_) {
    backup_.vel.swap(particles_.vel);
    backup_.force.swap(particles_.force);
    particles_.vel.resize(n3);
    particles_.force.resize(n3);
  }
  backup_.resorted = false;
  backup_.listBuilt = neighbors_.built();
  backup_.forcesValid = forcesValid_;
  backup_.step = step_;
  backup_.time = time_;
  backup_.energy = energy_;
  backup_.virial = virial_;
  backup_.evaluations = evaluations_;
  components_.beginStep();
  inStep_ = true;
}

void Simulation::undoStep() {
  inStep_ = midStep_ = false;
  driftBodyForces_ = false;
  if (backup_.resorted) {
    // back to the earlier order: old index order[k] takes new index k
    std::vector<uint32_t> inverse(backup_.order.size());
    for (size_t k = 0; k < inverse.size(); ++k)
      inverse[backup_.order[k]] = static_cast<uint32_t>(k);
    particles_.permute(inverse, threads_);
    particles_.image.swap(backup_.image);
  }
  particles_.pos.swap(backup_.pos);
  particles_.vel.swap(backup_.vel);
  particles_.force.swap(backup_.force);
  step_ = backup_.step;
  time_ = backup_.time;
  energy_ = backup_.energy;
  virial_ = backup_.virial;
  evaluations_ = backup_.evaluations;
  forcesValid_ = backup_.forcesValid;
  // the list: rebuilt during the step, it is stale; only invalidated, it still fits
  if (backup_.resorted) {
    neighbors_.invalidate();
    resumeAfterUndo_ = true;
  } else if (backup_.listBuilt) {
    neighbors_.revalidate();
  }
  components_.undoStep(*this, backup_.resorted);
  if (backup_.resorted) components_.afterRebuild(*this);
}

bool Simulation::bounceBack(const IntegratorArrays& a, const std::vector<double>& before,
                            std::vector<uint32_t>& moved, bool modified, bool check) {
  // the boundaries move particles that ended inside them, each from where it started the step
  StopWatch watch;
  moved.clear();
  // over several ranks, a boundary that bounces particles off ghosts (membranes of cells owned
  // elsewhere) sees them where their owners' drift put them, and the velocity it gives them
  // goes back to the owners
  bool ghostsUsed = false;
  for (const auto& b : boundaries_) ghostsUsed = ghostsUsed || b->usesGhostsAfterDrift();
  ghostsUsed = ghostsUsed && domain_ && neighbors_.built();
  std::vector<double> velocityBefore, halfBefore;
  if (ghostsUsed) {
    domain_->forward(particles_);
    velocityBefore = domain_->ghostValues(particles_, particles_.vel);
    if (modified) halfBefore = domain_->ghostValues(particles_, particles_.velHalf);
  }
  Boundary::Drift drift{dt_, before.data(), a.vHalf, modified ? a.v : nullptr, moved};
  boundaryTimes_.resize(boundaries_.size());
  for (size_t k = 0; k < boundaries_.size(); ++k) {
    boundaries_[k]->afterDrift(*this, drift);
    boundaryTimes_[k].add(watch.lap());
  }
  if (ghostsUsed) {
    domain_->reverseChanges(particles_, particles_.vel, velocityBefore);
    if (modified) domain_->reverseChanges(particles_, particles_.velHalf, halfBefore);
  }
  if (!check) return false;
  // a moved particle may now be further than half the skin from where the list saw it
  return pastSkin(moved, a.x);
}

bool Simulation::pastSkin(const std::vector<uint32_t>& indices, const double* x) const {
  const float* ref = neighbors_.reference().data();
  const double threshold2 = neighbors_.rebuildThreshold2();
  for (uint32_t i : indices) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = x[3 * size_t(i) + k] - ref[3 * size_t(i) + k];
      d2 += d * d;
    }
    if (d2 > threshold2) return true;
  }
  return false;
}

void Simulation::movedAfterDrift(const std::vector<uint32_t>& indices) {
  if (!neighbors_.built()) return;
  if (neighbors_.reference().size() != particles_.pos.size() ||
      pastSkin(indices, particles_.pos.data()))
    neighbors_.invalidate();
}

void Simulation::reportBlowUp(size_t n) const {
  // name the worst particle: a non-finite one first, else the fastest
  const double* x = particles_.pos.data();
  const double* v = particles_.vel.data();
  double worst = -1;
  size_t bad = 0;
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
  const char* what =
      std::isfinite(speed) ? "a runaway velocity" : "a non-finite velocity or position";
  throw BlowUp(
      message("run stopped at step ", step_ + 1, ": particle ", particles_.id[bad], " (species '",
              species_[particles_.species[bad]].name, "') has ", what, ", |v| = ", speed,
              ", so |v| dt = ", speed * dt_, " exceeds max_displacement = ", maxDisplacement_,
              "; reduce dt or check the forces. ",
              domain_  ? message("Over several ranks the step is not undone (rank ",
                                 parallel::rank(), " reports its fastest particle)")
              : !undo_ ? message("With undo = false the step is not undone: restore a checkpoint")
                       : message("The simulation is back at step ", step_, ", the last good one")));
}

// ---------------------------------------------------------------- running

double Simulation::pairCutoff() const {
  double rc = 0;
  for (const auto& f : forces_) rc = std::max(rc, f->cutoff());
  return rc;
}

void Simulation::invalidate() {
  resumeAfterUndo_ = false;
  forcesValid_ = false;
  driftBodyForces_ = false;
  neighbors_.invalidate();
}

void Simulation::rebuildNeighbors(bool forcesStale) {
  long cells = 0;  // cells added to a population since it was added here get their numbers
  for (const auto& p : populations_) cells += p->cellCount();
  if (cells != bodiesAssigned_) assignBodies();
  double rc = pairCutoff();
  if (domain_) {
    // over several ranks: migration and new ghosts before the list (domain.hpp)
    StopWatch watch;
    domain_->redistribute(box_, particles_, rc + skin_, !particles_.velHalf.empty(), threads_,
                          static_cast<size_t>(bodiesAssigned_));
    neighborTime_.add(watch.lap());
  }
  if (rc > 0) {
    StopWatch watch;
    frozenMask_.assign(species_.size(), 0);
    for (size_t k = 0; k < species_.size(); ++k) frozenMask_[k] = !species_[k].pairsAmongThemselves;
    // within a step, what an undo needs: the image counts before the wrap, and the re-sort
    const bool record = inStep_ && undo_;
    if (record && !backup_.resorted) backup_.image = particles_.image;
    // after the re-sort: the force array served as the gather's scratch, and the undo must know
    auto afterResort = [&] {
      if (forcesStale) driftBodyForces_ = false;
      if (!record) return;
      const auto& order = neighbors_.lastOrder();
      if (!backup_.resorted) {
        backup_.order = order;
      } else {  // a second re-sort in one step: new k took old backup_.order[order[k]]
        std::vector<uint32_t> combined(order.size());
        for (size_t k = 0; k < order.size(); ++k) combined[k] = backup_.order[order[k]];
        backup_.order.swap(combined);
      }
      backup_.resorted = true;
    };
    try {
      neighbors_.build(box_, particles_, rc, skin_, threads_,
                       anyUnpaired() ? &frozenMask_ : nullptr, forcesStale);
    } catch (...) {
      if (neighbors_.resorted()) afterResort();  // an error after it (out of memory in the search)
      throw;
    }
    afterResort();
    resumeAfterUndo_ = false;
    neighborTime_.add(watch.lap());
  }
  components_.afterRebuild(*this);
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
  if (domain_) domain_->zeroGhostForces(particles_);
  forces::ForceContext ctx{box_, particles_, neighbors_, stepKey(seed_, noiseStep), dt_, threads_};
  ctx.evaluation = ++evaluations_;
  ctx.bodies = &bodyTopology_;
  forceTimes_.resize(forces_.size());
  auto evaluate = [&](size_t k) {
    StopWatch watch;
    forces_[k]->compute(ctx);
    forceTimes_[k].add(watch.lap());
  };
  if (!domain_) {
    for (size_t k = 0; k < forces_.size(); ++k) evaluate(k);
  } else {
    // over several ranks: the pair forces, then the ghosts' share of them back to their owners,
    // then the forces that act on particles one by one (a driver, a constant force): those act
    // on each particle on its own rank (what they give the ghosts is dropped)
    auto isPair = [&](size_t k) {
      return std::find(pairForces_.begin(), pairForces_.end(), forces_[k].get()) !=
             pairForces_.end();
    };
    for (size_t k = 0; k < forces_.size(); ++k)
      if (isPair(k)) evaluate(k);
    domain_->reverse(particles_);
    for (size_t k = 0; k < forces_.size(); ++k)
      if (!isPair(k)) evaluate(k);
  }
  energy_ = ctx.energy;
  virial_ = ctx.virial;
  driftBodyForces_ = false;  // the array now holds whole forces
  if (domain_) {
    // energy and virial over all ranks (each pair once)
    double sums[2] = {energy_, virial_};
    parallel::sum(sums, 2);
    energy_ = sums[0];
    virial_ = sums[1];
  }
  forcesValid_ = true;
}

void Simulation::prepare() {
  checkNotFailed("evaluate the forces");
  // after an undone step that had re-sorted the particles, the list is rebuilt where that step
  // rebuilt it, after the drift (the forces are the restored ones): the retried step is the same
  if (!neighbors_.built() && !(resumeAfterUndo_ && forcesValid_)) rebuildNeighbors();
  if (!forcesValid_) computeForces(static_cast<uint64_t>(step_));
}

}  // namespace hemo::system
