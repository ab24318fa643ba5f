// Fluid on its side of the membranes: the inside test next to vertices and edges, the split of
// a filled box against a sphere, a moving point meeting a moving triangle by hand, one bounce
// with its momentum, and a deforming cell in a hot fluid that no particle crosses in a long run
// with total momentum conserved to round-off.
#include <doctest/doctest.h>

#include <cmath>

#include "core/base/error.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/cells/fluid_coupling.hpp"
#include "core/cells/membrane_bounce.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/forces/external/constant_force.hpp"
#include "core/forces/membrane/area_volume_constraint.hpp"
#include "core/forces/membrane/kantor_bending.hpp"
#include "core/forces/membrane/wlc_pow_spring.hpp"
#include "core/forces/pair/dpd.hpp"
#include "core/mesh/generators.hpp"
#include "core/mesh/inside.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/wall.hpp"
#include "tests/core/chevron_bar.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using namespace hemo;
using mesh::Vec3;

TEST_CASE("the winding number tells inside from outside, also next to vertices and edges") {
  const auto sphere = mesh::icosphere(2, 1.0);
  const auto& x = sphere.vertices();
  const auto& t = sphere.triangles();
  CHECK(mesh::windingNumber(x, t, Vec3(0, 0, 0)) == within(1, 1e-12));
  CHECK(mesh::windingNumber(x, t, Vec3(3, 0.2, 0)) == doctest::Approx(0).scale(1).epsilon(1e-12));
  mesh::InsideTest test(x, t);
  for (size_t v = 0; v < x.size(); v += 7) {
    // a vertex of the unit icosphere is at radius 1: its normal there is radial
    CHECK(test.inside(x[v] * (1 - 1e-9)));
    CHECK_FALSE(test.inside(x[v] * (1 + 1e-9)));
  }
  for (const auto& e : sphere.edges()) {
    const Vec3 mid = 0.5 * (x[e.a] + x[e.b]);  // on the edge, inside the unit sphere
    CHECK(test.inside(mid * (1 - 1e-9)));
    CHECK_FALSE(test.inside(mid * (1 + 1e-9)));
  }
}

TEST_CASE("a moving point meets a moving triangle where and when computed by hand") {
  const double a0[3] = {0, 0, 0}, b0[3] = {1, 0, 0}, c0[3] = {0, 1, 0}, still[3] = {0, 0, 0};
  cells::SweptHit hit;
  // straight down through a resting triangle: z = 1 - 2t meets z = 0 at t = 1/2
  const double p0[3] = {0.2, 0.3, 1}, down[3] = {0, 0, -2};
  REQUIRE(cells::sweptTriangleHit(p0, down, a0, still, b0, still, c0, still, hit));
  CHECK(hit.t == within(0.5, 1e-12));
  CHECK(hit.wb == within(0.2, 1e-9));
  CHECK(hit.wc == within(0.3, 1e-9));
  CHECK(hit.wa == within(0.5, 1e-9));
  // beside the triangle: no meeting
  const double beside[3] = {0.8, 0.8, 1};
  CHECK_FALSE(cells::sweptTriangleHit(beside, down, a0, still, b0, still, c0, still, hit));
  // not far enough: z = 1 - 0.5 t never reaches 0
  const double slow[3] = {0, 0, -0.5};
  CHECK_FALSE(cells::sweptTriangleHit(p0, slow, a0, still, b0, still, c0, still, hit));
  // a resting point met by a rising triangle: z = -1 + 4t reaches 0.5 at t = 3/8
  const double p1[3] = {0.25, 0.25, 0.5}, rise[3] = {0, 0, 4};
  const double a1[3] = {0, 0, -1}, b1[3] = {1, 0, -1}, c1[3] = {0, 1, -1};
  REQUIRE(cells::sweptTriangleHit(p1, still, a1, rise, b1, rise, c1, rise, hit));
  CHECK(hit.t == within(0.375, 1e-12));
  // a tilting triangle: vertex c rises from z = -1 to z = 1 while a and b stay; the resting
  // point (0, 0.5, 0.2) is on its plane when z_c(t) / 2 = 0.2, i.e. -1 + 2t = 0.4, t = 0.7
  const double p2[3] = {0, 0.5, 0.2}, c2[3] = {0, 1, -1}, tilt[3] = {0, 0, 2};
  REQUIRE(cells::sweptTriangleHit(p2, still, a0, still, b0, still, c2, tilt, hit));
  CHECK(hit.t == within(0.7, 1e-9));
}

namespace {
struct CellInFluid {
  std::unique_ptr<system::Simulation> sim;
  std::shared_ptr<cells::MembranePopulation> pop;
  std::shared_ptr<cells::MembraneBounce> bounce;
  int outer = 0, inner = 0, membrane = 0;
};

// a soft spherical cell of radius 2.5 in a box of fluid at kBT = 1, inner fluid split off;
// with `floor`, the cell between plates, 0.3 above the lower one, onto which a force presses it
CellInFluid cellInFluid(int threads, double lambda = 0.5, bool floor = false) {
  Params p;
  p.set("box", std::vector<double>{10, 10, 10});
  p.set("dt", 0.005);
  p.set("seed", 17.0);
  p.set("threads", double(threads));
  p.set("lambda", lambda);
  CellInFluid s;
  s.sim = std::make_unique<system::Simulation>(p);
  s.outer = s.sim->addSpecies("plasma", 1);
  s.inner = s.sim->addSpecies("cytosol", 1);
  s.membrane = s.sim->addSpecies("membrane", 1);
  const auto fluid = forces::DpdCoefficients::make(25, 4.5, 1.0, 1.0, 1.0);
  for (int a : {s.outer, s.inner})
    for (int b : {s.outer, s.inner}) s.sim->dpd().set(a, b, fluid);
  if (floor) {
    walls::WallSetup w;
    w.shape = std::make_shared<walls::Channel>(2, 2.2, 9.8);
    w.fluid = s.outer;
    w.density = 3;
    w.equilibrate = 200;
    walls::Wall::add(*s.sim, w);
  }
  auto sphere = mesh::icosphere(3, 2.5);  // 642 vertices
  cells::CellSetup cell;  // its forces are added below, one by one
  cell.name = "cell";
  cell.mesh = sphere;
  cell.species = s.membrane;
  cell.terms = {};
  cell.centers = {sphere.centroid() + Vec3(5, 5, 5)};
  s.pop = cells::addCells(*s.sim, cell);
  Params fill;
  fill.set("density", 3.0);
  fill.set("kBT", 1.0);
  s.sim->fill(s.outer, fill);
  cells::splitInside(*s.sim, *s.pop, s.outer, s.inner);
  for (int a : {s.outer, s.inner}) s.sim->dpd().set(a, s.membrane, forces::DpdCoefficients::make(0, 10, 1.0, 1.0, 1.0));
  // soft: the cell wobbles visibly in the hot fluid
  s.sim->addForce(std::make_unique<forces::WlcPowSpring>(s.pop, forces::WlcPowParameters{1.0, floor ? 100.0 : 20.0, 1 / 2.2, 2}));
  s.sim->addForce(std::make_unique<forces::KantorBending>(s.pop, 5.0, 0, true));
  s.sim->addForce(std::make_unique<forces::AreaVolumeConstraint>(s.pop, 50, 500, 500));
  if (floor) {
    std::vector<uint32_t> ids(sphere.vertexCount());
    for (int k = 0; k < sphere.vertexCount(); ++k) ids[k] = s.pop->firstId(0) + k;
    s.sim->addForce(std::make_unique<forces::ConstantForce>(ids, std::array<double, 3>{0, 0, -60}));
  }
  s.bounce = std::make_shared<cells::MembraneBounce>(s.pop, std::vector<int>{s.outer, s.inner});
  s.sim->addBoundary(s.bounce);
  return s;
}

// particles of `species` on the wrong side of the cell
long wrongSide(const CellInFluid& s, int species, bool shouldBeInside) {
  const auto& p = s.sim->particles();
  long wrong = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.species[i] == species && cells::insideCell(*s.sim, *s.pop, 0, &p.pos[3 * i]) != shouldBeInside) ++wrong;
  return wrong;
}
}  // namespace

TEST_CASE("splitting a filled box: the fluid inside the sphere becomes the inner species") {
  auto s = cellInFluid(2);
  const auto& p = s.sim->particles();
  const double inscribed = 2.5 * std::cos(0.2);  // the icosphere's faces lie between this and 2.5
  long inner = 0, checked = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.species[i] == s.membrane) continue;
    const double r = (Vec3(p.pos[3 * i], p.pos[3 * i + 1], p.pos[3 * i + 2]) - Vec3(5, 5, 5)).norm();
    if (p.species[i] == s.inner) ++inner;
    if (r < inscribed) {
      CHECK(p.species[i] == s.inner);
      ++checked;
    }
    if (r > 2.5) {
      CHECK(p.species[i] == s.outer);
      ++checked;
    }
  }
  CHECK(checked > 2500);
  // about density x volume: 3 x 4/3 pi 2.5^3 = 196 less the flat faces, Poisson noise +- 14
  CHECK(std::abs(inner - 3 * s.pop->mesh().volume()) < 3 * std::sqrt(3 * s.pop->mesh().volume()));
  CHECK_THROWS_AS(cells::splitInside(*s.sim, *s.pop, s.membrane, s.inner), Error);
}

namespace {

// One cell of `shape` without membrane forces, centred in a 12^3 box (dt 0.01, one thread),
// with a fluid species of mass 1 and the membrane's of `membraneMass`.
struct BareCell {
  std::unique_ptr<system::Simulation> sim;
  int fluid = 0, membrane = 0;
  std::shared_ptr<cells::MembranePopulation> pop;
};

BareCell bareCell(const mesh::TriangleMesh& shape, double membraneMass) {
  Params p;
  p.set("box", std::vector<double>{12, 12, 12});
  p.set("dt", 0.01);
  p.set("threads", 1.0);
  BareCell b;
  b.sim = std::make_unique<system::Simulation>(p);
  b.fluid = b.sim->addSpecies("fluid", 1);
  b.membrane = b.sim->addSpecies("membrane", membraneMass);
  cells::CellSetup cell;
  cell.name = "cell";
  cell.mesh = shape;
  cell.species = b.membrane;
  cell.terms = {};
  cell.centers = {shape.centroid() + Vec3(6, 6, 6)};
  b.pop = cells::addCells(*b.sim, cell);
  return b;
}

}  // namespace

TEST_CASE("one particle bounces off a moving cell: an elastic, no-slip collision") {
  auto sphere = mesh::icosphere(2, 2.0);
  BareCell bare = bareCell(sphere, 2);
  system::Simulation& sim = *bare.sim;
  const int fluid = bare.fluid, membrane = bare.membrane;
  auto pop = bare.pop;
  std::vector<double> v;
  for (size_t k = 0; k < sphere.vertices().size(); ++k) v.insert(v.end(), {0.5, 0, 0});
  sim.setVelocities(membrane, v);  // the cell moves along +x at 0.5
  // a particle just outside the cell's -x side flying at it: the faces there lie between radius
  // 2 cos(0.2) = 1.96 and 2, so the path from x = 3.97 to 4.07 crosses them
  sim.addParticles(fluid, {6 - 2.0 - 0.03, 6, 6}, {10, 0, 0});
  auto bounce = std::make_shared<cells::MembraneBounce>(pop, std::vector<int>{fluid});
  sim.addBoundary(bounce);
  const auto before = sim.momentum(-1);
  const double energyBefore = sim.kineticEnergy(-1);
  sim.run(1);
  REQUIRE(bounce->bounces() == 1);
  const auto after = sim.momentum(-1);
  for (int a = 0; a < 3; ++a) CHECK(after[a] == within(before[a], 1e-13));
  CHECK(sim.kineticEnergy(-1) == within(energyBefore, 1e-13));
  // the particle came at 9.5 relative to the cell and leaves backwards relative to it (by how
  // much depends on the weights of the point it met: the vertices are as light as it)
  const auto vf = sim.velocities(fluid);
  CHECK(vf[0] < 0.5);
  CHECK(std::abs(vf[1]) + std::abs(vf[2]) < 1e-12);
  // the vertices it met took the momentum: the cell's own momentum grew by 2 mu (10 - 0.5)
  const auto vm = sim.velocities(membrane);
  double cellMomentum = 0;
  for (size_t k = 0; k < vm.size(); k += 3) cellMomentum += 2 * vm[k];
  CHECK(cellMomentum - 2 * 0.5 * sphere.vertexCount() == within(10 - vf[0], 1e-12));
  // it ends on the cell's surface where the cell is after the step, on the outside (put 1e-4
  // of the longest edge of the face it met off the surface: under 1e-4 here)
  const auto xf = sim.positions(fluid);
  CHECK(xf[0] > 6 - 2.0 + 0.005 - 1e-4);
  CHECK(xf[0] < 6 - 2.0 * std::cos(0.2) + 0.005);
  CHECK_FALSE(cells::insideCell(sim, *pop, 0, xf.data()));
}

TEST_CASE(
    "a particle and a cell closing in faster than the candidates' margin in one step: bounced all "
    "the same") {
  Params p;
  p.set("box", std::vector<double>{12, 12, 12});
  p.set("dt", 0.1);
  p.set("threads", 1.0);
  system::Simulation sim(p);
  const int fluid = sim.addSpecies("fluid", 1), membrane = sim.addSpecies("membrane", 1);
  // a fluid pair (no partner: one particle) gives the neighbour list, from whose view of the
  // particles the candidates are listed: within 1.5 skin = 0.525 of the cell's box
  sim.dpd().set(fluid, fluid, forces::DpdCoefficients::make(25, 4.5, 0, 1, 1));
  auto sphere = mesh::icosphere(2, 2.0);  // a vertex at (2, 0, 0) from its centre
  cells::CellSetup cell;
  cell.name = "cell";
  cell.mesh = sphere;
  cell.species = membrane;
  cell.terms = {};
  cell.centers = {sphere.centroid() + Vec3(6, 6, 6)};
  auto pop = cells::addCells(sim, cell);
  std::vector<double> v;
  for (size_t k = 0; k < sphere.vertices().size(); ++k) v.insert(v.end(), {3, 0, 0});
  sim.setVelocities(membrane, v);  // 0.3 along +x in the step
  // 0.55 off the cell's box, beside the vertex at x = 8, coming at 0.3 in the step: they close
  // in by 0.6 and meet
  sim.addParticles(fluid, {8.55, 6.05, 6}, {-3, 0, 0});
  auto bounce = std::make_shared<cells::MembraneBounce>(pop, std::vector<int>{fluid});
  sim.addBoundary(bounce);
  sim.run(1);
  CHECK(sim.neighborList().built());
  CHECK(bounce->bounces() == 1);
  const auto xf = sim.positions(fluid);
  CHECK_FALSE(cells::insideCell(sim, *pop, 0, xf.data()));
  CHECK(sim.velocities(fluid)[0] > 0);
}

TEST_CASE("a deforming cell in a hot, sheared fluid: no particle changes side, momentum conserved") {
  for (double lambda : {0.5, 0.65}) {
    CAPTURE(lambda);
    auto s = cellInFluid(2, lambda);
    const long innerCount = static_cast<long>(s.sim->count(s.inner));
    REQUIRE(innerCount > 100);
    REQUIRE(wrongSide(s, s.inner, true) == 0);
    REQUIRE(wrongSide(s, s.outer, false) == 0);
    // a decaying shear flow, u_x = 2 sin(2 pi z / L), with no body force: the cell deforms in it
    auto& q = s.sim->particles();
    for (size_t i = 0; i < q.size(); ++i)
      if (q.species[i] == s.outer) q.vel[3 * i] += 2 * std::sin(2 * M_PI * q.pos[3 * i + 2] / 10);
    s.sim->invalidate();
    s.sim->prepare();
    const auto p0 = s.sim->momentum(-1);
    long wrong = 0;
    double membraneT = 0;
    for (int block = 0; block < 10; ++block) {
      s.sim->run(100);
      wrong += wrongSide(s, s.inner, true) + wrongSide(s, s.outer, false);
      membraneT += s.sim->temperature(s.membrane) / 10;
    }
    // the bounces neither heat nor cool the membrane: it takes the fluid's kBT = 1 (the mean of
    // ten samples of 642 vertices: noise about 1%)
    CHECK(membraneT == within(1.0, 0.05));
    const auto p1 = s.sim->momentum(-1);
    CHECK(wrong == 0);
    CHECK(s.bounce->bounces() > 500);  // about 950
    for (int a = 0; a < 3; ++a) CHECK(std::abs(p1[a] - p0[a]) < 1e-9);
    // the cell did deform: its vertices moved off the sphere
    double spread = 0;
    std::vector<Vec3> xv;
    std::vector<uint32_t> index;
    s.pop->gather(0, s.sim->box(), s.sim->particles(), xv, nullptr, index);
    Vec3 centre = Vec3::Zero();
    for (const auto& q : xv) centre += q / double(xv.size());
    for (const auto& q : xv) spread = std::max(spread, std::abs((q - centre).norm() - 2.5));
    CHECK(spread > 0.05);
    MESSAGE("lambda ", lambda, ": ", s.bounce->bounces(), " bounces, largest radial excursion ", spread,
            ", membrane kBT ", membraneT);
  }
}

TEST_CASE("the no-slip gamma: its plane integral against a sum over a lattice of vertices") {
  // I = int_0^rc h dh sum over a square lattice of vertices (spacing s, density 1/s^2) of
  // w^D(r) (x/r)^2, times s^2: a direct sum, independent of the closed form
  for (double k : {1.0, 0.25}) {
    const double rc = 1.5, s = 0.01;
    const int reach = int(rc / s) + 1;
    double sum = 0;
    const int heights = 300;
    for (int ih = 0; ih < heights; ++ih) {
      const double h = (ih + 0.5) * rc / heights;
      double plane = 0;
      for (int i = -reach; i <= reach; ++i)
        for (int j = -reach; j <= reach; ++j) {
          const double x = (i + 0.5) * s, y = (j + 0.5) * s, r = std::sqrt(x * x + y * y + h * h);
          if (r < rc) plane += std::pow(1 - r / rc, 2 * k) * x * x / (r * r);
        }
      sum += h * plane * s * s * rc / heights;
    }
    CAPTURE(k);
    CHECK(cells::planarDissipationIntegral(rc, k) == within(sum, 2e-3));
  }
  // k = 1: I = pi rc^4 / 240, so gamma = 240 eta / (pi n n_s rc^4)
  CHECK(cells::noSlipGamma(0.85, 3, 4, 1, 1) == doctest::Approx(240 * 0.85 / (M_PI * 3 * 4)));
  CHECK_THROWS_AS(cells::noSlipGamma(-1, 3, 4, 1, 1), Error);
  CHECK_THROWS_AS(cells::noSlipGamma(1, 3, 0, 1, 1), Error);
}

TEST_CASE("a cell pressed onto a wall: both bounce-backs in one step, no particle changes side") {
  // the wall bounces membrane vertices and fluid alike, the membrane bounces the fluid: a
  // particle moved by one of them has a path its velocity no longer tells
  auto s = cellInFluid(2, 0.5, true);
  REQUIRE(wrongSide(s, s.inner, true) == 0);
  REQUIRE(wrongSide(s, s.outer, false) == 0);
  long wrong = 0;
  // the cell reaches the wall: its lowest vertex comes to the surface (it moves off and back by
  // up to 0.3 from block to block), and never passes it
  double lowest = 1e9;
  for (int block = 0; block < 8; ++block) {
    s.sim->run(100);
    wrong += wrongSide(s, s.inner, true) + wrongSide(s, s.outer, false);
    std::vector<Vec3> xv;
    std::vector<uint32_t> index;
    s.pop->gather(0, s.sim->box(), s.sim->particles(), xv, nullptr, index);
    double now = 1e9;
    for (const auto& q : xv) now = std::min(now, q.z());
    lowest = std::min(lowest, now);
  }
  CHECK(wrong == 0);
  CHECK(lowest < 2.3);
  CHECK(lowest > 2.2 - 1e-9);
  MESSAGE("lowest vertex at z = ", lowest, " (the wall at 2.2), ", s.bounce->bounces(), " bounces");
}

TEST_CASE("a particle bounced next to a ridge ends outside the planes of both faces at the edge") {
  // An icosahedron (its neighbouring faces' normals 41.8 degrees apart) at rest; a particle
  // flies at one face and meets it 1e-9 of the face's height from an edge. It is put back on
  // the face, kept 1e-6 of the height inside it, off its surface: far enough off that it is also
  // over the plane of the face across the edge. Put 1e-7 off (until 2026-12-24) it was under that
  // plane, and a later step could meet that face from under it and bounce the particle inside.
  const auto ico = mesh::icosphere(0, 2.0);
  BareCell bare = bareCell(ico, 1);
  system::Simulation& sim = *bare.sim;
  const int fluid = bare.fluid, membrane = bare.membrane;
  auto pop = bare.pop;
  const auto xs = sim.positions(membrane);
  auto vertex = [&](int k) { return Vec3(xs[3 * k], xs[3 * k + 1], xs[3 * k + 2]); };
  const Vec3 centre = ico.centroid() + Vec3(6, 6, 6);
  auto outwardNormal = [&](const std::array<int, 3>& t) {
    Vec3 n = (vertex(t[1]) - vertex(t[0])).cross(vertex(t[2]) - vertex(t[0])).normalized();
    return (vertex(t[0]) - centre).dot(n) > 0 ? n : Vec3(-n);
  };
  // face A, its edge (a, b) and the face B across it
  const auto& faces = ico.triangles();
  const auto A = faces[0];
  const int a = A[0], b = A[1], c = A[2];
  int across = -1;
  for (size_t f = 1; f < faces.size(); ++f) {
    int shared = 0;
    for (int v : faces[f]) shared += (v == a || v == b);
    if (shared == 2) across = static_cast<int>(f);
  }
  REQUIRE(across > 0);
  const Vec3 nA = outwardNormal(A), nB = outwardNormal(faces[across]);
  CHECK(std::acos(nA.dot(nB)) * 180 / M_PI == within(41.81, 1e-3));
  // the meeting point: the edge's midpoint moved 1e-9 of the way to c
  const Vec3 mid = 0.5 * (vertex(a) + vertex(b));
  const Vec3 meet = mid + 1e-9 * (vertex(c) - mid);
  const Vec3 start = meet + 0.01 * nA;
  sim.addParticles(fluid, {start.x(), start.y(), start.z()},
                   {-2 * nA.x(), -2 * nA.y(), -2 * nA.z()});  // 0.02 in the step, through A
  auto bounce = std::make_shared<cells::MembraneBounce>(pop, std::vector<int>{fluid});
  sim.addBoundary(bounce);
  sim.run(1);
  REQUIRE(bounce->bounces() == 1);
  const auto xf = sim.positions(fluid);
  const Vec3 end(xf[0], xf[1], xf[2]);
  // the faces moved only by the particle's impulse (1e-4 of an edge or so): their planes now
  const auto now = sim.positions(membrane);
  auto at = [&](int k) { return Vec3(now[3 * k], now[3 * k + 1], now[3 * k + 2]); };
  const double overA = (end - at(a)).dot(nA), overB = (end - at(a)).dot(nB);
  MESSAGE("over the face met ", overA, ", over the face across the edge ", overB);
  CHECK(overA > 0);
  CHECK(overB > 0);
  CHECK_FALSE(cells::insideCell(sim, *pop, 0, xf.data()));
}

TEST_CASE("a particle bounced next to a sharp crease ends outside the cell") {
  // A particle flies down the valley of the bar and meets one face 1e-7 of its height from the
  // crease. Put back on the face 1e-4 of an edge off it (where every bounce puts it), it would
  // lie under the other face's plane, inside the cell (found in a 10 um tube at Ht 0.45, at a
  // crease bent by 97 degrees): the place is checked against the triangles around it and moved
  // into the face.
  const auto bar = test::chevronBar();
  BareCell bare = bareCell(bar, 1e6);  // faces that the particle does not move
  system::Simulation& sim = *bare.sim;
  const int fluid = bare.fluid, membrane = bare.membrane;
  auto pop = bare.pop;
  const auto xs = sim.positions(membrane);
  auto vertex = [&](int k) { return Vec3(xs[3 * k], xs[3 * k + 1], xs[3 * k + 2]); };
  const auto& faces = bar.triangles();
  int A = -1, B = -1;
  for (size_t f = 0; f < faces.size(); ++f) {
    auto has = [&](int v) { return faces[f][0] == v || faces[f][1] == v || faces[f][2] == v; };
    if (has(3) && has(9) && has(2)) A = static_cast<int>(f);
    if (has(3) && has(9) && has(10)) B = static_cast<int>(f);
  }
  REQUIRE((A >= 0 && B >= 0));
  auto normal = [&](int f) {
    const auto& t = faces[f];
    return (vertex(t[1]) - vertex(t[0])).cross(vertex(t[2]) - vertex(t[0])).normalized();
  };
  const Vec3 nA = normal(A), nB = normal(B);
  CHECK(std::acos(nA.dot(nB)) * 180 / M_PI == within(150.0, 1e-9));
  CHECK(nA.dot(vertex(10) - vertex(3)) > 0);  // a valley from outside
  const Vec3 mid = 0.5 * (vertex(3) + vertex(9));
  const Vec3 meet = mid + 1e-7 * (vertex(2) - mid);
  // in from the valley's opening, along its bisector
  const Vec3 out = (nA + nB).normalized();
  const Vec3 start = meet + 0.01 * out;
  REQUIRE_FALSE(cells::insideCell(sim, *pop, 0, start.data()));
  sim.addParticles(fluid, {start.x(), start.y(), start.z()},
                   {-2 * out.x(), -2 * out.y(), -2 * out.z()});
  auto bounce = std::make_shared<cells::MembraneBounce>(pop, std::vector<int>{fluid});
  sim.addBoundary(bounce);
  sim.run(1);
  REQUIRE(bounce->bounces() == 1);
  CHECK(bounce->movedOffCreases() == 1);
  const auto xf = sim.positions(fluid);
  const Vec3 end(xf[0], xf[1], xf[2]);
  MESSAGE("over the face met ", (end - vertex(3)).dot(nA), ", over the face across the crease ",
          (end - vertex(3)).dot(nB));
  CHECK((end - vertex(3)).dot(nA) > 0);
  CHECK((end - vertex(3)).dot(nB) > 0);
  CHECK_FALSE(cells::insideCell(sim, *pop, 0, xf.data()));
  // moved into the face by a small share of the way to its centroid
  CHECK((end - meet).norm() < 0.05 * (vertex(2) - vertex(3)).norm());
  // and it flies back up the valley: its velocity reversed against the still face
  const auto vf = sim.velocities(fluid);
  CHECK(Vec3(vf[0], vf[1], vf[2]).dot(out) == within(2.0, 1e-5));
}

TEST_CASE("split_inside and bounce_back check their arguments in core") {
  Params p("test");
  p.set("box", std::vector<double>{12, 12, 12});
  p.set("threads", 1.0);
  system::Simulation sim(p);
  const int outer = sim.addSpecies("outer", 1), inner = sim.addSpecies("inner", 1);
  const int membrane = sim.addSpecies("membrane", 1);
  cells::CellSetup setup;
  setup.mesh = mesh::icosphere(2, 2.0);
  setup.species = membrane;
  setup.terms = {};
  setup.centers = {{6, 6, 6}};
  auto pop = cells::addCells(sim, setup);
  CHECK_THROWS_WITH_AS(cells::splitInside(sim, *pop, outer, outer), doctest::Contains("the same species"), Error);
  CHECK_THROWS_WITH_AS(cells::splitInside(sim, *pop, membrane, inner), doctest::Contains("membrane's own"), Error);
  CHECK_THROWS_WITH_AS(cells::addBounceBack(sim, pop, {}), doctest::Contains("give the fluid species"), Error);
  CHECK_THROWS_WITH_AS(cells::addBounceBack(sim, pop, {9}), doctest::Contains("no species"), Error);
  cells::addBounceBack(sim, pop, {outer, inner});
  CHECK_THROWS_WITH_AS(cells::addBounceBack(sim, pop, {outer}), doctest::Contains("one bounce_back per population"), Error);
  CHECK(sim.boundaries().size() == 1);
}
