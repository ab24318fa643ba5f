#pragma once
// The simulation's ordered list of components: each stage runs its components by order (then
// order of addition), every `every` steps, each timed; removal during a pass takes effect at
// once and the list is compacted when no pass is running. Lua callbacks are Callback components.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/system/component.hpp"

namespace hemo::system {

// Seconds spent by one part of the step (a component, a force, the integrator) at one stage.
struct TimingRecord {
  std::string name, stage;
  double seconds = 0;
  long calls = 0;
};

// A steady clock for the timers.
struct StopWatch {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - start).count();
    start = now;
    return s;
  }
};

// A function called at a stage every n steps (sim:every, writers).
class Callback : public Component {
 public:
  using Function = std::function<void(Simulation&)>;
  Callback(std::string name, Stage stage, long every, int order, Function f);
  std::string name() const override { return name_; }
  std::vector<Slot> slots() const override { return {{stage_, order_}}; }
  long every() const override { return every_; }
  void act(Stage, Simulation& sim) override { function_(sim); }

 private:
  std::string name_;
  Stage stage_;
  long every_;
  int order_;
  Function function_;
};

class ComponentList {
 public:
  // Returns the component's id (for remove); its slots and period are read now.
  int add(std::shared_ptr<Component> component);
  bool remove(int id);
  // Acts with every component of the stage whose period divides `step`.
  void run(Stage stage, Simulation& sim, long step);
  // Tells every component of a neighbour-list rebuild, in order of addition (timed under the
  // stage "rebuild").
  void afterRebuild(Simulation& sim);
  // Component::beginStep and undoStep of every live component.
  void beginStep();
  void undoStep(Simulation& sim, bool resorted);
  // The live components, in order of addition.
  std::vector<std::shared_ptr<Component>> all() const;
  // The live component of that id, or null.
  std::shared_ptr<Component> find(int id) const;
  std::vector<TimingRecord> timings() const;
  void resetTimings();

 private:
  struct Entry {
    int id;
    std::shared_ptr<Component> component;
    std::string name;
    std::vector<Component::Slot> slots;
    long every;
    bool removed = false;
    double seconds[kStageCount + 1] = {};  // the stages, then the rebuild notices
    long calls[kStageCount + 1] = {};
  };
  struct PassGuard;
  void retire(const Entry& e);
  void compact();

  std::vector<std::shared_ptr<Entry>> entries_;
  std::vector<std::shared_ptr<Entry>> byStage_[kStageCount];
  bool sorted_ = true;
  int depth_ = 0;  // passes running (a callback may run a nested pass)
  int nextId_ = 1;
  std::map<std::pair<std::string, int>, std::pair<double, long>> retired_;  // removed ones' time
};

}  // namespace hemo::system
