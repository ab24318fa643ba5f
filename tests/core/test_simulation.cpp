// The run loop: momentum conservation, reproducibility, stages and blow-up detection.
#include <doctest/doctest.h>

#include <atomic>
#include <climits>
#include <cmath>
#include <functional>
#include <memory>

#include "core/base/error.hpp"
#include "core/system/simulation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using hemo::Params;
using hemo::forces::DpdCoefficients;
using hemo::system::Simulation;
using hemo::system::Stage;

namespace {
Simulation grootWarren(double L, int threads, long long seed, double lambda = 0.5) {
  Params p;
  p.set("box", std::vector<double>{L, L, L});
  p.set("dt", 0.01);
  p.set("seed", double(seed));
  p.set("threads", double(threads));
  p.set("lambda", lambda);
  Simulation sim(p);
  int w = sim.addSpecies("water", 1);
  Params fill;
  fill.set("density", 3.0);
  fill.set("kBT", 1.0);
  sim.fill(w, fill);
  sim.dpd().set(w, w, DpdCoefficients::make(25, 4.5, 1, 1, 1));
  return sim;
}
}  // namespace

TEST_CASE("total momentum is conserved to round-off") {
  Simulation sim = grootWarren(8, 2, 3);
  auto p0 = sim.momentum();
  for (double c : p0) CHECK(std::abs(c) < 1e-10);
  sim.run(300);
  auto p1 = sim.momentum();
  // 1536 particles with |p| ~ 1 each: round-off of a sum of forces is ~1e-12 per step
  for (int a = 0; a < 3; ++a) CHECK(std::abs(p1[a] - p0[a]) < 1e-9);
  CHECK(sim.step() == 300);
  CHECK(sim.time() == doctest::Approx(3.0));
}

TEST_CASE("the same seed gives a bitwise identical trajectory, for 1 and 2 threads alike") {
  Simulation a = grootWarren(7, 2, 5), b = grootWarren(7, 2, 5), c = grootWarren(7, 1, 5);
  a.run(200);
  b.run(200);
  c.run(200);
  CHECK(a.positions(-1) == b.positions(-1));
  CHECK(a.velocities(-1) == b.velocities(-1));
  // the slab order of the force sums depends on the box only, not on the thread count
  CHECK(a.positions(-1) == c.positions(-1));
  CHECK(a.velocities(-1) == c.velocities(-1));
  Simulation d = grootWarren(7, 2, 6);
  d.run(200);
  CHECK(a.positions(-1) != d.positions(-1));
}

TEST_CASE("a run in pieces equals one run") {
  Simulation a = grootWarren(6, 2, 9), b = grootWarren(6, 2, 9);
  a.run(100);
  b.run(40);
  b.run(60);
  CHECK(a.positions(-1) == b.positions(-1));
}

TEST_CASE("hooks run at their stage and period, and can remove themselves") {
  Simulation sim = grootWarren(5, 1, 1);
  std::vector<long> seen;
  int calls = 0;
  sim.addHook(Stage::EndOfStep, 10, [&](Simulation& s) { seen.push_back(s.step()); });
  int id = 0;
  id = sim.addHook(Stage::BeforeForces, 1, [&](Simulation& s) {
    if (++calls == 3) s.removeHook(id);
  });
  sim.run(35);
  CHECK(seen == std::vector<long>{10, 20, 30});
  CHECK(calls == 3);
  CHECK_THROWS_WITH_AS(sim.addHook(Stage::EndOfStep, 0, [](Simulation&) {}),
                       doctest::Contains("positive"), hemo::Error);
}

TEST_CASE("an exception in a hook ends the run at that step") {
  Simulation sim = grootWarren(5, 1, 1);
  sim.addHook(Stage::EndOfStep, 5, [](Simulation& s) {
    if (s.step() == 15) throw hemo::Error("stop here");
  });
  CHECK_THROWS_WITH_AS(sim.run(100), "stop here", hemo::Error);
  CHECK(sim.step() == 15);
  sim.run(5);  // the simulation is still usable
  CHECK(sim.step() == 20);
}

TEST_CASE("a measurement in a before_forces hook after an invalidation counts no force twice") {
  // the hook invalidates the state (as driver:set_force does) and then measures (sim:pressure
  // evaluates the forces then): the step's own evaluation must start afresh from the body
  // forces, not add to what the measurement left in the force array. The twin only
  // invalidates: the same rebuilds, the same order, so the same trajectory to the last bit.
  Simulation measured = grootWarren(5, 1, 3), twin = grootWarren(5, 1, 3);
  for (Simulation* sim : {&measured, &twin}) {
    sim->setBodyForce(0, {0.2, 0, 0});
    sim->run(20);
  }
  measured.addHook(Stage::BeforeForces, 1, [](Simulation& s) {
    s.invalidate();
    s.prepare();
  });
  twin.addHook(Stage::BeforeForces, 1, [](Simulation& s) { s.invalidate(); });
  measured.run(5);
  twin.run(5);
  CHECK(measured.particles().pos == twin.particles().pos);
  CHECK(measured.particles().vel == twin.particles().vel);
  CHECK(measured.particles().force == twin.particles().force);
}

TEST_CASE("an interrupt stops the run with the simulation intact") {
  Simulation sim = grootWarren(5, 1, 1);
  std::atomic<bool> stop{false};
  sim.addHook(Stage::EndOfStep, 1, [&](Simulation& s) {
    if (s.step() == 7) stop = true;
  });
  Simulation::RunControl control;
  control.interrupt = &stop;
  CHECK_THROWS_AS(sim.run(50, control), hemo::Interrupted);
  CHECK(sim.step() == 7);
}

TEST_CASE("a blow-up names the step, the particle and its species") {
  Simulation sim = grootWarren(5, 1, 1);
  sim.run(2);
  auto v = sim.velocities(-1);
  v[3 * 42] = 1e6;  // particle id 42
  sim.setVelocities(-1, v);
  CHECK_THROWS_WITH_AS(sim.run(10),
                       doctest::Contains("step 3: particle 42 (species 'water') has a runaway"),
                       hemo::Error);
}

TEST_CASE("modified velocity-Verlet with lambda = 0.65 runs and conserves momentum") {
  Simulation sim = grootWarren(6, 2, 2, 0.65);
  sim.run(200);
  auto p = sim.momentum();
  for (double c : p) CHECK(std::abs(c) < 1e-9);
  CHECK(sim.temperature() == within(1.0, 0.1));
}

TEST_CASE("a constant body force accelerates the centre of mass as F t / m") {
  Params p;
  p.set("box", std::vector<double>{6, 6, 6});
  p.set("threads", 1.0);
  Simulation sim(p);
  int w = sim.addSpecies("w", 2.0);
  Params fill;
  fill.set("count", 300.0);
  fill.set("kBT", 1.0);
  sim.fill(w, fill);
  sim.dpd().set(w, w, DpdCoefficients::make(25, 4.5, 1, 1, 1));
  sim.setBodyForce(w, {0.1, 0, -0.05});
  sim.run(100);
  auto m = sim.momentum();
  // total momentum grows by N F t exactly (pair forces cancel)
  CHECK(m[0] == within(300 * 0.1 * 1.0, 1e-9));
  CHECK(m[2] == within(-300 * 0.05 * 1.0, 1e-9));
}

TEST_CASE("set-up errors are clear") {
  Params bad;
  bad.set("box", std::vector<double>{5, -1, 5});
  CHECK_THROWS_WITH_AS(Simulation{bad}, doctest::Contains("along y must be a positive"), hemo::Error);
  // a skin of half the box or more would list every pair (it once ran out of memory inside the
  // list's parallel build and ended the process)
  Params wide;
  wide.set("box", std::vector<double>{17.6, 17.6, 17.6});
  wide.set("skin", 300.0);
  CHECK_THROWS_WITH_AS(Simulation{wide},
                       doctest::Contains("skin 300 is half the box's shortest side (17.6)"),
                       hemo::Error);
  Params ok;
  ok.set("box", std::vector<double>{5, 5, 5});
  Simulation sim(ok);
  CHECK_THROWS_WITH_AS(sim.addSpecies("w", -1), doctest::Contains("mass"), hemo::Error);
  int w = sim.addSpecies("w", 1);
  CHECK_THROWS_WITH_AS(sim.addSpecies("w", 1), doctest::Contains("exists"), hemo::Error);
  Params f;
  f.set("count", -3.0);
  f.set("kBT", 1.0);
  CHECK_THROWS_WITH_AS(sim.fill(w, f), doctest::Contains("count must not be negative"), hemo::Error);
  CHECK_THROWS_WITH_AS(sim.run(-1), doctest::Contains("must not be negative"), hemo::Error);
}

TEST_CASE("particles added by an end_of_step hook join the run; mid-step additions are refused") {
  Simulation sim = grootWarren(5, 2, 3);
  const size_t n0 = sim.count();
  int extra = sim.addSpecies("tracer", 2.0);
  sim.addHook(Stage::EndOfStep, 10, [&](Simulation& s) {
    if (s.step() == 10) s.addParticles(extra, {1, 1, 1, 2, 2, 2}, {0.1, 0, 0, -0.1, 0, 0});
  });
  sim.run(30);
  CHECK(sim.count() == n0 + 2);
  CHECK(sim.count(extra) == 2);
  auto x = sim.positions(extra);
  CHECK(x[0] != doctest::Approx(1.0));  // it moved: it was integrated
  sim.addHook(Stage::BeforeForces, 1, [&](Simulation& s) { s.addSpecies("late", 1); });
  CHECK_THROWS_WITH_AS(sim.run(5), doctest::Contains("not allowed in the middle of a step"),
                       hemo::Error);
}

TEST_CASE("the four species flags act one by one") {
  Params p("test");
  p.set("box", std::vector<double>{6, 6, 6});
  p.set("threads", 1.0);
  Simulation sim(p);
  const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1);
  sim.dpd().set(a, a, DpdCoefficients::make(25, 4.5, 1, 1, 1));
  sim.dpd().set(a, b, DpdCoefficients::make(25, 4.5, 1, 1, 1));
  sim.dpd().set(b, b, DpdCoefficients::make(25, 4.5, 1, 1, 1));
  // two b particles 0.5 apart, one a far away
  sim.addParticles(b, {1, 1, 1, 1.5, 1, 1}, {0.1, 0, 0, -0.1, 0, 0});
  sim.addParticles(a, {4, 4, 4}, {0, 0.3, 0});
  // b not integrated but paired among themselves: it keeps its velocity, its pair is listed
  sim.setSpeciesFlags(b, false, true, true, true);
  sim.run(3);
  CHECK(sim.neighborList().pairCount() >= 1);
  const auto v = sim.velocities(b);
  CHECK(v[0] == 0.1);
  CHECK(v[3] == -0.1);
  // b not counted: the temperature and momentum are a's alone (3N dof: momentum not conserved)
  sim.setSpeciesFlags(b, false, true, false, true);
  CHECK(sim.temperature() == doctest::Approx(sim.temperature(a)));
  CHECK(sim.momentum()[0] == doctest::Approx(sim.momentum(a)[0]));
  // b not paired among themselves: the b-b pair goes from the list
  sim.setSpeciesFlags(b, false, false, false, true);
  sim.prepare();
  size_t bb = 0;
  sim.neighborList().forEachPair([&](uint32_t i, uint32_t j) {
    bb += sim.particles().species[i] == b && sim.particles().species[j] == b;
  });
  CHECK(bb == 0);
  CHECK(!sim.species(b).frozen);
  sim.setSpeciesFlags(b, false, false, false, false);  // all four off: a wall species
  CHECK(sim.species(b).frozen);
  CHECK_THROWS_WITH_AS(sim.setSpeciesFlags(7, true, true, true, true), doctest::Contains("no species"), hemo::Error);
}

TEST_CASE("wrapping and binning hold for any coordinate, without overflow") {
  hemo::system::Box box({10, 10, 10}, {true, true, false});
  double x = 1e300;
  int image = 0;
  box.wrap(0, x, image);  // too far out to count images: folded into the box all the same
  CHECK(x >= 0);
  CHECK(x < 10);
  x = 25;
  image = 2147483646;
  box.wrap(0, x, image);  // the image count saturates instead of overflowing
  CHECK(x == doctest::Approx(5));
  CHECK(image == 2147483647);
  x = -15;
  image = 0;
  box.wrap(1, x, image);
  CHECK(x == doctest::Approx(5));
  CHECK(image == -2);
  x = NAN;
  box.wrap(0, x, image);  // left for the blow-up watch
  CHECK(std::isnan(x));
  CHECK(hemo::system::Box::cellIndex(1e300, 1, 5) == 4);
  CHECK(hemo::system::Box::cellIndex(-1e300, 1, 5) == 0);
  CHECK(hemo::system::Box::cellIndex(NAN, 1, 5) == 0);
  CHECK(hemo::system::Box::cellIndex(2.5, 1, 5) == 2);
  CHECK(box.acceptable(0, -3e6));
  CHECK_FALSE(box.acceptable(0, 2e7));
  CHECK_FALSE(box.acceptable(2, 10.5));  // bounded axis
  CHECK_FALSE(box.acceptable(1, INFINITY));
}

namespace {
// A run of `steps` in which a hook at `stage` throws once, in the first step from `from` on that
// `when` accepts; returns the step the error left the simulation at.
long failOnce(Simulation& sim, Stage stage, long from, long steps,
              std::function<bool(const Simulation&, long long builds)> when) {
  // the hooks stay with the simulation after this returns: their state is shared, not local
  struct State {
    bool thrown = false;
    long long builds = 0;
  };
  auto state = std::make_shared<State>();
  state->builds = sim.neighborList().buildCount();
  sim.addHook(Stage::EndOfStep, 1,
              [state](Simulation& s) { state->builds = s.neighborList().buildCount(); });
  sim.addHook(stage, 1, [state, from, when](Simulation& s) {
    if (!state->thrown && s.step() >= from && when(s, state->builds)) {
      state->thrown = true;
      throw hemo::Error("a failing callback");
    }
  });
  long at = -1;
  try {
    sim.run(steps);
  } catch (const hemo::Error& e) {
    CHECK(std::string(e.what()).find("a failing callback") != std::string::npos);
    at = sim.step();
  }
  REQUIRE(state->thrown);
  return at;
}
}  // namespace

TEST_CASE(
    "a step that fails part-way is undone, and going on gives the uninterrupted run bitwise") {
  Simulation reference = grootWarren(6, 2, 7, 0.65);
  std::vector<std::vector<double>> x{{}}, v{{}};
  for (int k = 1; k <= 40; ++k) {
    reference.run(1);
    x.push_back(reference.positions(-1, true));
    v.push_back(reference.velocities(-1));
  }
  auto any = [](const Simulation&, long long) { return true; };
  // a step that re-sorts the particles (its neighbour list is rebuilt after the drift)
  auto resorting = [](const Simulation& s, long long builds) {
    return s.neighborList().buildCount() != builds;
  };
  for (Stage stage : {Stage::BeforeForces, Stage::AfterForces}) {
    for (int kind = 0; kind < 2; ++kind) {
      if (stage == Stage::BeforeForces && kind == 1)
        continue;  // the rebuild comes after before_forces
      CAPTURE(static_cast<int>(stage));
      CAPTURE(kind);
      Simulation sim = grootWarren(6, 2, 7, 0.65);
      const long at =
          failOnce(sim, stage, 10, 40, kind == 0 ? std::function(any) : std::function(resorting));
      REQUIRE(at >= 10);
      REQUIRE(at < 40);
      // exactly as it was before the failed step
      CHECK(sim.positions(-1, true) == x[at]);
      CHECK(sim.velocities(-1) == v[at]);
      sim.run(40 - at);
      CHECK(sim.step() == 40);
      CHECK(sim.positions(-1, true) == x[40]);
      CHECK(sim.velocities(-1) == v[40]);
    }
  }
}

TEST_CASE("a blow-up leaves the simulation at the last good step") {
  Simulation reference = grootWarren(5, 1, 1);
  reference.run(5);
  Simulation sim = grootWarren(5, 1, 1);
  // a force gone wild in step 6 (a hook writes it straight into the force array)
  sim.addHook(Stage::AfterForces, 1, [](Simulation& s) {
    if (s.step() == 5) s.particles().force[3 * 42] = 1e9;
  });
  CHECK_THROWS_WITH_AS(sim.run(10), doctest::Contains("back at step 5, the last good one"),
                       hemo::BlowUp);
  CHECK(sim.step() == 5);
  CHECK(sim.positions(-1, true) == reference.positions(-1, true));
  CHECK(sim.velocities(-1) == reference.velocities(-1));
}
