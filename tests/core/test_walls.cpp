// Walls: signed distances of the shapes, the frozen layer, bounce-back (a hand-computed
// reflection and its momentum), no particle inside after any step, bad shapes, the
// reverse-Poiseuille driver and the flow profile sampler.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/analysis/flow_profile.hpp"
#include "core/base/error.hpp"
#include "core/forces/external/reverse_poiseuille.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/wall.hpp"
#include "core/walls/wall_contact.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using hemo::Params;
using hemo::forces::DpdCoefficients;
using hemo::system::Simulation;
using namespace hemo::walls;

namespace {
Simulation makeSim(std::vector<double> L, int threads = 1, double dt = 0.01, long long seed = 4) {
  Params p;
  p.set("box", L);
  p.set("dt", dt);
  p.set("seed", double(seed));
  p.set("threads", double(threads));
  return Simulation(p);
}

int addFluid(Simulation& sim, DpdCoefficients c = DpdCoefficients::make(25, 4.5, 1, 1, 1)) {
  int s = sim.addSpecies("fluid", 1);
  sim.dpd().set(s, s, c);
  return s;
}

void fill(Simulation& sim, int s, double density, double kBT) {
  Params f;
  f.set("density", density);
  f.set("kBT", kBT);
  sim.fill(s, f);
}

std::shared_ptr<Wall> addWall(Simulation& sim, ShapePtr shape, int fluid,
                              std::array<double, 3> velocity = {0, 0, 0}) {
  WallSetup w;
  w.shape = std::move(shape);
  w.fluid = fluid;
  w.density = 3;
  w.velocity = velocity;
  w.equilibrate = 200;
  return Wall::add(sim, w);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const hemo::Error& e) {
    return e.what();
  }
  return "";
}

size_t insideCount(const Simulation& sim, const Wall& wall) {
  const auto& p = sim.particles();
  size_t n = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (!sim.species(p.species[i]).frozen && wall.distance(&p.pos[3 * i]) > 0) ++n;
  return n;
}
}  // namespace

TEST_CASE("signed distances of the analytic shapes, by hand") {
  Plane plane({0, 0, 1}, {0, 0, 2});  // fluid above z = 1
  CHECK(plane.distance({5, 5, 3}) == doctest::Approx(-2));
  CHECK(plane.distance({0, 0, 0.5}) == doctest::Approx(0.5));
  Channel channel(1, 2, 8);
  CHECK(channel.distance({0, 5, 0}) == doctest::Approx(-3));
  CHECK(channel.distance({0, 1, 0}) == doctest::Approx(1));
  CHECK(channel.distance({0, 8.5, 0}) == doctest::Approx(0.5));
  Cylinder tube(0, {0, 5, 5}, 3, true);
  CHECK(tube.distance({17, 5, 5}) == doctest::Approx(-3));
  CHECK(tube.distance({1, 5 + 3, 5 + 4}) == doctest::Approx(2));  // r = 5
  Cylinder post(2, {5, 5, 0}, 1, false);
  CHECK(post.distance({5, 5.5, 9}) == doctest::Approx(0.5));
  CHECK(post.distance({8, 5, 9}) == doctest::Approx(-2));
  Sphere ball({1, 2, 3}, 2, false);
  CHECK(ball.distance({1, 2, 3}) == doctest::Approx(2));
  CHECK(ball.distance({1, 2, 7}) == doctest::Approx(-2));
  BoxShape container({0, 0, 0}, {4, 6, 8}, true);
  CHECK(container.distance({1, 3, 4}) == doctest::Approx(-1));  // nearest face x = 0
  CHECK(container.distance({5, 3, 4}) == doctest::Approx(1));   // beyond a face
  CHECK(container.distance({7, 10, 4}) == doctest::Approx(5));  // beyond an edge: 3-4-5
  Union both({std::make_shared<Channel>(2, 1, 9),
              std::make_shared<Cylinder>(2, Point{5, 5, 0}, 1, false)});
  CHECK(both.distance({5, 5, 5}) == doctest::Approx(1));      // inside the post
  CHECK(both.distance({0, 0, 0.5}) == doctest::Approx(0.5));  // inside the lower plate
  CHECK(both.distance({8, 5, 5}) == doctest::Approx(-2));
  // the gradient points into the wall
  Point g = tube.gradient({0, 5, 7.5});
  CHECK(g[2] == within(1, 1e-6));
}

TEST_CASE("a sampled grid reproduces the analytic distance") {
  Cylinder tube(0, {0, 4, 4}, 2.5, true);
  const double h = 0.25;
  std::array<int, 3> n{9, 33, 33};
  std::vector<double> values;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) values.push_back(tube.distance({i * h, j * h, k * h}));
  GridShape grid({0, 0, 0}, n, h, values);
  double worst = 0;
  for (double y = 0.1; y < 8; y += 0.37)
    for (double z = 0.05; z < 8; z += 0.41) {
      const double d = tube.distance({1.1, y, z});
      if (d < -2) continue;  // the kink of |r| on the axis
      worst = std::max(worst, std::fabs(grid.distance({1.1, y, z}) - d));
    }
  CHECK(worst < 0.02);  // trilinear error ~ h^2 / (8 r), r >= 0.5 here
  // beyond the grid the wall goes on
  CHECK(grid.distance({1, -1, 4}) > 2.4);
  CHECK(errorOf([&] {
          GridShape({0, 0, 0}, {2, 2, 2}, 0.5, {1, 2, 3});
        }).find("expected 8 values") != std::string::npos);
}

TEST_CASE(
    "the frozen layer: the fluid's density, one cutoff thick, never moving, no frozen pairs") {
  Simulation sim = makeSim({8, 8, 12});
  int f = addFluid(sim);
  auto wall = addWall(sim, std::make_shared<Channel>(2, 2, 10), f);
  fill(sim, f, 3, 1);
  // layer volume: two plates 1 thick of 8 x 8
  CHECK(double(wall->particleCount()) == within(3 * 2 * 64, 0.08));
  CHECK(sim.species(wall->species()).frozen);
  CHECK(sim.species(wall->species()).name == "wall");
  // the fluid fills the free volume at its density (exactly: the free volume is measured
  // first), none inside the wall
  CHECK(std::fabs(double(sim.count(f)) - 3 * 8 * 8 * 8) <= 2);
  CHECK(insideCount(sim, *wall) == 0);
  // the wall species copies the fluid's interaction
  CHECK(sim.dpd().get(wall->species(), f).a == 25);
  CHECK(!sim.dpd().get(wall->species(), wall->species()).active);
  auto before = sim.positions(wall->species());
  sim.run(50);
  CHECK(sim.positions(wall->species()) == before);
  size_t frozenPairs = 0;
  const auto& p = sim.particles();
  sim.neighborList().forEachPair([&](uint32_t i, uint32_t j) {
    frozenPairs += p.species[i] == wall->species() && p.species[j] == wall->species();
  });
  CHECK(frozenPairs == 0);
  // the temperature counts the fluid only
  CHECK(sim.temperature() == within(sim.temperature(f), 1e-3));

  // a tube of radius 3 and length 6 holds 3 pi 3^2 6 = 508.9 particles at density 3
  Simulation tube = makeSim({6, 10, 10});
  int g = addFluid(tube);
  addWall(tube, std::make_shared<Cylinder>(0, Point{0, 5, 5}, 3, true), g);
  fill(tube, g, 3, 1);
  CHECK(std::fabs(double(tube.count(g)) - 3 * M_PI * 9 * 6) <= 2);
}

TEST_CASE(
    "bounce-back reverses the velocity relative to the wall, by hand, and hands the momentum to "
    "it") {
  Simulation sim = makeSim({6, 6, 10}, 1, 0.2);
  // no forces at all: the particle flies straight until it meets the wall
  int f = addFluid(sim, DpdCoefficients::make(0, 0, 0, 1, 1));
  auto wall = addWall(sim, std::make_shared<Channel>(2, 2, 8), f);
  sim.addParticles(f, {3, 3, 7.9}, {0.5, 0, 1});
  sim.run(1);
  // crosses z = 8 after 0.1 of the 0.2 step, comes back 0.1: x goes 0.05 out and 0.05 back
  auto x = sim.positions(f);
  auto v = sim.velocities(f);
  CHECK(x[0] == doctest::Approx(3));
  CHECK(x[2] == doctest::Approx(7.9));
  CHECK(v[0] == doctest::Approx(-0.5));
  CHECK(v[2] == doctest::Approx(-1));
  CHECK(wall->bounces() == 1);
  // momentum change 2 m v over one step of 0.2
  auto F = wall->meanForce();
  CHECK(F[0] == doctest::Approx(5));
  CHECK(F[2] == doctest::Approx(10));

  // a moving wall: the reflection is relative to its velocity u, v' = 2u - v
  Simulation moving = makeSim({6, 6, 10}, 1, 0.2);
  int g = addFluid(moving, DpdCoefficients::make(0, 0, 0, 1, 1));
  addWall(moving, std::make_shared<Channel>(2, 2, 8), g, {1, 0, 0});
  moving.addParticles(g, {3, 3, 2.1}, {0, 0, -1});
  moving.run(1);
  auto mv = moving.velocities(g);
  auto mx = moving.positions(g);
  CHECK(mv[0] == doctest::Approx(2));
  CHECK(mv[2] == doctest::Approx(1));
  CHECK(mx[0] == doctest::Approx(3 + 0.1 * 2));
  CHECK(mx[2] == doctest::Approx(2.1));
}

TEST_CASE(
    "image velocities: during the forces each wall particle moves as the flow mirrored at its "
    "depth, and is back at the wall velocity after them") {
  // no forces: the fluid keeps the linear profiles it is given, v_x = u + s h at height h above
  // the surface, so the wall particle at depth d must get 2u - (u + s d) = u - s d (to half a
  // depth band, 0.05, times s); a dense ideal gas gives each (cell, band) mean a dozen particles.
  // The particles move only along x, so the profile stays; the second run crosses several
  // neighbour-list rebuilds (particles reordered, the resting wall's cached entries, the moving
  // wall's particles through the cells).
  for (double u : {0.0, 1.0}) {
    CAPTURE(u);
    Simulation sim = makeSim({8, 8, 12}, 1, 0.01);
    int f = addFluid(sim, DpdCoefficients::make(0, 0, 0, 1, 1));
    auto wall = addWall(sim, std::make_shared<Channel>(2, 2, 10), f, {u, 0, 0});
    REQUIRE(wall->images() != nullptr);
    fill(sim, f, 30, 0);
    const double s = 0.4;
    auto x = sim.positions(f);
    std::vector<double> v(x.size(), 0.0);
    for (size_t k = 0; k < x.size() / 3; ++k)
      v[3 * k] = u + s * std::min(x[3 * k + 2] - 2, 10 - x[3 * k + 2]);
    sim.setVelocities(f, v);
    const auto before = sim.positions(wall->species());
    size_t mirrored = 0, inBand = 0, worstOff = 0, fewest = SIZE_MAX;
    double worst = 0;
    sim.addHook(hemo::system::Stage::BeforeForces, 1, [&](Simulation& m) {
      const auto& p = m.particles();
      if (inBand > 0) fewest = std::min(fewest, mirrored);
      mirrored = inBand = 0;
      for (size_t i = 0; i < p.size(); ++i) {
        if (p.species[i] != wall->species()) continue;
        const double d = wall->distance(&p.pos[3 * i]);
        if (d >= 1) continue;
        ++inBand;
        const double* vi = &p.vel[3 * i];
        if (vi[0] == u && vi[1] == 0 && vi[2] == 0) continue;  // an entry not sampled
        ++mirrored;
        const double off = std::fabs(vi[0] - (u - s * d));
        if (off > worst) worst = off;
        worstOff += off > 0.07 * s;
        worstOff += std::fabs(vi[1]) > 1e-12 || std::fabs(vi[2]) > 1e-12;
      }
    });
    sim.run(3);
    sim.setVelocities(f, v);  // the same profile again: a rebuild before the next run
    const long steps = 60;
    sim.run(steps);
    CHECK(inBand > 300);
    CHECK(double(mirrored) > 0.95 * double(inBand));
    CHECK(double(fewest) > 0.95 * double(inBand));
    CHECK(worstOff == 0);
    CHECK(worst < 0.07 * s);
    CHECK(sim.neighborList().buildCount() > 4);
    // between the steps the wall is at rest again (or at u), where it was (or moved on by u t)
    const auto after = sim.positions(wall->species());
    double moved = 0;
    for (size_t k = 0; k < after.size(); ++k) {
      double d = after[k] - before[k] - (k % 3 == 0 ? (3 + steps) * 0.01 * u : 0.0);
      d -= 8 * std::round(d / 8);  // x and y are periodic (8)
      moved = std::max(moved, std::fabs(d));
    }
    CHECK(moved < 1e-12);
    const auto w = sim.velocities(wall->species());
    size_t atRest = 0;
    for (size_t k = 0; k < w.size() / 3; ++k)
      atRest += w[3 * k] == u && w[3 * k + 1] == 0 && w[3 * k + 2] == 0;
    CHECK(atRest == w.size() / 3);
    // the mean the wall keeps, at depth 0.55 near a surface point
    std::array<double, 3> mean{};
    const double probe[3] = {4, 4, 2.3};
    REQUIRE(wall->images()->meanAt(*wall, probe, 0.55, mean));
    CHECK(mean[0] == within(u + s * 0.55, 0.02));
  }

  {
    // a step that stops between the image velocities and their restoring (an error in a
    // callback, caught): the next step's drift does not move the wall
    Simulation sim = makeSim({8, 8, 12}, 1, 0.01);
    int f = addFluid(sim);
    auto wall = addWall(sim, std::make_shared<Channel>(2, 2, 10), f);
    fill(sim, f, 3, 1);
    sim.setBodyForce(f, {0.5, 0, 0});
    sim.run(20);
    const auto before = sim.positions(wall->species());
    int id = sim.addHook(hemo::system::Stage::BeforeForces, 1,
                         [](Simulation&) { throw hemo::Error("a failing callback"); });
    CHECK(errorOf([&] { sim.run(1); }).find("a failing callback") != std::string::npos);
    sim.removeHook(id);
    sim.run(5);
    const auto after = sim.positions(wall->species());
    double moved = 0;
    for (size_t k = 0; k < after.size(); ++k) moved = std::max(moved, std::fabs(after[k] - before[k]));
    CHECK(moved < 1e-12);
    size_t atRest = 0;
    const auto w = sim.velocities(wall->species());
    for (double c : w) atRest += c == 0;
    CHECK(atRest == w.size());
  }

  // a plain frozen layer stays at rest during the forces
  Simulation sim = makeSim({8, 8, 12}, 1, 1e-4);
  int f = addFluid(sim, DpdCoefficients::make(0, 0, 0, 1, 1));
  WallSetup w;
  w.shape = std::make_shared<Channel>(2, 2, 10);
  w.fluid = f;
  w.density = 3;
  w.equilibrate = 200;
  w.imageVelocities = false;
  auto wall = Wall::add(sim, w);
  CHECK(wall->images() == nullptr);
  fill(sim, f, 3, 1);
  size_t moving = 0;
  sim.addHook(hemo::system::Stage::BeforeForces, 1, [&](Simulation& m) {
    const auto& p = m.particles();
    for (size_t i = 0; i < p.size(); ++i)
      if (p.species[i] == wall->species())
        moving += p.vel[3 * i] != 0 || p.vel[3 * i + 1] != 0 || p.vel[3 * i + 2] != 0;
  });
  sim.run(3);
  CHECK(moving == 0);
}

TEST_CASE("no fluid particle is inside any wall shape after any step") {
  struct Case {
    const char* name;
    ShapePtr shape;
  };
  std::vector<Case> cases{
      {"tube", std::make_shared<Cylinder>(0, Point{0, 4.5, 4.5}, 3.3, true)},
      {"post in a channel", std::make_shared<Union>(std::vector<ShapePtr>{
                                std::make_shared<Channel>(2, 1.5, 7.5),
                                std::make_shared<Cylinder>(2, Point{4.5, 4.5, 0}, 1.2, false)})},
      {"sphere obstacle", std::make_shared<Sphere>(Point{4.5, 4.5, 4.5}, 2, false)},
      {"box container",
       std::make_shared<BoxShape>(Point{1.2, 1.2, 1.2}, Point{7.8, 7.8, 7.8}, true)},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    Simulation sim = makeSim({9, 9, 9}, 2);
    int f = addFluid(sim);
    auto wall = addWall(sim, c.shape, f);
    fill(sim, f, 3, 2.0);  // hot, so many particles hit the wall
    size_t worst = 0;
    sim.addHook(hemo::system::Stage::EndOfStep, 1,
                [&](Simulation& s) { worst = std::max(worst, insideCount(s, *wall)); });
    sim.run(300);
    CHECK(worst == 0);
    CHECK(wall->bounces() > 100);
  }
}

TEST_CASE("walls keep the trajectory bitwise the same for 1 and 2 threads") {
  auto make = [](int threads) {
    Simulation sim = makeSim({8, 8, 10}, threads);
    int f = addFluid(sim);
    addWall(sim, std::make_shared<Cylinder>(2, Point{4, 4, 0}, 2.8, true), f);
    fill(sim, f, 3, 1);
    sim.setBodyForce(f, {0, 0, 0.1});
    return sim;
  };
  Simulation a = make(1), b = make(2);
  a.run(150);
  b.run(150);
  CHECK(a.positions(-1) == b.positions(-1));
  CHECK(a.velocities(-1) == b.velocities(-1));
}

TEST_CASE("fluid placed before the wall is removed from inside it") {
  Simulation sim = makeSim({8, 8, 8});
  int f = addFluid(sim);
  fill(sim, f, 3, 1);
  const size_t before = sim.count(f);
  auto wall = addWall(sim, std::make_shared<Channel>(0, 2, 6), f);
  CHECK(insideCount(sim, *wall) == 0);
  CHECK(double(sim.count(f)) == within(before * 0.5, 0.05));
}

TEST_CASE("the wall contact: the WCA of the distance from the surface, by hand and as -dU/dd") {
  // a channel along z with its fluid region 2 < z < 8; particles of a species with no pair
  // forces at heights h above the lower surface (and one below the upper), nothing else moving
  Simulation sim = makeSim({6, 6, 10}, 1, 1e-3);
  const int fluid = addFluid(sim);
  auto wall = addWall(sim, std::make_shared<Channel>(2, 2, 8), fluid);
  const int vertex = sim.addSpecies("vertex", 1);
  const double eps = 2, sigma = 0.3, reach = std::pow(2.0, 1.0 / 6.0) * sigma;
  const std::vector<double> heights = {0.1, 0.2, 0.28, 0.33, 0.5};
  std::vector<double> x;
  for (size_t k = 0; k < heights.size(); ++k)
    x.insert(x.end(), {1.0 + k, 1.0 + 0.5 * k, 2 + heights[k]});
  x.insert(x.end(), {3.0, 5.0, 8 - 0.25});  // near the upper surface: pushed down
  sim.addParticles(vertex, x, std::vector<double>(x.size(), 0.0));
  auto contact = WallContact::add(sim, wall, vertex, eps, sigma);
  CHECK(contact->reach() == doctest::Approx(reach));
  // U(d) = 4 eps [(sigma/d)^12 - (sigma/d)^6] + eps within the reach, held at sigma / 2
  auto U = [&](double d) {
    if (d >= reach) return 0.0;
    const double q6 = std::pow(sigma / d, 6);
    return 4 * eps * (q6 * q6 - q6) + eps;
  };
  auto F = [&](double d) {  // -dU/dd by hand
    if (d >= reach) return 0.0;
    d = std::max(d, 0.5 * sigma);
    return 24 * eps / d * (2 * std::pow(sigma / d, 12) - std::pow(sigma / d, 6));
  };
  sim.prepare();
  const auto& p = sim.particles();
  double expectedEnergy = U(0.25);  // the particle near the upper surface
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.species[i] != vertex) continue;
    const double z = p.pos[3 * i + 2];
    const bool upper = z > 5;
    const double h = upper ? 8 - z : z - 2;
    INFO("height ", h);
    CHECK(p.force[3 * i] == doctest::Approx(0).epsilon(1e-9).scale(1));
    CHECK(p.force[3 * i + 1] == doctest::Approx(0).epsilon(1e-9).scale(1));
    CHECK(p.force[3 * i + 2] == doctest::Approx(upper ? -F(h) : F(h)).epsilon(1e-6));
    if (!upper && h > 0.5 * sigma) {
      expectedEnergy += U(h);
      // the force is -dU/dd: a central difference of the hand energy
      const double dd = 1e-6;
      CHECK(F(h) == doctest::Approx(-(U(h + dd) - U(h - dd)) / (2 * dd)).epsilon(1e-5));
    }
  }
  // below sigma / 2 (the particle at 0.1) the force and the energy are those at sigma / 2
  expectedEnergy += U(0.5 * sigma);
  CHECK(F(0.33) > 0);
  CHECK(F(0.5) == 0);
  // the energy sums the contacts, over what the same set-up without the contact has
  double without = 0;
  {
    Simulation bare = makeSim({6, 6, 10}, 1, 1e-3);
    const int f2 = addFluid(bare);
    addWall(bare, std::make_shared<Channel>(2, 2, 8), f2);
    bare.addParticles(bare.addSpecies("vertex", 1), x, std::vector<double>(x.size(), 0.0));
    bare.prepare();
    without = bare.potentialEnergy();
  }
  CHECK(sim.potentialEnergy() - without == doctest::Approx(expectedEnergy).epsilon(1e-9));

  // bad input: a wall species, a non-positive sigma, an unknown species
  CHECK(errorOf([&] {
          WallContact::add(sim, wall, wall->species(), eps, sigma);
        }).find("is a wall's") != std::string::npos);
  CHECK(errorOf([&] {
          WallContact::add(sim, wall, vertex, eps, -1);
        }).find("sigma must be a positive") != std::string::npos);
  CHECK(errorOf([&] {
          WallContact::add(sim, wall, 99, eps, sigma);
        }).find("no species number 99") != std::string::npos);
}

TEST_CASE("the wall contact holds a particle pressed on the wall where the forces balance") {
  // a particle pushed down by a constant body force g comes to rest (a drag damps it) where
  // F(d) = g, found by bisection of the hand force, however close the bounce-back would let it go
  Simulation sim = makeSim({6, 6, 10}, 1, 1e-3);
  const int fluid = addFluid(sim);
  auto wall = addWall(sim, std::make_shared<Channel>(2, 2, 8), fluid);
  const int vertex = sim.addSpecies("vertex", 1);
  const double eps = 1, sigma = 0.3, g = 40;
  sim.addParticles(vertex, {3, 3, 2.6}, {0, 0, 0});
  WallContact::add(sim, wall, vertex, eps, sigma);
  sim.setBodyForce(vertex, {0, 0, -g});
  // a viscous drag, so that it settles: v <- v exp(-dt / tau) each step
  sim.addHook(hemo::system::Stage::EndOfStep, 1, [&](Simulation& m) {
    auto& q = m.particles();
    for (size_t i = 0; i < q.size(); ++i)
      if (q.species[i] == vertex)
        for (int a = 0; a < 3; ++a) q.vel[3 * i + a] *= 0.98;
  });
  sim.run(6000);
  // the wall takes the opposite of the contact force: at rest, the particle's weight
  wall->resetForce();
  sim.run(100);
  CHECK(wall->meanForce()[2] == doctest::Approx(-g).epsilon(1e-6));
  auto F = [&](double d) {
    return 24 * eps / d * (2 * std::pow(sigma / d, 12) - std::pow(sigma / d, 6));
  };
  double lo = 0.5 * sigma, hi = std::pow(2.0, 1.0 / 6.0) * sigma;
  for (int k = 0; k < 60; ++k) ((F(0.5 * (lo + hi)) > g) ? lo : hi) = 0.5 * (lo + hi);
  const auto& p = sim.particles();
  for (size_t i = 0; i < p.size(); ++i)
    if (p.species[i] == vertex) CHECK(p.pos[3 * i + 2] - 2 == doctest::Approx(lo).epsilon(1e-6));
}

TEST_CASE("bad walls are clear errors") {
  Simulation sim = makeSim({8, 8, 8});
  int f = addFluid(sim);
  CHECK(errorOf([&] {
          addWall(sim, std::make_shared<Cylinder>(0, Point{0, 4, 4}, 4.5, true), f);
        }).find("needs the box to be at least") != std::string::npos);
  CHECK(errorOf([&] {
          addWall(sim, std::make_shared<BoxShape>(Point{-1, -1, -1}, Point{9, 9, 9}, false), f);
        }).find("leaves no fluid") != std::string::npos);
  CHECK(errorOf([&] {
          addWall(sim, std::make_shared<Plane>(Point{0, 0, -3}, Point{0, 0, 1}), f);
        }).find("does not reach into the box") != std::string::npos);
  CHECK(errorOf([&] {
          addWall(sim, std::make_shared<Channel>(2, 2, 6), f, {0, 0, 1});
        }).find("only along its own surface") != std::string::npos);
  CHECK(errorOf([] { Channel(2, 5, 5); }).find("no fluid") != std::string::npos);
  CHECK(errorOf([] {
          Cylinder(1, {0, 0, 0}, -1, true);
        }).find("radius must be > 0") != std::string::npos);
  Simulation bare = makeSim({8, 8, 8});
  int g = bare.addSpecies("fluid", 1);
  CHECK(errorOf([&] {
          addWall(bare, std::make_shared<Channel>(2, 2, 6), g);
        }).find("no dpd interaction") != std::string::npos);
  // nothing was half-added by the failed calls
  CHECK(sim.speciesCount() == 1);
}

TEST_CASE("the reverse-Poiseuille driver pushes the two halves opposite ways") {
  Simulation sim = makeSim({4, 4, 10});
  int f = addFluid(sim, DpdCoefficients::make(0, 0, 0, 1, 1));
  sim.addParticles(f, {1, 1, 2, 1, 1, 7, 1, 1, -1}, {0, 0, 0, 0, 0, 0, 0, 0, 0});
  sim.addForce(std::make_unique<hemo::forces::ReversePoiseuille>(f, 0.3, 0, 2));
  sim.prepare();
  const auto& p = sim.particles();
  for (size_t i = 0; i < p.size(); ++i) {
    double z = p.pos[3 * i + 2];  // -1 wraps to 9: upper half
    CHECK(p.force[3 * i] == doctest::Approx(z < 5 ? 0.3 : -0.3));
  }
}

TEST_CASE("the profile sampler bins density and velocity, planar and radial") {
  Simulation sim = makeSim({4, 5, 10});
  int f = addFluid(sim, DpdCoefficients::make(0, 0, 0, 1, 1));
  // two particles in bin 0 of z (width 2), one in bin 3
  sim.addParticles(f, {1, 1, 0.5, 2, 2, 1.5, 1, 1, 7.2}, {1, 0, 0, 3, 0, 0, -1, 2, 0});
  hemo::analysis::FlowProfile::Setup s;
  s.species = f;
  s.axis = 2;
  s.bins = 5;
  hemo::analysis::FlowProfile planar(sim, s);
  planar.sample(sim);
  planar.sample(sim);
  auto r = planar.result();
  CHECK(r.position[0] == doctest::Approx(1));
  CHECK(r.density[0] == doctest::Approx(2 / (2.0 * 4 * 5)));
  CHECK(r.velocity[0][0] == doctest::Approx(2));
  CHECK(r.velocity[0][3] == doctest::Approx(-1));
  CHECK(r.velocity[1][3] == doctest::Approx(2));
  CHECK(r.density[1] == 0);
  CHECK(r.count[3] == doctest::Approx(1));

  hemo::analysis::FlowProfile::Setup t;
  t.species = f;
  t.axis = 2;
  t.radial = true;
  t.center = {2, 2.5, 0};
  t.upper = 2;
  t.bins = 2;
  hemo::analysis::FlowProfile radial(sim, t);
  radial.sample(sim);
  auto q = radial.result();
  // distances from (2, 2.5): 1.80, 0.5, 1.80
  CHECK(q.count[0] == doctest::Approx(1));
  CHECK(q.count[1] == doctest::Approx(2));
  CHECK(q.density[0] == doctest::Approx(1 / (M_PI * 1 * 10)));
  CHECK(q.velocity[0][0] == doctest::Approx(3));
  CHECK(q.velocity[1][1] == doctest::Approx(1));
}
