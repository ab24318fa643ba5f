// Components: the order within a stage is the declared one whatever the order of addition,
// periods, removal during a pass, rebuild notices, timings, and a component's own checkpoint
// state restored so that the run continues bitwise.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/base/error.hpp"
#include "core/io/checkpoint.hpp"
#include "core/system/simulation.hpp"

using hemo::Params;
using hemo::system::Component;
using hemo::system::Simulation;
using hemo::system::Stage;

namespace {

Simulation fluid(int threads = 1) {
  Params p("test");
  p.set("box", std::vector<double>{5, 5, 5});
  p.set("seed", 11.0);
  p.set("threads", double(threads));
  Simulation sim(p);
  const int w = sim.addSpecies("water", 1);
  Params f("fill");
  f.set("density", 3.0);
  f.set("kBT", 1.0);
  sim.fill(w, f);
  sim.dpd().set(w, w, hemo::forces::DpdCoefficients::make(25, 4.5, 1, 1, 1));
  return sim;
}

// Writes its name into a log at each of its stages.
class Recorder : public Component {
 public:
  Recorder(std::string name, std::vector<Slot> slots, std::vector<std::string>& log, long every = 1)
      : name_(std::move(name)), slots_(std::move(slots)), log_(log), every_(every) {}
  std::string name() const override { return name_; }
  std::vector<Slot> slots() const override { return slots_; }
  long every() const override { return every_; }
  void act(Stage stage, Simulation& sim) override {
    log_.push_back(name_ + "@" + hemo::system::stageName(stage) + ":" + std::to_string(sim.step()));
  }
  void afterRebuild(Simulation&) override { ++rebuilds; }
  int rebuilds = 0;

 private:
  std::string name_;
  std::vector<Slot> slots_;
  std::vector<std::string>& log_;
  long every_;
};

// A random walk of one number kept as its own state: a restart must bring it back.
class Walker : public Component {
 public:
  std::string name() const override { return "walker"; }
  std::vector<Slot> slots() const override { return {{Stage::EndOfStep, 200}}; }
  void act(Stage, Simulation& sim) override {
    value += sim.particles().vel[0];
    ++count;
  }
  SavedState checkpointState() const override { return {{count}, {value}}; }
  std::string checkpointSignature() const override { return "walker v1"; }
  void checkCheckpointState(const SavedState& s) const override {
    if (s.integers.size() != 1 || s.reals.size() != 1) hemo::fail("walker: malformed state");
  }
  void restoreCheckpointState(Simulation&, const SavedState& s) override {
    count = s.integers[0];
    value = s.reals[0];
  }
  double value = 0;
  int64_t count = 0;
};

}  // namespace

TEST_CASE("components run by their order within a stage, not by when they were added") {
  Simulation sim = fluid();
  std::vector<std::string> log;
  // added late-first: the orders decide
  sim.addComponent(std::make_shared<Recorder>(
      "late", std::vector<Component::Slot>{{Stage::EndOfStep, 900}, {Stage::BeforeForces, 50}},
      log));
  sim.addComponent(std::make_shared<Recorder>(
      "early", std::vector<Component::Slot>{{Stage::EndOfStep, 100}}, log));
  sim.addComponent(std::make_shared<Recorder>(
      "tie", std::vector<Component::Slot>{{Stage::EndOfStep, 100}}, log));
  sim.addHook(Stage::AfterForces, 1, [&](Simulation& s) {
    log.push_back("hook@after_forces:" + std::to_string(s.step()));
  });
  sim.run(1);
  CHECK(log == std::vector<std::string>{"late@before_forces:0", "hook@after_forces:0",
                                        "early@end_of_step:1", "tie@end_of_step:1",
                                        "late@end_of_step:1"});
}

TEST_CASE("periods, removal during a pass, rebuild notices") {
  Simulation sim = fluid();
  std::vector<std::string> log;
  auto every3 = std::make_shared<Recorder>(
      "three", std::vector<Component::Slot>{{Stage::EndOfStep, 10}}, log, 3);
  sim.addComponent(every3);
  int victim = 0;
  sim.addHook(
      Stage::EndOfStep, 1,
      [&](Simulation& s) {
        if (s.step() == 4) CHECK(s.removeComponent(victim));
      },
      5);
  victim = sim.addComponent(std::make_shared<Recorder>(
      "victim", std::vector<Component::Slot>{{Stage::EndOfStep, 20}}, log));
  sim.run(7);
  // victim acted at 1..3 and not at 4 (removed earlier in the same pass)
  CHECK(log == std::vector<std::string>{"victim@end_of_step:1", "victim@end_of_step:2",
                                        "three@end_of_step:3", "victim@end_of_step:3",
                                        "three@end_of_step:6"});
  CHECK(!sim.removeComponent(victim));
  CHECK(every3->rebuilds == sim.neighborList().buildCount());
  CHECK(every3->rebuilds > 0);
}

TEST_CASE("timings: every part of the step is timed, and a reset clears them") {
  Simulation sim = fluid();
  std::vector<std::string> log;
  sim.addComponent(std::make_shared<Recorder>(
      "rec", std::vector<Component::Slot>{{Stage::EndOfStep, 10}}, log, 2));
  sim.run(10);
  auto find = [&](const std::string& name, const std::string& stage) {
    for (const auto& t : sim.timings())
      if (t.name == name && t.stage == stage) return t;
    return hemo::system::TimingRecord{};
  };
  CHECK(find("dpd", "forces").calls >= 10);
  CHECK(find("dpd", "forces").seconds > 0);
  CHECK(find("integrator", "integrate").calls == 20);  // two halves a step
  CHECK(find("neighbor_list", "rebuild").calls == sim.neighborList().buildCount());
  CHECK(find("rec", "end_of_step").calls == 5);
  sim.resetTimings();
  CHECK(sim.timings().empty());
}

TEST_CASE(
    "a component's own state goes into the checkpoint and the continuation is bitwise the same") {
  const auto path =
      (std::filesystem::temp_directory_path() / "hemodpd_test_components.h5").string();
  Simulation a = fluid(2);
  auto wa = std::make_shared<Walker>();
  a.addComponent(wa);
  a.run(30);
  hemo::io::writeCheckpoint(path, a);
  a.run(20);

  Simulation b = fluid(1);
  auto wb = std::make_shared<Walker>();
  b.addComponent(wb);
  hemo::io::readCheckpoint(path, b);
  CHECK(wb->count == 30);
  b.run(20);
  CHECK(wb->count == 50);
  CHECK(wb->value == wa->value);
  CHECK(b.positions(-1) == a.positions(-1));

  // a set-up without the component cannot take the file; nor one with a different component
  Simulation c = fluid(1);
  CHECK_THROWS_WITH_AS(hemo::io::readCheckpoint(path, c), doctest::Contains("components"),
                       hemo::Error);
  std::filesystem::remove(path);
}

TEST_CASE("a boundary cannot be removed; a hook's id removes it once") {
  Simulation sim = fluid();
  struct Fence : hemo::system::Boundary {
    std::string name() const override { return "fence"; }
    void afterDrift(Simulation&, Drift&) override {}
    void afterRebuild(Simulation&) override {}
    bool excludes(int, const double*) const override { return false; }
  };
  sim.addBoundary(std::make_shared<Fence>());
  const auto all = sim.components();
  REQUIRE(all.size() == 1);
  // the boundary's id is the first one given out
  CHECK_THROWS_WITH_AS(sim.removeComponent(1),
                       doctest::Contains("'fence' is a wall or bounce-back"), hemo::Error);
  const int id = sim.addHook(Stage::EndOfStep, 1, [](Simulation&) {});
  CHECK(sim.removeHook(id));
  CHECK(!sim.removeHook(id));
  sim.run(2);
}
