// Membrane forces of eq. (2)-(6): F = -grad U by finite differences on a perturbed cell, zero
// net force and torque, the moduli of eq. (7) on a regular triangular network, and the
// thermal balance of the viscous and random forces of eq. (3)-(4).
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>

#include "core/base/error.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/cells/rbc_model.hpp"
#include "core/forces/membrane/area_volume_constraint.hpp"
#include "core/forces/membrane/kantor_bending.hpp"
#include "core/forces/membrane/membrane_viscosity.hpp"
#include "core/forces/membrane/wlc_pow_spring.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using namespace hemo;
using cells::MembranePopulation;
using forces::MembraneForce;
using mesh::Vec3;

namespace {

std::shared_ptr<MembranePopulation> population(int vertices = 150) {
  auto m = mesh::biconcave(vertices, mesh::BiconcaveShape{}, 100);
  auto pop = std::make_shared<MembranePopulation>("rbc", m, 0);
  pop->setTargets(1.02 * m.area(), 0.97 * m.volume());  // so that every term is under load
  return pop;
}

std::vector<Vec3> perturbed(const MembranePopulation& pop, double amplitude, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0, amplitude);
  std::vector<Vec3> x = pop.mesh().vertices();
  for (auto& xi : x) xi += Vec3(noise(gen), noise(gen), noise(gen)) + Vec3(3.0, -2.0, 1.0);
  return x;
}

// max over components of |f + dU/dx| relative to the largest force
void checkGradient(const MembraneForce& force, const std::vector<Vec3>& x0) {
  std::vector<Vec3> f(x0.size(), Vec3::Zero()), none;
  force.cellForces(x0, none, 0, 1, 0.01, f);
  double fmax = 0;
  for (const auto& fi : f) fmax = std::max(fmax, fi.cwiseAbs().maxCoeff());
  REQUIRE(fmax > 0);
  auto energy = [&](const std::vector<Vec3>& x) {
    std::vector<Vec3> scratch(x.size(), Vec3::Zero());
    return force.cellForces(x, none, 0, 1, 0.01, scratch);
  };
  const double h = 1e-6;
  double worst = 0;
  for (size_t k = 0; k < x0.size(); k += 7)
    for (int a = 0; a < 3; ++a) {
      std::vector<Vec3> xp = x0, xm = x0;
      xp[k][a] += h;
      xm[k][a] -= h;
      double dU = (energy(xp) - energy(xm)) / (2 * h);
      worst = std::max(worst, std::abs(f[k][a] + dU) / fmax);
    }
  MESSAGE(force.name(), ": max |F + dU/dx| / max |F| = ", worst);
  CHECK(worst < 1e-6);
  // net force and torque vanish
  Vec3 net = Vec3::Zero(), torque = Vec3::Zero();
  for (size_t k = 0; k < x0.size(); ++k) {
    net += f[k];
    torque += x0[k].cross(f[k]);
  }
  CHECK(net.norm() < 1e-9 * fmax * x0.size());
  CHECK(torque.norm() < 1e-8 * fmax * x0.size());
}

}  // namespace

TEST_CASE("every conservative membrane term: F = -grad U, no net force or torque") {
  auto pop = population();
  auto x = perturbed(*pop, 0.05, 3);
  checkGradient(forces::WlcPowSpring(pop, {0.0945, 0.5, 1 / 2.2, 2}), x);
  checkGradient(forces::KantorBending(pop, 2.0, 0.1, false), x);
  checkGradient(forces::KantorBending(pop, 2.0, 0, /*perEdgeAngles=*/true), x);
  checkGradient(forces::AreaVolumeConstraint(pop, 100, 0, 0), x);
  checkGradient(forces::AreaVolumeConstraint(pop, 0, 4900, 0), x);
  checkGradient(forces::AreaVolumeConstraint(pop, 0, 0, 5000), x);
}

TEST_CASE("the stress-free reference shape is force-free for springs and bending") {
  auto pop = population();
  const auto& x = pop->mesh().vertices();
  std::vector<Vec3> f(x.size(), Vec3::Zero()), none;
  forces::WlcPowSpring springs(pop, {0.0945, 0.5, 1 / 2.2, 2});
  springs.cellForces(x, none, 0, 1, 0.01, f);
  forces::KantorBending bending(pop, 2.0, 0, true);
  double e = bending.cellForces(x, none, 0, 1, 0.01, f);
  for (const auto& fi : f) CHECK(fi.norm() < 1e-10);
  CHECK(e == doctest::Approx(0).epsilon(1e-12));
}

TEST_CASE("dihedral angle: zero when flat, positive on a convex shape") {
  Vec3 a(0, 0, 0), b(1, 0, 0), c(0.5, 1, 0), d(0.5, -1, 0);
  // triangles (a, b, c) and (b, a, d): both normals +z when flat
  CHECK(cells::dihedralAngle(c, a, b, d, nullptr) == doctest::Approx(0).epsilon(1e-12));
  Vec3 cDown(0.5, 1, -0.5), dDown(0.5, -1, -0.5);  // a ridge along a-b: convex
  double theta = cells::dihedralAngle(cDown, a, b, dDown, nullptr);
  CHECK(theta == doctest::Approx(2 * std::atan(0.5)));
  auto ball = mesh::icosphere(1, 1.0);
  for (const auto& e : ball.edges()) {
    const auto& v = ball.vertices();
    CHECK(cells::dihedralAngle(v[e.oppositeLeft], v[e.a], v[e.b], v[e.oppositeRight], nullptr) > 0);
  }
}

TEST_CASE("eq. (7): shear and area-compression moduli of a regular triangular network") {
  // One vertex per unit cell: springs along e1, e2, e3 (length l0), area sqrt(3)/2 l0^2, two
  // triangles. An affine deformation is exact for this lattice.
  const double l0 = 0.5, kBT = 0.0945, mu0 = 0.3;
  for (double x0 : {1 / 2.2, 0.3, 0.6})
    for (double n : {2.0, 3.0}) {
      forces::WlcPowParameters q{kBT, mu0, x0, n};
      auto spring = forces::WlcPowSpring::springFor(l0, q);
      const Vec3 e[3] = {{l0, 0, 0}, {0.5 * l0, std::sqrt(3.0) / 2 * l0, 0}, {-0.5 * l0, std::sqrt(3.0) / 2 * l0, 0}};
      const double cellArea = std::sqrt(3.0) / 2 * l0 * l0;
      CHECK(forces::WlcPowSpring::tension(spring, l0, q) == doctest::Approx(0).scale(1e-9));
      auto springEnergy = [&](const Eigen::Matrix3d& F) {
        double u = 0;
        for (const auto& ek : e) u += forces::WlcPowSpring::energy(spring, (F * ek).norm(), q);
        return u;
      };
      // simple shear x += g y: mu = (1/A) d2U/dg2
      const double g = 1e-4;
      auto shear = [&](double s) {
        Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
        F(0, 1) = s;
        return springEnergy(F);
      };
      double mu = (shear(g) - 2 * shear(0) + shear(-g)) / (g * g) / cellArea;
      MESSAGE("x0 = ", x0, ", n = ", n, ": mu / mu0 - 1 = ", mu / mu0 - 1);
      // exact for this lattice: only the finite difference's round-off remains (measured below
      // 1e-7 for every x0 and n here)
      CHECK(mu == within(mu0, 1e-6));
      // isotropic dilation by (1 + s): area strain 2s; K = (1/A) d2U/d(area strain)^2,
      // springs plus the local (kd) and global (ka) area terms of eq. (6)
      const double kd = 100, ka = 4900;
      auto dilate = [&](double s) {
        Eigen::Matrix3d F = Eigen::Matrix3d::Identity() * (1 + s);
        F(2, 2) = 1;
        const double a = cellArea * (1 + s) * (1 + s);
        const double triangle = 0.5 * cellArea;  // two triangles per cell
        return springEnergy(F) + 2 * kd * (0.5 * a - triangle) * (0.5 * a - triangle) / (2 * triangle) +
               ka * (a - cellArea) * (a - cellArea) / (2 * cellArea);
      };
      double d2 = (dilate(g) - 2 * dilate(0) + dilate(-g)) / (g * g);  // d2U/ds2 = 4 A K
      double K = d2 / (4 * cellArea);
      // the springs' part 2 mu0 on its own (k_a + k_d would hide it): round-off of 1e-9 of K is
      // 1e-5 of 2 mu0
      MESSAGE("(K - ka - kd) / (2 mu0) - 1 = ", (K - ka - kd) / (2 * mu0) - 1);
      CHECK(K - ka - kd == within(2 * mu0, 1e-4));
    }
}

TEST_CASE("membrane viscosity: equal and opposite pair forces, and kBT in equilibrium") {
  // a cell alone, thermostatted only by its own viscous and random forces (eq. 3-4)
  Params p;
  p.set("box", std::vector<double>{30, 30, 30});
  p.set("dt", 0.005);
  p.set("threads", 2.0);
  p.set("seed", 5.0);
  system::Simulation sim(p);
  int s = sim.addSpecies("membrane", 1.0);
  auto m = mesh::biconcave(200, mesh::BiconcaveShape{}, 100);
  cells::CellSetup cell;  // its forces are added below, one by one
  cell.name = "rbc";
  cell.mesh = m;
  cell.species = s;
  cell.terms = {};
  cell.centers = {m.centroid() + Vec3(15, 15, 15)};
  auto pop = cells::addCells(sim, cell);
  const double kBT = 0.1;
  sim.addForce(std::make_unique<forces::WlcPowSpring>(pop, forces::WlcPowParameters{kBT, 2.0, 1 / 2.2, 2}));
  sim.addForce(std::make_unique<forces::AreaVolumeConstraint>(pop, 50, 500, 500));
  // gammaT = gammaC = 6: 3 gammaC - gammaT = 12, eq. (4)'s trace term takes part
  sim.addForce(std::make_unique<forces::MembraneViscosity>(pop, 6.0, 6.0, kBT));
  sim.run(2000);
  double sumT = 0;
  const int samples = 400;
  for (int k = 0; k < samples; ++k) {
    sim.run(10);
    sumT += sim.temperature();
    auto mom = sim.momentum();
    REQUIRE(std::abs(mom[0]) + std::abs(mom[1]) + std::abs(mom[2]) < 1e-9);
  }
  // 600 degrees of freedom: a sample has 6% noise, 400 samples correlated over ~10 steps
  MESSAGE("membrane temperature ", sumT / samples, " for kBT = ", kBT);
  CHECK(sumT / samples == within(kBT, 0.04));
  // the shape held: area and volume near the reference
  std::vector<Vec3> now;
  auto xs = sim.positions(s);
  for (size_t i = 0; i < xs.size() / 3; ++i) now.push_back(Vec3(xs[3 * i], xs[3 * i + 1], xs[3 * i + 2]));
  auto cellNow = m.withVertices(now);
  CHECK(cellNow.area() == within(m.area(), 0.02));
  CHECK(cellNow.volume() == within(m.volume(), 0.02));
}

TEST_CASE("eq. (3): the 2D viscosity of a regular triangular network, chapter and central forms") {
  // One vertex per unit cell of area sqrt(3)/2 l^2, edges along e1, e2, e3. For a velocity field
  // v = G x (G 2x2) the edges dissipate P = sum_e gammaT |G e|^2 + gammaC (e.(G e))^2 / l^2 per
  // cell; a Newtonian 2D fluid of viscosity eta dissipates 2 eta |D|^2 per area (D the symmetric
  // part of G). Simple shear (D and a rotation) gives eta_m = sqrt(3) (gammaT + gammaC / 4), the
  // relation the chapter uses; a pure strain gives sqrt(3) (gammaT / 2 + gammaC / 4), and a rigid
  // rotation dissipates 2 sqrt(3) gammaT Omega^2 per area, which a fluid does not. The central form
  // (gammaT = 0) has one viscosity for both and no dissipation in a rotation.
  const double l = 0.7, etaM = 1.3, rate = 0.2;
  const Vec3 e[3] = {
      {l, 0, 0}, {0.5 * l, std::sqrt(3.0) / 2 * l, 0}, {-0.5 * l, std::sqrt(3.0) / 2 * l, 0}};
  const double cellArea = std::sqrt(3.0) / 2 * l * l;
  auto dissipation = [&](double gammaT, double gammaC, const Eigen::Matrix3d& G) {
    double p = 0;
    for (const auto& ek : e) {
      const Vec3 dv = G * ek, n = ek.normalized();
      const Vec3 f = -gammaT * dv - gammaC * dv.dot(n) * n;  // eq. (3), dissipative part
      p -= f.dot(dv);
    }
    return p / cellArea;
  };
  Eigen::Matrix3d simple = Eigen::Matrix3d::Zero(), pure = Eigen::Matrix3d::Zero(),
                  rotation = Eigen::Matrix3d::Zero();
  simple(0, 1) = rate;
  pure(0, 1) = pure(1, 0) = rate / 2;
  rotation(0, 1) = -rate / 2;
  rotation(1, 0) = rate / 2;
  // the continuum's dissipation: 2 eta |D|^2 = eta rate^2 for both (the same strain rate)
  const double fluid = etaM * rate * rate;
  // the chapter's split (gammaC = gammaT / 3) and the central one, as hd.rbc_parameters makes them
  const Units units = Units::fromScales(1e-6, 1, 310, 0.0945);
  const auto cellMesh = mesh::biconcave(150, mesh::BiconcaveShape{}, 100);
  cells::RbcProperties q;
  q.membraneViscosity = etaM * units.toPhysical(1, "Pa s");  // eta_m = etaM in model units
  const auto chapter = cells::rbcParameters(q, units, cellMesh);
  q.viscosityForm = cells::RbcProperties::ViscosityForm::central;
  const auto central = cells::rbcParameters(q, units, cellMesh);
  REQUIRE(chapter.etaM == doctest::Approx(etaM).epsilon(1e-12));
  CHECK(chapter.gammaC == doctest::Approx(chapter.gammaT / 3).epsilon(1e-12));
  CHECK(central.gammaT == 0);
  for (const auto* form : {&chapter, &central})
    CHECK(std::sqrt(3.0) * (form->gammaT + form->gammaC / 4) ==
          doctest::Approx(etaM).epsilon(1e-12));
  // simple shear: eta_m for both
  CHECK(dissipation(chapter.gammaT, chapter.gammaC, simple) ==
        doctest::Approx(fluid).epsilon(1e-12));
  CHECK(dissipation(central.gammaT, central.gammaC, simple) ==
        doctest::Approx(fluid).epsilon(1e-12));
  // pure strain: the central form's is the same; the chapter's is 7/13 of it
  CHECK(dissipation(central.gammaT, central.gammaC, pure) == doctest::Approx(fluid).epsilon(1e-12));
  CHECK(dissipation(chapter.gammaT, chapter.gammaC, pure) ==
        doctest::Approx(7.0 / 13 * fluid).epsilon(1e-12));
  // a rigid rotation: the chapter's gammaT brakes it, the central form does not
  CHECK(dissipation(chapter.gammaT, chapter.gammaC, rotation) ==
        doctest::Approx(2 * std::sqrt(3.0) * chapter.gammaT * rate * rate / 4).epsilon(1e-12));
  CHECK(dissipation(central.gammaT, central.gammaC, rotation) == doctest::Approx(0).scale(1e-15));
}

TEST_CASE(
    "eq. (3) on a cell: the chapter's gammaT torques a rigid rotation, the central form does not") {
  // kBT = 0: the dissipative forces alone, on a red cell turning rigidly about an axis through its
  // centre. Hand-computed: each edge's force is -gammaT (omega x r_ab) (the rotation has no
  // component along the edge), so the torque is -gammaT sum_e r_ab x (omega x r_ab).
  auto pop = population(150);
  pop->addCell(0);
  const auto x = perturbed(*pop, 0.03, 1);
  Vec3 centre = Vec3::Zero();
  for (const auto& xi : x) centre += xi;
  centre /= static_cast<double>(x.size());
  const Vec3 omega(0.3, -0.2, 0.5);
  std::vector<Vec3> v;
  for (const auto& xi : x) v.push_back(omega.cross(xi - centre));
  auto torqueOf = [&](double gammaT, double gammaC) {
    forces::MembraneViscosity force(pop, gammaT, gammaC, 0.0);
    std::vector<Vec3> f(x.size(), Vec3::Zero());
    force.cellForces(x, v, 0, 1, 0.01, f);
    Vec3 net = Vec3::Zero(), torque = Vec3::Zero();
    double largest = 0;
    for (size_t k = 0; k < x.size(); ++k) {
      net += f[k];
      torque += (x[k] - centre).cross(f[k]);
      largest = std::max(largest, f[k].norm());
    }
    CHECK(net.norm() < 1e-12 * (1 + largest));
    return std::make_pair(torque, largest);
  };
  const double gammaT = 6, gammaC = 2;
  Vec3 expected = Vec3::Zero();
  for (const auto& ed : pop->mesh().edges()) {
    const Vec3 r = x[ed.a] - x[ed.b];
    expected -= gammaT * r.cross(omega.cross(r));
  }
  const auto [chapterTorque, chapterLargest] = torqueOf(gammaT, gammaC);
  MESSAGE("chapter's form: torque ", chapterTorque.transpose(), ", hand-computed ",
          expected.transpose());
  CHECK((chapterTorque - expected).norm() < 1e-10 * expected.norm());
  CHECK(chapterTorque.dot(omega) < 0);  // it opposes the turn
  const auto [centralTorque, centralLargest] = torqueOf(0, 4 * gammaT + gammaC);
  MESSAGE("central form: largest force ", centralLargest, " against ", chapterLargest);
  CHECK(centralLargest < 1e-12 * chapterLargest);
  CHECK(centralTorque.norm() < 1e-12 * expected.norm());
}

TEST_CASE("eq. (4): the random force's covariance, trace term included") {
  // With v = 0 only the random force of eq. (4) acts. Over independent noise keys the force on a
  // vertex i has covariance (2 kBT / dt) sum over its edges e of (gammaT 1 + gammaC n_e n_e^T),
  // and the forces on the two ends of an edge the negative of that edge's matrix: eq. (3)'s
  // dissipative matrix, as the fluctuation-dissipation theorem asks. 3 gammaC - gammaT != 0
  // here (gammaT = 2, gammaC = 6), so the trace term sqrt(3 gammaC - gammaT) tr[dW] / 3 carries
  // the part of the parallel variance the traceless part cannot (without it the parallel
  // variance along an edge would be 2/3 of 2 gammaT = 2.7 instead of gammaT + gammaC = 8).
  auto pop = population(60);
  pop->addCell(0);  // the noise is keyed by the particle ids of the cell's vertices
  const double gammaT = 2, gammaC = 6, kBT = 0.1, dt = 0.01;
  forces::MembraneViscosity force(pop, gammaT, gammaC, kBT);
  const auto x = perturbed(*pop, 0.02, 3);
  const std::vector<Vec3> v(x.size(), Vec3::Zero());
  const auto& edges = pop->mesh().edges();
  const int i = edges[0].a, j = edges[0].b;
  // the expected covariance of the forces on vertices p and q
  auto expected = [&](int p, int q) {
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (const auto& e : edges) {
      const bool hasP = e.a == p || e.b == p, hasQ = e.a == q || e.b == q;
      if (!hasP || !hasQ) continue;
      const Vec3 n = (x[e.a] - x[e.b]).normalized();
      c += (p == q ? 1 : -1) * (gammaT * Eigen::Matrix3d::Identity() + gammaC * n * n.transpose());
    }
    return Eigen::Matrix3d(2 * kBT / dt * c);
  };
  const Eigen::Matrix3d expectedII = expected(i, i), expectedJJ = expected(j, j),
                        expectedIJ = expected(i, j);
  Eigen::Matrix3d sumII = Eigen::Matrix3d::Zero(), sumIJ = Eigen::Matrix3d::Zero();
  Vec3 meanI = Vec3::Zero();
  const int samples = 40000;
  for (int k = 0; k < samples; ++k) {
    std::vector<Vec3> f(x.size(), Vec3::Zero());
    force.cellForces(x, v, 0, 1000 + 7919ull * k, dt, f);
    sumII += f[i] * f[i].transpose();
    sumIJ += f[i] * f[j].transpose();
    meanI += f[i];
  }
  sumII /= samples;
  sumIJ /= samples;
  meanI /= samples;
  // each entry at 5 of its standard errors: for Gaussian forces the estimate of C_ab = <f_a g_b>
  // has variance (<f_a f_a> <g_b g_b> + C_ab^2) / N
  double worstII = 0, worstIJ = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double errII = std::sqrt(
          (expectedII(a, a) * expectedII(b, b) + expectedII(a, b) * expectedII(a, b)) / samples);
      const double errIJ = std::sqrt(
          (expectedII(a, a) * expectedJJ(b, b) + expectedIJ(a, b) * expectedIJ(a, b)) / samples);
      worstII = std::max(worstII, std::abs(sumII(a, b) - expectedII(a, b)) / errII);
      worstIJ = std::max(worstIJ, std::abs(sumIJ(a, b) - expectedIJ(a, b)) / errIJ);
    }
  MESSAGE("covariance of a vertex's random force: worst entry ", worstII,
          " standard errors off, of an edge's two ends ", worstIJ);
  CHECK(worstII < 5);
  CHECK(worstIJ < 5);
  CHECK(meanI.norm() < 5 * std::sqrt(expectedII.trace() / samples));
  // the parallel variance of the edge alone: n^T C_ij n = -(2 kBT / dt) (gammaT + gammaC)
  const Vec3 n = (x[i] - x[j]).normalized();
  MESSAGE("parallel covariance of the edge's ends ", n.dot(sumIJ * n), " for ",
          -(2 * kBT / dt) * (gammaT + gammaC));
  const double errN = std::sqrt(
      (n.dot(expectedII * n) * n.dot(expectedJJ * n) + std::pow(n.dot(expectedIJ * n), 2)) /
      samples);
  CHECK(std::abs(n.dot(sumIJ * n) + (2 * kBT / dt) * (gammaT + gammaC)) < 5 * errN);
}

TEST_CASE("membrane parameters are checked") {
  auto pop = population(60);
  CHECK_THROWS_WITH_AS(forces::WlcPowSpring(pop, {0.1, -1, 0.45, 2}), doctest::Contains("mu0"), Error);
  CHECK_THROWS_WITH_AS(forces::WlcPowSpring(pop, {0.1, 1, 1.5, 2}), doctest::Contains("x0"), Error);
  CHECK_THROWS_WITH_AS(forces::MembraneViscosity(pop, 3, 0.5, 0.1), doctest::Contains("3 gammaC >= gammaT"), Error);
  CHECK_THROWS_WITH_AS(forces::AreaVolumeConstraint(pop, -1, 0, 0), doctest::Contains("kd"), Error);
}
