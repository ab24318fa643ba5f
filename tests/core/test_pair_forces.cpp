// The pair-force registry and the contact force: force against -dU/dr, zero beyond its range,
// only between the species it is given, never within one cell unless asked; the wall copy.
#include <doctest/doctest.h>

#include <cmath>

#include "core/base/error.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/forces/pair/contact.hpp"
#include "core/forces/pair/pair_registry.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"
#include "tests/pair_separation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using hemo::Params;
using hemo::forces::ContactCoefficients;
using hemo::system::Simulation;

namespace {

Simulation makeBox(double side = 10) {
  Params p("test");
  p.set("box", std::vector<double>{side, side, side});
  p.set("threads", 1.0);
  return Simulation(p);
}

Params contactParams(double epsilon, double sigma) {
  Params p("contact");
  p.set("epsilon", epsilon);
  p.set("sigma", sigma);
  return p;
}

}  // namespace

TEST_CASE("the registry lists dpd and contact; an unknown kind names the known ones") {
  const auto& entries = hemo::forces::pairForceRegistry();
  REQUIRE(entries.size() >= 2);
  CHECK(std::string(entries[0].name) == "dpd");
  CHECK(std::string(hemo::forces::pairForceEntry("contact").name) == "contact");
  CHECK_THROWS_WITH_AS(hemo::forces::pairForceEntry("lj"), doctest::Contains("known: dpd, contact"),
                       hemo::Error);
  Simulation sim = makeBox();
  sim.addSpecies("a", 1);
  CHECK(sim.findPairForce("contact") == nullptr);
  CHECK(sim.pairForce("contact").name() == "contact");
  CHECK(&sim.pairForce("contact") == sim.findPairForce("contact"));
  CHECK(sim.pairForces().size() == 1);
}

TEST_CASE("contact: U and F by hand, F = -dU/dr, continuous at the cutoff") {
  const auto c = ContactCoefficients::make(2.0, 0.5);
  CHECK(c.rc == doctest::Approx(0.5 * std::pow(2.0, 1.0 / 6.0)));
  // at r = sigma: U = eps (4 (1 - 1) + 1), F = 24 eps (2 - 1) / sigma
  CHECK(c.energy(0.5) == doctest::Approx(2.0));
  CHECK(c.force(0.5) == doctest::Approx(24 * 2.0 / 0.5));
  CHECK(c.energy(c.rc) == doctest::Approx(0).epsilon(1e-12));
  CHECK(std::abs(c.force(c.rc)) < 1e-9);
  for (double r : {0.4, 0.45, 0.5, 0.53, 0.55}) {
    const double h = 1e-6;
    CHECK(c.force(r) == within(-(c.energy(r + h) - c.energy(r - h)) / (2 * h), 1e-6));
  }
  Params bad = contactParams(1, 0.5);
  bad.set("sigam", 1.0);
  CHECK_THROWS_WITH_AS(ContactCoefficients::fromParams(bad), doctest::Contains("sigam"),
                       hemo::Error);
  CHECK_THROWS_WITH_AS(ContactCoefficients::make(-1, 0.5), doctest::Contains("epsilon"),
                       hemo::Error);
  CHECK_THROWS_WITH_AS(ContactCoefficients::make(1, 0), doctest::Contains("sigma"), hemo::Error);
}

TEST_CASE("contact in a simulation: the force on a pair, its energy and virial; zero beyond rc") {
  const double epsilon = 1.5, sigma = 0.4;
  const auto c = ContactCoefficients::make(epsilon, sigma);
  for (double r : {0.36, 0.42, 0.449, 0.46, 0.8}) {
    Simulation sim = makeBox();
    const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1);
    Params p = contactParams(epsilon, sigma);
    sim.pairForce("contact").setPair(a, b, p);
    // along a skew direction, across the periodic boundary
    const double e[3] = {2 / 3.0, -1 / 3.0, 2 / 3.0};
    sim.addParticles(a, {9.9, 5, 0.05}, {0, 0, 0});
    sim.addParticles(b, {9.9 + r * e[0], 5 + r * e[1], 0.05 + r * e[2]}, {0, 0, 0});
    sim.prepare();
    const double expected = r < c.rc ? c.force(r) : 0;
    const auto& q = sim.particles();
    for (size_t i = 0; i < 2; ++i) {
      const double sign = q.species[i] == a ? -1 : 1;  // repulsive: a is pushed along -e
      for (int k = 0; k < 3; ++k)
        CHECK(q.force[3 * i + k] == within(sign * expected * e[k], 1e-10));
    }
    CHECK(sim.potentialEnergy() == within(r < c.rc ? c.energy(r) : 0, 1e-10));
    CHECK(sim.virial() == within(expected * r, 1e-10));
  }
}

TEST_CASE("contact acts only between the species it is given") {
  Simulation sim = makeBox();
  const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1);
  Params p = contactParams(1, 0.5);
  sim.pairForce("contact").setPair(a, b, p);
  sim.addParticles(a, {1, 1, 1, 1.4, 1, 1}, std::vector<double>(6, 0.0));  // a-a at 0.4: no force
  sim.addParticles(b, {5, 5, 5, 5.4, 5, 5}, std::vector<double>(6, 0.0));  // b-b at 0.4: no force
  sim.prepare();
  for (double f : sim.particles().force) CHECK(f == 0);
  CHECK(sim.potentialEnergy() == 0);
}

TEST_CASE("contact between cells: vertices of one cell do not repel each other unless same_cell") {
  for (bool sameCell : {false, true}) {
    Simulation sim = makeBox(20);
    const int m = sim.addSpecies("membrane", 1);
    hemo::cells::CellSetup setup;
    setup.mesh = hemo::mesh::icosphere(1, 1.0);  // 42 vertices, edges about 0.6
    setup.species = m;
    setup.terms = {};
    // two cells 2.3 apart: their closest vertices 0.3 apart
    setup.centers = {{5, 5, 5}, {7.3, 5, 5}};
    const auto pop = hemo::cells::addCells(sim, setup);
    Params p = contactParams(0.1, 0.5);
    p.set("same_cell", sameCell);
    sim.pairForce("contact").setPair(m, m, p);
    sim.prepare();
    // brute force over all pairs, each vertex's cell from the population's id ranges
    const auto& q = sim.particles();
    REQUIRE(q.body.size() == 84);
    auto cellOf = [&](size_t i) {
      for (int c = 0; c < pop->cellCount(); ++c)
        if (q.id[i] >= pop->firstId(c) && q.id[i] < pop->firstId(c) + 42u) return c;
      return -1;
    };
    for (size_t i = 0; i < q.size(); ++i) CHECK(q.body[i] == cellOf(i));
    const auto c = hemo::forces::ContactCoefficients::make(0.1, 0.5, sameCell);
    std::vector<double> expected(3 * q.size(), 0.0);
    int across = 0, inCell = 0;
    for (size_t i = 0; i < q.size(); ++i)
      for (size_t j = i + 1; j < q.size(); ++j) {
        double d[3];
        const double r = hemo::testing::separation(q, i, j, 0, d);
        if (r >= c.rc) continue;
        if (cellOf(i) == cellOf(j)) {
          ++inCell;
          if (!sameCell) continue;
        } else {
          ++across;
        }
        for (int k = 0; k < 3; ++k) {
          expected[3 * i + k] += c.force(r) * d[k] / r;
          expected[3 * j + k] -= c.force(r) * d[k] / r;
        }
      }
    CHECK(across > 0);
    CHECK(inCell > 0);
    // each component against the brute-force sum, to 1e-9 of the largest (components that cancel
    // to round-off have no relative precision)
    double largest = 0;
    for (double fk : expected) largest = std::max(largest, std::abs(fk));
    REQUIRE(largest > 0);
    for (size_t k = 0; k < expected.size(); ++k)
      CHECK(std::abs(q.force[k] - expected[k]) < 1e-9 * largest);
  }
}

TEST_CASE("the contact pair of a species-pair goes with its copy (as walls copy their fluid's)") {
  Simulation sim = makeBox();
  const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1), w = sim.addSpecies("w", 1);
  Params p = contactParams(1, 0.5);
  auto& contact = static_cast<hemo::forces::ContactForce&>(sim.pairForce("contact"));
  contact.setPair(a, b, p);
  contact.copyPair(a, b, w, b, 5.0);
  CHECK(contact.active(w, b));
  CHECK(contact.get(b, w).sigma == 0.5);
  CHECK(!contact.active(w, a));
  CHECK(contact.pairCutoff(a, a) == 0);
}

TEST_CASE(
    "contact's own short list: the brute-force forces through many rebuilds and a change of "
    "sigma") {
  // a gas of two species moving freely: contact between a and b (reach 0.34, then 1.01), and a
  // DPD pair of a third species with no particles, which makes the neighbour list's cutoff 1.5
  Params box("test");
  box.set("box", std::vector<double>{8, 8, 8});
  box.set("threads", 2.0);
  box.set("dt", 0.01);
  Simulation sim(box);
  const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1), c = sim.addSpecies("c", 1);
  sim.dpd().set(c, c, hemo::forces::DpdCoefficients::make(25, 4.5, 1, 1.5, 1));
  auto& contact = static_cast<hemo::forces::ContactForce&>(sim.pairForce("contact"));
  contact.set(a, b, ContactCoefficients::make(0.05, 0.3));
  uint64_t state = 12345;
  auto uniform = [&state]() {  // a small LCG: the test's own numbers
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * 0x1.0p-53;
  };
  // a on the sites of a cubic lattice, b at the centres of its cells: none within reach at first
  for (int s : {a, b}) {
    std::vector<double> x, v;
    for (int n = 0; n < 512; ++n)
      for (int k = 0; k < 3; ++k) {
        x.push_back((n >> (3 * k)) % 8 + (s == b ? 0.5 : 0.0));
        v.push_back(2 * uniform() - 1);
      }
    sim.addParticles(s, x, v);
  }
  auto bruteForceMatches = [&](const ContactCoefficients& coefficients) {
    const auto& q = sim.particles();
    std::vector<double> expected(3 * q.size(), 0.0);
    int pairs = 0;
    for (size_t i = 0; i < q.size(); ++i)
      for (size_t j = i + 1; j < q.size(); ++j) {
        if (q.species[i] == q.species[j]) continue;
        double d[3];
        const double r = hemo::testing::separation(q, i, j, 8, d);
        if (r >= coefficients.rc) continue;
        ++pairs;
        for (int k = 0; k < 3; ++k) {
          expected[3 * i + k] += coefficients.force(r) * d[k] / r;
          expected[3 * j + k] -= coefficients.force(r) * d[k] / r;
        }
      }
    double largest = 0;
    for (double fk : expected) largest = std::max(largest, std::abs(fk));
    int wrong = 0;
    for (size_t k = 0; k < expected.size(); ++k)
      wrong += std::abs(q.force[k] - expected[k]) > 1e-9 * largest;
    return std::make_pair(pairs, wrong);
  };
  sim.prepare();
  const long long builds = sim.neighborList().buildCount();
  int pairsSeen = 0;
  for (int round = 0; round < 20; ++round) {
    sim.run(10);
    const auto [pairs, wrong] = bruteForceMatches(contact.get(a, b));
    pairsSeen += pairs;
    CHECK(wrong == 0);
  }
  CHECK(pairsSeen > 20);
  CHECK(sim.neighborList().buildCount() - builds >= 5);
  // a longer reach without a rebuild (the contact force alone, on the list as it is): the pairs
  // between the old reach plus the skin and the new reach come in at once
  contact.set(a, b, ContactCoefficients::make(0.05, 0.9));
  auto& q = sim.particles();
  std::fill(q.force.begin(), q.force.end(), 0.0);
  hemo::forces::ForceContext ctx{sim.box(), q, sim.neighborList(), 0, sim.dt(), 2};
  contact.compute(ctx);
  const auto [pairs, wrong] = bruteForceMatches(contact.get(a, b));
  CHECK(pairs > 100);
  CHECK(wrong == 0);
}

TEST_CASE(
    "contact within a cell beyond its edges: the pairs of one cell that share no edge repel") {
  Simulation sim = makeBox(20);
  const int m = sim.addSpecies("membrane", 1);
  hemo::cells::CellSetup setup;
  setup.mesh =
      hemo::mesh::icosphere(1, 1.0);  // 42 vertices: edges 0.55-0.65, the next ring about 1.1
  setup.species = m;
  setup.terms = {};
  setup.centers = {{5, 5, 5}, {7.4, 5, 5}};
  const auto pop = hemo::cells::addCells(sim, setup);
  // a reach of 1.07: every edge within it, and some pairs of one cell that share no edge
  const auto c = ContactCoefficients::make(0.01, 0.95, false, true);
  static_cast<hemo::forces::ContactForce&>(sim.pairForce("contact")).set(m, m, c);
  sim.prepare();
  const auto& q = sim.particles();
  auto local = [&](size_t i, int& cell) {
    for (int k = 0; k < pop->cellCount(); ++k)
      if (q.id[i] >= pop->firstId(k) && q.id[i] < pop->firstId(k) + 42u) {
        cell = k;
        return int(q.id[i] - pop->firstId(k));
      }
    return -1;
  };
  auto shareEdge = [&](int a, int b) {
    for (const auto& e : setup.mesh.edges())
      if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) return true;
    return false;
  };
  std::vector<double> expected(3 * q.size(), 0.0);
  int edgesInReach = 0, beyondEdges = 0, across = 0;
  for (size_t i = 0; i < q.size(); ++i)
    for (size_t j = i + 1; j < q.size(); ++j) {
      double d[3];
      const double r = hemo::testing::separation(q, i, j, 0, d);
      if (r >= c.rc) continue;
      int ci = -1, cj = -1;
      const int li = local(i, ci), lj = local(j, cj);
      if (ci == cj && shareEdge(li, lj)) {
        ++edgesInReach;
        continue;
      }
      ++(ci == cj ? beyondEdges : across);
      for (int k = 0; k < 3; ++k) {
        expected[3 * i + k] += c.force(r) * d[k] / r;
        expected[3 * j + k] -= c.force(r) * d[k] / r;
      }
    }
  CHECK(edgesInReach > 100);
  CHECK(beyondEdges > 0);
  CHECK(across > 0);
  double largest = 0;
  for (double fk : expected) largest = std::max(largest, std::abs(fk));
  REQUIRE(largest > 0);
  for (size_t k = 0; k < expected.size(); ++k)
    CHECK(std::abs(q.force[k] - expected[k]) < 1e-9 * largest);
  // both ways of taking pairs within a cell at once is refused
  Params both = contactParams(1, 0.5);
  both.set("same_cell", true);
  both.set("same_cell_beyond_edges", true);
  CHECK_THROWS_WITH_AS(sim.pairForce("contact").setPair(m, m, both),
                       doctest::Contains("give one of them"), hemo::Error);
}
