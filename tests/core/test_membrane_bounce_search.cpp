// The search for meetings of bounce-back (candidates listed by their distance from the triangles,
// the triangles kept binned over steps, the boxes and slabs that spare the cubic):
// - against brute force, every particle near a cell tested against every triangle of it with
//   sweptTriangleHit: with no forces at all, a step's paths are straight and known before the
//   step, so the particles that must bounce are known, and exactly those are moved, step after
//   step, on 1 and 2 threads;
// - the invariants each shortcut rests on, one by one: the kept bins list every triangle in every
//   bin its present box meets while the binning holds (and it stops holding beyond the slack), the
//   distance bound is the nearest triangle box's by brute force, and a triangle's box and slab
//   never turn away a path that meets it.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <set>

#include "core/cells/cell_assembly.hpp"
#include "core/cells/membrane_bounce.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/forces/pair/dpd.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"

using namespace hemo;
using mesh::Vec3;

namespace {

// The ids of the fluid particles whose straight path of this step meets a triangle of a cell
// moving straight, by brute force: each particle whose path comes within the cell's reach of its
// centre (the triangles lie inside the sphere through the furthest vertex) against each triangle.
std::set<uint32_t> bruteForceMeetings(const system::Simulation& sim,
                                      const cells::MembranePopulation& pop, int fluid, double dt) {
  const auto& p = sim.particles();
  const auto& box = sim.box();
  std::set<uint32_t> met;
  for (int c = 0; c < pop.cellCount(); ++c) {
    std::vector<Vec3> x, v;
    std::vector<uint32_t> index;
    pop.gather(c, box, p, x, &v, index);
    Vec3 centre = Vec3::Zero();
    for (const auto& q : x) centre += q / double(x.size());
    double radius = 0;
    for (size_t k = 0; k < x.size(); ++k)
      radius = std::max(radius, (x[k] - centre).norm() + dt * v[k].norm());
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.species[i] != fluid) continue;
      Vec3 p0, dp;
      for (int a = 0; a < 3; ++a) {
        p0[a] = centre[a] + box.minimumImage(a, p.pos[3 * i + a] - centre[a]);
        dp[a] = dt * p.vel[3 * i + a];
      }
      if ((p0 - centre).norm() > radius + dp.norm() + 1e-9) continue;
      for (const auto& tri : pop.mesh().triangles()) {
        const Vec3 d[3] = {dt * v[tri[0]], dt * v[tri[1]], dt * v[tri[2]]};
        cells::SweptHit hit;
        if (cells::sweptTriangleHit(p0.data(), dp.data(), x[tri[0]].data(), d[0].data(),
                                    x[tri[1]].data(), d[1].data(), x[tri[2]].data(), d[2].data(),
                                    hit)) {
          met.insert(p.id[i]);
          break;
        }
      }
    }
  }
  return met;
}

// Particles in a box around cells that move, spin and deform, with no forces, run 60 steps; each
// step's bounced particles are compared with brute force. Returns every particle's position and
// velocity at the end, by id, and counts the meetings and the particles that disagree.
struct SearchRun {
  long meetings = 0, wrong = 0, countsWrong = 0;
  std::vector<double> state;
};

SearchRun runSearch(int threads, int cellCount, double radius, const std::vector<double>& boxSize) {
  const double dt = 0.05;
  Params params;
  params.set("box", boxSize);
  params.set("dt", dt);
  params.set("threads", double(threads));
  // room for the few particles that bounces between the moving triangles speed up
  params.set("max_displacement", 2.0);
  system::Simulation sim(params);
  // heavy vertices: the bounces' kicks hardly change their velocities
  const int fluid = sim.addSpecies("fluid", 1), membrane = sim.addSpecies("membrane", 1000);
  // a pair force of no strength: the neighbour list is built (the candidates come from its
  // view of the particles), and every path is straight
  sim.dpd().set(fluid, fluid, forces::DpdCoefficients::make(0, 0, 0, 1, 1));
  auto sphere = mesh::icosphere(3, radius);  // 642 vertices, 1280 triangles
  cells::CellSetup cell;
  cell.name = "cell";
  cell.mesh = sphere;
  cell.species = membrane;
  cell.terms = {};
  // in a row along x, alternately low and high in y, the first across the periodic boundary
  for (int k = 0; k < cellCount; ++k)
    cell.centers.push_back(sphere.centroid() + Vec3(0.85 * radius + 1.55 * radius * k,
                                                    0.25 * boxSize[1] + 0.5 * boxSize[1] * (k % 2),
                                                    0.5 * boxSize[2] + 0.5 * k));
  auto pop = cells::addCells(sim, cell);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  std::vector<double> x, v;
  for (int i = 0; i < int(3 * boxSize[0] * boxSize[1] * boxSize[2]); ++i)
    for (int a = 0; a < 3; ++a) {
      x.push_back(uniform(rng) * boxSize[a]);
      v.push_back(normal(rng));
    }
  sim.addParticles(fluid, x, v);
  // each cell moves and spins as a whole, and its vertices wander a little on top: the cells
  // move and deform but stay whole. For 20 steps the velocities are set anew before each step
  // (which rebuilds the neighbour list every step), then kept for 40 without the wander (whose
  // folds would trap and speed up particles; the list is rebuilt when the particles have moved
  // far enough, and the paths reach further from where it saw them)
  std::vector<Vec3> drift(cellCount), spin(cellCount);
  for (int c = 0; c < cellCount; ++c) {
    drift[c] = 0.2 * Vec3(normal(rng), normal(rng), normal(rng));
    spin[c] = (0.2 / radius) * Vec3(normal(rng), normal(rng), normal(rng));  // 0.2 at the surface
  }
  auto setVertexVelocities = [&](double wander) {
    std::vector<double> vm;
    for (int c = 0; c < cellCount; ++c) {
      std::vector<Vec3> xc;
      std::vector<uint32_t> index;
      pop->gather(c, sim.box(), sim.particles(), xc, nullptr, index);
      Vec3 centre = Vec3::Zero();
      for (const auto& q : xc) centre += q / double(xc.size());
      for (const auto& q : xc) {
        const Vec3 u = drift[c] + spin[c].cross(q - centre) +
                       wander * Vec3(normal(rng), normal(rng), normal(rng));
        vm.insert(vm.end(), {u[0], u[1], u[2]});
      }
    }
    sim.setVelocities(membrane, vm);
  };
  setVertexVelocities(0.05);
  auto bounce = std::make_shared<cells::MembraneBounce>(pop, std::vector<int>{fluid});
  sim.addBoundary(bounce);
  sim.prepare();
  SearchRun run;
  const auto& p = sim.particles();
  for (int step = 0; step < 60; ++step) {
    if (step > 0 && step < 20) setVertexVelocities(step < 19 ? 0.05 : 0.0);
    const auto expected = bruteForceMeetings(sim, *pop, fluid, dt);
    // where each fluid particle ends without a bounce
    std::vector<double> straight(3 * p.indexOfId.size(), 0);
    for (size_t i = 0; i < p.size(); ++i)
      for (int a = 0; a < 3; ++a)
        straight[3 * p.id[i] + a] = p.pos[3 * i + a] + dt * p.vel[3 * i + a];
    const long before = bounce->bounces();
    sim.run(1);
    if (bounce->bounces() - before != long(expected.size())) ++run.countsWrong;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.species[i] != fluid) continue;
      double moved = 0;
      for (int a = 0; a < 3; ++a)
        moved = std::max(moved, std::abs(sim.box().minimumImage(
                                    a, p.pos[3 * i + a] - straight[3 * p.id[i] + a])));
      const bool bounced = moved > 1e-12;
      if (bounced != (expected.count(p.id[i]) == 1)) ++run.wrong;
    }
    run.meetings += long(expected.size());
  }
  run.state.assign(6 * p.indexOfId.size(), 0);
  for (size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      run.state[6 * p.id[i] + a] = p.pos[3 * i + a];
      run.state[6 * p.id[i] + 3 + a] = p.vel[3 * i + a];
    }
  return run;
}

}  // namespace

TEST_CASE("bounce-back finds exactly the meetings that brute force finds, step after step") {
  // five small cells (shared among the threads), and one large cell whose many candidates are
  // shared among them
  struct Layout {
    int cells;
    double radius;
    std::vector<double> box;
  };
  for (const Layout& layout : {Layout{5, 2.0, {16, 12, 12}}, Layout{1, 5.0, {22, 22, 22}}}) {
    CAPTURE(layout.cells);
    std::vector<double> first;
    for (int threads : {1, 2}) {
      CAPTURE(threads);
      const SearchRun run = runSearch(threads, layout.cells, layout.radius, layout.box);
      MESSAGE(layout.cells, " cells, ", threads, " threads: ", run.meetings,
              " meetings in 60 steps");
      CHECK(run.wrong == 0);
      CHECK(run.countsWrong == 0);
      CHECK(run.meetings > 1000);  // 30-60 a step: the search is exercised
      if (threads == 1)
        first = run.state;
      else
        CHECK(run.state == first);  // bitwise the same on 2 threads
    }
  }
}

TEST_CASE(
    "the triangles' bins list every triangle in every bin its box meets, while the binning holds") {
  const auto sphere = mesh::icosphere(2, 2.0);
  const auto& triangles = sphere.triangles();
  const double edge = sphere.edgeLengths().mean;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> symmetric(-1, 1);
  cells::CellPath cell;
  for (const auto& x : sphere.vertices()) {
    cell.now.push_back(x);
    cell.before.push_back(x + 0.02 * Vec3(symmetric(rng), symmetric(rng), symmetric(rng)));
  }
  cells::TriangleSweeps sweeps;
  sweeps.compute(triangles, cell);
  cells::TriangleBins bins;
  bins.build(cell, sweeps, 0.5 * edge, 0.06 * edge);
  CHECK(bins.holds(cell, sweeps.hair));
  long missing = 0, held = 0, refused = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // every vertex moved up to `reach` along each axis from where it was binned (the start of
    // the step too), to the corners of that cube at the end: just inside the slack (less the
    // hair) in the first half of the trials; in the second, one vertex, at one end of the step,
    // a little beyond it along one axis
    const double reach = 0.999 * bins.slack - 2e-6;
    cells::CellPath moved;
    for (const auto& x : bins.binnedAt) {
      moved.now.push_back(x +
                          reach * Vec3(symmetric(rng), symmetric(rng), symmetric(rng)).cwiseSign());
      moved.before.push_back(x + reach * Vec3(symmetric(rng), symmetric(rng), symmetric(rng)));
    }
    if (trial >= 100) {
      const size_t k = rng() % moved.now.size();
      auto& x = (trial % 2 ? moved.now : moved.before)[k];
      x[trial % 3] = bins.binnedAt[k][trial % 3] + 1.01 * bins.slack;
    }
    cells::TriangleSweeps now;
    now.compute(triangles, moved);
    if (!bins.holds(moved, now.hair)) {
      ++refused;
      continue;
    }
    ++held;
    for (size_t t = 0; t < triangles.size(); ++t) {
      const auto& box = now.boxes[t];
      for (int a = 0; a < 3; ++a)
        if (box[a] < bins.lo[a] || box[3 + a] > bins.hi[a]) ++missing;
      for (int i = bins.bin(0, box[0]); i <= bins.bin(0, box[3]); ++i)
        for (int j = bins.bin(1, box[1]); j <= bins.bin(1, box[4]); ++j)
          for (int k = bins.bin(2, box[2]); k <= bins.bin(2, box[5]); ++k) {
            const size_t b = bins.flat(i, j, k);
            bool listed = false;
            for (int m = bins.start[b]; m < bins.start[b + 1] && !listed; ++m)
              listed = bins.members[m] == int(t);
            if (!listed) ++missing;
          }
    }
  }
  CHECK(held == 100);
  CHECK(refused == 100);
  CHECK(missing == 0);
}

TEST_CASE("the distance bound of the candidates: the nearest triangle box, by brute force") {
  // and the candidate's own triangles: every box within the limit, once, at its distance
  const auto sphere = mesh::icosphere(2, 2.0);
  const auto& triangles = sphere.triangles();
  std::vector<Vec3> x(sphere.vertices().begin(), sphere.vertices().end());
  const cells::TriangleBoxGrid grid(triangles, x, sphere.edgeLengths().mean);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> symmetric(-3, 3);
  const double limit = 0.525;
  long wrong = 0, near = 0, listedWrong = 0, listed = 0;
  std::vector<std::pair<int, double>> within;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 p(symmetric(rng), symmetric(rng), symmetric(rng));
    double best = HUGE_VAL;
    std::vector<std::pair<int, double>> expected;
    for (size_t t = 0; t < triangles.size(); ++t) {
      const auto& tri = triangles[t];
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double lo = std::min({x[tri[0]][a], x[tri[1]][a], x[tri[2]][a]});
        const double hi = std::max({x[tri[0]][a], x[tri[1]][a], x[tri[2]][a]});
        const double d = std::max({0.0, lo - p[a], p[a] - hi});
        d2 += d * d;
      }
      best = std::min(best, std::sqrt(d2));
      if (std::sqrt(d2) <= limit) expected.push_back({int(t), std::sqrt(d2)});
    }
    grid.within(p, limit, within);
    listed += long(within.size());
    if (within.size() != expected.size()) {
      ++listedWrong;
    } else {
      for (size_t k = 0; k < within.size(); ++k)
        if (within[k].first != expected[k].first ||
            std::abs(within[k].second - expected[k].second) > 1e-12)
          ++listedWrong;
    }
    const double bound = grid.lowerBound(p, limit);
    if (best <= limit) {
      ++near;
      if (std::abs(bound - best) > 1e-12) ++wrong;
    } else if (bound != HUGE_VAL) {
      ++wrong;
    }
  }
  CHECK(near > 300);
  CHECK(wrong == 0);
  CHECK(listed > 1000);
  CHECK(listedWrong == 0);
}

TEST_CASE("a triangle's box and slab over the step never turn away a path that meets it") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0, 1), symmetric(-1, 1);
  auto random = [&](double scale) -> Vec3 {
    return scale * Vec3(symmetric(rng), symmetric(rng), symmetric(rng));
  };
  const std::vector<std::array<int, 3>> triangle = {{0, 1, 2}};
  long meetings = 0, turnedAway = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    cells::CellPath cell;
    for (int v = 0; v < 3; ++v) {
      cell.before.push_back(random(1.0));
      cell.now.push_back(cell.before.back() + random(0.3));  // moving and turning
    }
    // a path through a point of the triangle at a time t of the step, or near it
    const double t = unit(rng), wb = unit(rng), wc = (1 - wb) * unit(rng);
    const double w[3] = {1 - wb - wc, wb, wc};
    Vec3 meet = Vec3::Zero();
    for (int v = 0; v < 3; ++v) meet += w[v] * ((1 - t) * cell.before[v] + t * cell.now[v]);
    meet += random(trial % 2 ? 0.0 : 0.05);
    const Vec3 dp = random(0.5), p0 = meet - t * dp, p1 = p0 + dp;
    const Vec3 da[3] = {cell.now[0] - cell.before[0], cell.now[1] - cell.before[1],
                        cell.now[2] - cell.before[2]};
    cells::SweptHit hit;
    if (!cells::sweptTriangleHit(p0.data(), dp.data(), cell.before[0].data(), da[0].data(),
                                 cell.before[1].data(), da[1].data(), cell.before[2].data(),
                                 da[2].data(), hit))
      continue;
    ++meetings;
    cells::TriangleSweeps sweeps;
    sweeps.compute(triangle, cell);
    const auto& box = sweeps.boxes[0];
    const Vec3 lo = p0.cwiseMin(p1), hi = p0.cwiseMax(p1);
    for (int a = 0; a < 3; ++a)
      if (hi[a] < box[a] || lo[a] > box[3 + a]) ++turnedAway;
    const auto& slab = sweeps.slabs[0];
    const Vec3 n(slab.n[0], slab.n[1], slab.n[2]);
    if (std::max(n.dot(p0), n.dot(p1)) < slab.low || std::min(n.dot(p0), n.dot(p1)) > slab.high)
      ++turnedAway;
  }
  CHECK(meetings > 8000);
  CHECK(turnedAway == 0);
}
