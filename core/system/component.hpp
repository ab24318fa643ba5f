#pragma once
// One contract for everything that acts during a step besides the integrator and the forces:
// boundaries (walls, membrane bounce-back), bond kinetics and rigid bodies (next), writers and
// Lua callbacks. A component has a name, the stages it acts in with an explicit order within
// each (lower first; equal orders keep the order of addition), a period, a notice of every
// neighbour-list rebuild (particles are re-sorted then), its own checkpoint state, and a timer.
#include <cstdint>
#include <string>
#include <vector>

namespace hemo::system {

class Simulation;

// The stages of one step at which components act, in the order they run. Before them: the
// half kick and drift, then the boundaries' bounce-back (Boundary::afterDrift); between
// before_forces and after_forces: the forces; between after_forces and end_of_step: the final
// half kick.
enum class Stage { BeforeForces, AfterForces, EndOfStep };
constexpr int kStageCount = 3;
Stage stageFromName(const std::string& name);
const char* stageName(Stage s);

// Orders within a stage, so that what runs first does not depend on when it was added.
namespace order {
constexpr int kWalls = 100;      // walls: image velocities (before forces), force sums (after)
constexpr int kKinetics = 200;   // bond kinetics, rigid bodies
constexpr int kCallbacks = 500;  // Lua callbacks (sim:every), unless told otherwise
constexpr int kAnalysis = 800;   // measurements that only read the state (flow profiles)
constexpr int kWriters = 900;    // output and checkpoints: they see the step's final state
}  // namespace order

// What a checkpoint keeps of a component's own state (running means, counters, bonds), so
// that a restart continues as the run would have (empty: the particles are all there is).
struct ComponentState {
  std::vector<int64_t> integers;
  std::vector<double> reals;
};

class Component {
 public:
  struct Slot {
    Stage stage;
    int order;
  };
  using SavedState = ComponentState;

  virtual ~Component() = default;
  // Its name in timings and checkpoints.
  virtual std::string name() const = 0;
  // The stages it acts in, each with its order.
  virtual std::vector<Slot> slots() const { return {}; }
  // Acts when the step count is a multiple of every().
  virtual long every() const { return 1; }
  virtual void act(Stage, Simulation&) {}
  // After every neighbour-list rebuild (the particles were re-sorted: cached indices are stale).
  virtual void afterRebuild(Simulation&) {}

  // --- a step that fails part-way is undone (Simulation::run): before every step the simulation
  // calls beginStep, and if the step throws before it is complete, undoStep, after the particles
  // are back as they were. A component whose own state changes within a step (sums, means,
  // counters, bonds) keeps what it needs in beginStep and puts it back in undoStep. `resorted`:
  // the particles had been re-sorted during the step and are back in their earlier order (the
  // simulation calls afterRebuild next, so cached indices need no care here).
  virtual void beginStep() {}
  virtual void undoStep(Simulation&, bool /*resorted*/) {}

  // --- checkpoints
  virtual SavedState checkpointState() const { return {}; }
  // What the checkpoint compares before restoring (which kind of component, of what); a
  // component with an empty signature keeps no state.
  virtual std::string checkpointSignature() const { return ""; }
  // Whether a checkpoint's signature is one this component restores from (by default: its own).
  virtual bool acceptsSignature(const std::string& stored) const {
    return stored == checkpointSignature();
  }
  // Whether this component can take a saved state: throws, saying why, if not.
  virtual void checkCheckpointState(const SavedState&) const {}
  // Takes a state that checkCheckpointState accepted, after the particles are restored (and
  // the neighbour list rebuilt), and refreshes what depends on it.
  virtual void restoreCheckpointState(Simulation&, const SavedState&) {}
};

}  // namespace hemo::system
