// The membrane viscosity of eq. (3)-(4) integrated exactly edge by edge
// (membrane_viscosity_sweep.hpp): the force's change of velocity to first order in gamma dt / m,
// kBT and momentum at a gamma dt / m where the force breaks down, and the same on 1 and 2
// threads (the errors: tests/bindings/test_membrane_viscosity_sweep.lua).
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "core/cells/cell_assembly.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;
using namespace hemo;
using mesh::Vec3;

namespace {

struct Membranes {
  std::unique_ptr<system::Simulation> sim;
  int species = 0;
  mesh::TriangleMesh mesh;
};

// `cells` cells of the biconcave mesh, thermostatted by the membrane viscosity alone (springs and
// area/volume hold the shape when `shape`), the viscosity as the sweep or as the force
Membranes membranes(double gammaT, double gammaC, double kBT, bool exact, bool shape, int threads,
                    int cells = 1, double dt = 0.005) {
  Params p;
  p.set("box", std::vector<double>{30, 30, 30.0 * cells});
  p.set("dt", dt);
  p.set("threads", static_cast<double>(threads));
  p.set("seed", 5.0);
  Membranes m;
  m.sim = std::make_unique<system::Simulation>(p);
  m.species = m.sim->addSpecies("membrane", 1.0);
  m.mesh = mesh::biconcave(200, mesh::BiconcaveShape{}, 100);
  cells::CellSetup cell;
  cell.name = "rbc";
  cell.mesh = m.mesh;
  cell.species = m.species;
  cell.terms = shape ? std::vector<std::string>{"springs", "area_volume", "viscosity"}
                     : std::vector<std::string>{"viscosity"};
  cell.options.viscosityIntegration =
      exact ? forces::MembraneTermOptions::ViscosityIntegration::EdgeSweep
            : forces::MembraneTermOptions::ViscosityIntegration::Force;
  cell.parameters.kBT = kBT;
  cell.parameters.mu0 = 2.0;
  cell.parameters.x0 = 1 / 2.2;
  cell.parameters.n = 2;
  cell.parameters.kd = 50;
  cell.parameters.ka = 500;
  cell.parameters.kv = 500;
  cell.parameters.gammaT = gammaT;
  cell.parameters.gammaC = gammaC;
  for (int c = 0; c < cells; ++c)
    cell.centers.push_back(m.mesh.centroid() + Vec3(15, 15, 15 + 30.0 * c));
  cells::addCells(*m.sim, cell);
  return m;
}

}  // namespace

TEST_CASE("membrane viscosity sweep: the force's change of velocity to first order") {
  // gammaT M dt = 6e-4: one step of the sweep against -(gammaT w + gammaC (w . e) e) dt / m
  // summed over the edges at the drifted positions, the sum computed here edge by edge
  const double gammaT = 0.03, gammaC = 0.09;
  Membranes m = membranes(gammaT, gammaC, 0, true, false, 1);
  std::mt19937 gen(3);
  std::normal_distribution<double> unit(0, 1);
  std::vector<double> v0(3 * m.mesh.vertexCount());
  for (auto& c : v0) c = unit(gen);
  m.sim->setVelocities(m.species, v0);
  const std::vector<double> x0 = m.sim->positions(m.species);
  const double dt = m.sim->dt();
  std::vector<double> expected(v0.size(), 0.0);
  for (const auto& e : m.mesh.edges()) {
    Vec3 n, w;
    for (int k = 0; k < 3; ++k) {
      n[k] = (x0[3 * e.a + k] + dt * v0[3 * e.a + k]) - (x0[3 * e.b + k] + dt * v0[3 * e.b + k]);
      w[k] = v0[3 * e.a + k] - v0[3 * e.b + k];
    }
    n.normalize();
    const Vec3 f = -gammaT * w - gammaC * w.dot(n) * n;
    for (int k = 0; k < 3; ++k) {
      expected[3 * e.a + k] += f[k] * dt;
      expected[3 * e.b + k] -= f[k] * dt;
    }
  }
  m.sim->run(1);
  const std::vector<double> v1 = m.sim->velocities(m.species);
  double worst = 0, largest = 0;
  for (size_t i = 0; i < v0.size(); ++i) {
    worst = std::max(worst, std::abs(v1[i] - v0[i] - expected[i]));
    largest = std::max(largest, std::abs(expected[i]));
  }
  MESSAGE("largest change ", largest, ", largest difference from the force's ", worst);
  REQUIRE(largest > 1e-4);
  CHECK(worst < 1e-2 * largest);
}

TEST_CASE("membrane viscosity sweep: kBT and momentum where the force breaks down") {
  // gammaT = gammaC = 300 at dt = 0.005: gammaT M dt = 3, where the explicit force diverges
  const double kBT = 0.1;
  {
    Membranes force = membranes(300, 300, kBT, false, true, 2);
    CHECK_THROWS(force.sim->run(200));
  }
  Membranes m = membranes(300, 300, kBT, true, true, 2);
  m.sim->run(1000);
  double sumT = 0;
  const int samples = 400;
  for (int k = 0; k < samples; ++k) {
    m.sim->run(5);
    sumT += m.sim->temperature();
    auto mom = m.sim->momentum();
    REQUIRE(std::abs(mom[0]) + std::abs(mom[1]) + std::abs(mom[2]) < 1e-9);
  }
  // 600 degrees of freedom (6% a sample); the sweep decorrelates the velocities within a step
  MESSAGE("membrane temperature ", sumT / samples, " for kBT = ", kBT);
  CHECK(sumT / samples == within(kBT, 0.03));
}

TEST_CASE("membrane viscosity sweep: the same on 1 and 2 threads") {
  Membranes one = membranes(300, 300, 0.1, true, true, 1, 3);
  Membranes two = membranes(300, 300, 0.1, true, true, 2, 3);
  one.sim->run(300);
  two.sim->run(300);
  CHECK(one.sim->positions(one.species) == two.sim->positions(two.species));
  CHECK(one.sim->velocities(one.species) == two.sim->velocities(two.species));
}

TEST_CASE("membrane viscosity sweep: the central form keeps a spinning cell's angular momentum") {
  // A cell (springs and area/volume holding its shape, kBT 0.1) set turning rigidly about z. The
  // sweep gives each edge an impulse along the edge, so with gammaT = 0 (the central form,
  // hd.rbc_parameters{viscosity_form = "central"}) the angular momentum stays what it was, noise
  // included; the chapter's gammaT acts across the edges and stops the turn (the same eta_m:
  // sqrt(3) (gammaT + gammaC / 4) = 300 sqrt(3) (1 + 1/12) both times).
  auto spin = [](double gammaT, double gammaC) {
    Membranes m = membranes(gammaT, gammaC, 0.1, true, true, 1);
    const std::vector<double> x = m.sim->positions(m.species);
    const size_t n = x.size() / 3;
    double cx = 0, cy = 0;
    for (size_t i = 0; i < n; ++i) {
      cx += x[3 * i] / n;
      cy += x[3 * i + 1] / n;
    }
    const double omega = 0.2;  // L(0) about 10 times the thermal spread of L
    std::vector<double> v(x.size(), 0.0);
    for (size_t i = 0; i < n; ++i) {
      v[3 * i] = -omega * (x[3 * i + 1] - cy);
      v[3 * i + 1] = omega * (x[3 * i] - cx);
    }
    m.sim->setVelocities(m.species, v);
    auto angularMomentum = [&] {
      const std::vector<double> xs = m.sim->positions(m.species), vs = m.sim->velocities(m.species);
      double L = 0;
      for (size_t i = 0; i < n; ++i)
        L += (xs[3 * i] - cx) * vs[3 * i + 1] - (xs[3 * i + 1] - cy) * vs[3 * i];
      return L;
    };
    const double L0 = angularMomentum();
    m.sim->run(100);
    return angularMomentum() / L0;
  };
  const double chapter = spin(300, 100), central = spin(0, 4 * 300 * (1 + 1.0 / 12));
  MESSAGE("L_z / L_z(0) after 100 steps: chapter's form ", chapter, ", central form 1 + ",
          central - 1);
  CHECK(std::abs(chapter) < 0.3);
  CHECK(std::abs(central - 1) < 1e-9);
}
