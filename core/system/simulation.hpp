#pragma once
// The simulation: box, species, particles, forces, the integrator and the run loop with its
// named stages. Everything else that happens during a run is a component (component.hpp): it
// plugs into stages with an order and a period, hears of rebuilds, keeps its checkpoint state.
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/base/params.hpp"
#include "core/forces/force.hpp"
#include "core/forces/pair/dpd.hpp"
#include "core/forces/pair/pair_force.hpp"
#include "core/system/body_topology.hpp"
#include "core/system/boundary.hpp"
#include "core/system/box.hpp"
#include "core/system/component.hpp"
#include "core/system/component_list.hpp"
#include "core/system/domain.hpp"
#include "core/system/integrator.hpp"
#include "core/system/neighbor_list.hpp"
#include "core/system/particles.hpp"

namespace hemo::cells {
class MembranePopulation;
}

namespace hemo::system {

class Simulation {
 public:
  using Hook = std::function<void(Simulation&)>;

  // Keys: box, periodic, dt, seed, threads, lambda, skin, max_displacement, undo (true: a step
  // that fails part-way is undone; false: the integrator works in place, 88 bytes a particle
  // less without walls or cells, and a failed step leaves the simulation unusable until a
  // restore); over several MPI
  // ranks decompose ("auto": the grid of boxes with the smallest cut surface; "x", "y", "z":
  // slabs; "none": each rank runs the whole simulation alone) or grid ({px, py, pz}).
  explicit Simulation(Params params);

  // --- set-up
  int addSpecies(const std::string& name, double mass);
  int speciesCount() const { return static_cast<int>(species_.size()); }
  long speciesVersion() const { return speciesVersion_; }
  const Species& species(int s) const { return species_.at(s); }
  int findSpecies(const std::string& name) const;  // -1 if none
  // Makes a species frozen (wall particles): its particles keep their velocity, move with it
  // and feel no force; pairs of two frozen particles are never listed; they are left out of the
  // all-species observables and of walls (each of these is its own flag of Species).
  void freezeSpecies(int species);
  // Sets the four flags of a species one by one (a rigid body's particles are not integrated
  // by the integrator but are counted; a tracer may be left out of walls).
  void setSpeciesFlags(int species, bool integrated, bool pairsAmongThemselves, bool counted, bool bounced);
  bool anyFrozen() const;
  bool anyUnpaired() const;      // a species whose particles do not pair among themselves
  bool anyNotIntegrated() const;  // a species the integrator does not kick (momentum not kept)
  // Random positions in the box outside every boundary's excluded region (density counts the
  // free volume), Maxwell velocities at kBT (net momentum of the new particles
  // removed). Keys: density or count, kBT.
  void fill(int species, Params params);
  // Appends particles with given positions and velocities (3 values each); returns the id of
  // the first (the others follow consecutively).
  uint32_t addParticles(int species, const std::vector<double>& positions,
                        const std::vector<double>& velocities);
  // The pair force of a registered kind (pair_registry.hpp), made on first use; pair forces
  // are evaluated in the order they were first asked for.
  forces::PairForce& pairForce(const std::string& kind);
  forces::PairForce* findPairForce(const std::string& kind) const;  // nullptr if not made yet
  const std::vector<forces::PairForce*>& pairForces() const { return pairForces_; }
  forces::DpdForce& dpd();  // pairForce("dpd")
  void addForce(std::unique_ptr<forces::Force> force);
  void setBodyForce(int species, std::array<double, 3> f);
  std::array<double, 3> bodyForce(int species) const;

  // Membrane populations of this simulation (for output and checkpoints).
  // Adding one numbers its cells: a vertex's `body` is its cell's index over all populations.
  void addPopulation(std::shared_ptr<cells::MembranePopulation> population);
  const std::vector<std::shared_ptr<cells::MembranePopulation>>& populations() const { return populations_; }

  // Boundaries (walls): applied after every drift in the order added; also components.
  void addBoundary(std::shared_ptr<Boundary> boundary);
  const std::vector<std::shared_ptr<Boundary>>& boundaries() const { return boundaries_; }
  // Removes the particles for which `remove(index)` is true (not allowed for particles of a
  // cell population's species); returns how many went.
  template <typename Predicate>
  size_t removeParticles(Predicate remove);

  // --- checkpoints: the state beyond the particles
  struct State {
    long step = 0;
    double time = 0;
    long fills = 0;
    uint32_t nextId = 0;
    double energy = 0, virial = 0;
  };
  State state() const { return {step_, time_, fills_, nextId_, energy_, virial_}; }
  // Re-sorts the particles and rebuilds the neighbour list now, keeping the forces: a restart
  // from this state rebuilds the same list, so the continuation is bitwise the same.
  void settleForCheckpoint();
  // This rank's particles without the ghosts (all of them on one rank), in their order.
  Particles ownedParticles() const;
  // Over several ranks, every rank's own particles on rank 0 (in rank order; none on the
  // others), for a file written once; on one rank, the particles. Collective.
  Particles gatheredOnRoot() const;
  // Replaces particles and state with a checkpoint's (same species and counts as the set-up);
  // the stored forces are taken as current.
  // The checkpoint's state and particles replace the simulation's; `firstIds`, when given, are
  // each population's cells' first vertex ids in those particles (from the same file).
  void restoreState(const State& state, Particles particles,
                    const std::vector<std::vector<uint32_t>>& firstIds = {});

  // --- components (their ids are shared with hooks)
  int addComponent(std::shared_ptr<Component> component);
  // False when no component has that id (any more); a boundary cannot be removed.
  bool removeComponent(int id);
  std::vector<std::shared_ptr<Component>> components() const { return components_.all(); }
  // A function at a stage every `every` steps: a Callback component named `name`.
  int addHook(Stage stage, long every, Hook hook, int order = order::kCallbacks,
              const std::string& name = "callback");
  bool removeHook(int id) { return removeComponent(id); }

  // --- timings: seconds per part of the step (integrator, neighbour list, each force, each
  // boundary's bounce-back, each component at each stage) since the last reset
  std::vector<TimingRecord> timings() const;
  void resetTimings();

  // --- running
  struct RunControl {
    const std::atomic<bool>* interrupt = nullptr;   // stop at the next step when set
    std::function<void(long done, long total)> progress;  // called every progressEvery steps
    long progressEvery = 0;
  };
  void run(long steps, const RunControl& control);
  void run(long steps) { run(steps, RunControl{}); }
  // Makes forces (and the neighbour list) current for the present state; run() does it too.
  void prepare();
  // Marks the state changed by hand: forces and neighbour list are recomputed before the next
  // step.
  void invalidate();
  // Within a step: a component moved these particles after the drift (a rigid body placing its
  // particles by its pose); the neighbour list is rebuilt before the forces if one of them went
  // further from where the list saw it than half the skin.
  void movedAfterDrift(const std::vector<uint32_t>& indices);
  // Within a step: the forces the step started from (the half kick's), in the present particle
  // order up to before_forces; outside a step, the current forces.
  // Between the drift and the final kick (before_forces and after_forces components run then).
  bool midStep() const { return midStep_; }
  // Within a step, between the drift and the final kick: the velocities the final kick starts
  // from (the half-step velocities: velHalf, or vel itself when lambda = 1/2).
  std::vector<double>& halfStepVelocities();
  // (Needs undo: without it the drift overwrites them.)
  const std::vector<double>& stepStartForces() const;
  // Whether a step that fails part-way is undone (the key undo); without, a failed step makes
  // the simulation refuse to run or evaluate until a restore.
  bool undoesSteps() const { return undo_; }

  // --- state
  long step() const { return step_; }
  double time() const { return time_; }
  double dt() const { return dt_; }
  uint64_t seed() const { return seed_; }
  int threads() const { return threads_; }
  double lambda() const { return lambda_; }
  double skin() const { return skin_; }
  double maxDisplacement() const { return maxDisplacement_; }
  const Box& box() const { return box_; }
  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const NeighborList& neighborList() const { return neighbors_; }
  // Where the bindings write the last good step when a run blows up ("" : nowhere).
  const std::string& blowUpCheckpoint() const { return blowUpCheckpoint_; }
  // The particles of a species (or all, -1) over every rank; ghosts are not counted.
  size_t count() const { return count(-1); }
  size_t count(int species) const;
  // Over several MPI ranks, the decomposition (else nullptr); a set-up it cannot take yet
  // (walls, cells, checkpoints) is refused with a message naming `what`.
  const Domain* domain() const { return domain_.get(); }
  Domain* domain() { return domain_.get(); }
  // This rank's own particles (no ghosts); count() over one rank.
  size_t ownedCount() const;

  // Positions (wrapped), unwrapped positions and velocities of a species (or all, -1),
  // ordered by particle id, 3 values per particle.
  std::vector<double> positions(int species, bool unwrapped = false) const;
  std::vector<double> velocities(int species) const;
  std::vector<uint32_t> ids(int species) const;
  void setPositions(int species, const std::vector<double>& xyz);
  void setVelocities(int species, const std::vector<double>& xyz);

  // --- observables (species -1: every particle that is not frozen)
  double kineticEnergy(int species = -1) const;
  // Kinetic temperature: sum m v^2 / dof, dof = 3N - 3 for all particles with every axis
  // periodic and no walls (momentum conserved), 3N otherwise or per species.
  double temperature(int species = -1) const;
  // Virial pressure (sum m v^2 + sum_pairs r_ij . F_ij) / (3V), all pair forces included.
  double pressure() const;
  std::array<double, 3> momentum(int species = -1) const;
  double potentialEnergy() const { return energy_; }
  double virial() const { return virial_; }

 private:
  void runStage(Stage stage) { components_.run(stage, *this, step_); }
  // seconds and calls of one part of the step, kept in a fixed slot (no look-up per step)
  struct Timer {
    double seconds = 0;
    long calls = 0;
    void add(double s) {
      seconds += s;
      ++calls;
    }
  };
  [[noreturn]] void reportBlowUp(size_t n) const;
  // whether one of the particles (by index) is further than half the skin from the list's view
  bool pastSkin(const std::vector<uint32_t>& indices, const double* x) const;
  // The boundaries' bounce-back after the drift; true when a moved particle needs a rebuild.
  bool bounceBack(const IntegratorArrays& a, const std::vector<double>& before,
                  std::vector<uint32_t>& moved, bool modified, bool check);
  // startFromBodyForce: the force array already holds the body forces (set by the drift)
  void computeForces(uint64_t noiseStep, bool startFromBodyForce = false);
  // forcesStale: the forces are computed afresh next, so the re-sort may leave them unspecified
  void rebuildNeighbors(bool forcesStale = false);
  double pairCutoff() const;
  void checkSpecies(int s, const char* what) const;
  // Refuses a coordinate the box cannot hold (Box::acceptable), naming the call, the item and
  // the value.
  void checkCoordinate(const char* what, const char* item, size_t number, int axis, double x) const;
  // whether a boundary keeps species s from the point; of m Halton points of the box, how many
  // are free for species s
  bool excludedFor(int s, const double* point) const;
  long long freePoints(int s, long long m) const;
  void checkNotMidStep(const char* what) const;
  std::vector<uint32_t> indicesById(int species) const;
  std::vector<uint32_t> localIds(int species) const;  // this rank's, by id
  // this rank's particles of a species by id (idx) and the place of each among all ranks'
  std::vector<uint32_t> globalRanks(int species, std::vector<uint32_t>& idx) const;
  bool isGhost(size_t i) const { return !particles_.ghost.empty() && particles_.ghost[i]; }
  void checkRemovable(int species) const;
  void compact(const std::vector<bool>& keep);
  void assignBodies();

  Box box_;
  double dt_ = 0.01, lambda_ = 0.5, skin_ = 0.35, maxDisplacement_ = 0.5;
  uint64_t seed_ = 1;
  int threads_ = 1;
  long step_ = 0;
  double time_ = 0;
  long fills_ = 0;
  uint32_t nextId_ = 0;

  std::vector<Species> species_;
  std::vector<std::array<double, 3>> bodyForce_;
  Particles particles_;
  NeighborList neighbors_;
  std::vector<forces::PairForce*> pairForces_;  // owned in forces_
  std::vector<std::unique_ptr<forces::Force>> forces_;
  bool forcesValid_ = false;
  uint64_t evaluations_ = 0;
  double energy_ = 0, virial_ = 0;

  std::vector<std::shared_ptr<cells::MembranePopulation>> populations_;
  std::vector<std::shared_ptr<Boundary>> boundaries_;
  long bodiesAssigned_ = 0;  // cells numbered by assignBodies
  BodyTopology bodyTopology_;  // their vertex ids and edges, for pair forces
  long speciesVersion_ = 0;  // counts changes of the species' flags (the run's masses follow)
  std::vector<uint8_t> frozenMask_;  // by species, for the neighbour list
  ComponentList components_;
  // the integrator's, the neighbour list's, each force's (as forces_) and each bounce-back's
  // (as boundaries_) time
  Timer integratorTime_, neighborTime_;
  std::vector<Timer> forceTimes_, boundaryTimes_;
  bool midStep_ = false;  // between the drift and the final kick
  // within a step: the force array holds only the body forces the drift wrote (no evaluation
  // and no invalidation since), so the step's evaluation may start from them
  bool driftBodyForces_ = false;
  std::string blowUpCheckpoint_;
  bool undo_ = true;
  long failedStep_ = -1;  // undo = false: the step that failed part-way
  void checkNotFailed(const char* what) const;
  // What a step may change, kept so that a step that fails part-way is undone (undoStep): the
  // step's starting positions, velocities and forces (the integrator writes new arrays and these
  // are swapped out, not copied), and, if the step re-sorts the particles, their image counts
  // and the permutation.
  struct StepBackup {
    std::vector<double> pos, vel, force;
    std::vector<int32_t> image;
    std::vector<uint32_t> order;
    bool resorted = false, listBuilt = false, forcesValid = false;
    long step = 0;
    double time = 0, energy = 0, virial = 0;
    uint64_t evaluations = 0;
  } backup_;
  bool inStep_ = false;  // a step is under way: a re-sort must be recorded in backup_
  std::shared_ptr<Domain> domain_;  // over several MPI ranks (a copy shares it)
  bool resumeAfterUndo_ =
      false;  // an undone step had re-sorted: its retry rebuilds after the drift
  void beginStep();
  void undoStep();
};

template <typename Predicate>
size_t Simulation::removeParticles(Predicate remove) {
  checkNotMidStep("remove particles");
  std::vector<bool> keep(particles_.size(), true);
  size_t removed = 0;
  for (size_t i = 0; i < particles_.size(); ++i)
    if (remove(i)) {
      checkRemovable(particles_.species[i]);
      keep[i] = false;
      ++removed;
    }
  if (removed) compact(keep);
  return removed;
}

}  // namespace hemo::system
