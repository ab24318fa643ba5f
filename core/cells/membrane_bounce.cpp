#include "core/cells/membrane_bounce.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/base/error.hpp"
#include "core/base/parallel_failure.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/cells/surface_side.hpp"
#include "core/system/simulation.hpp"

namespace hemo::cells {

namespace {

// How far off the surface a bounced particle is put, on the side it came from, as a share of
// the longest edge of the triangle it met. The point is kept inside the triangle by weights of
// at least kMinimumWeight, so it may lie that share of the triangle's height from an edge; next
// to a ridge of the surface (the neighbour across that edge bent away by an angle theta) it is
// on its side of the neighbour's plane too only if the offset exceeds that distance times
// tan(theta). With 1e-7 of a model length it was not beyond 13 degrees: a plasma particle at a
// 27-degree ridge of a resting cell, put on the triangle's side but under its neighbour's plane,
// met the neighbour from under it in the next step and was bounced into the cell. 100 times the
// weight's share holds to 89 degrees (tests/core/test_membrane_bounce.cpp, "next to a ridge").
// Beyond that (a crease of a crowded cell bent by 97 degrees put a plasma particle 3e-6 from it
// inside the cell, in a 10 um tube at Ht 0.45) the place is checked, below.
constexpr double kMinimumWeight = 1e-6;
constexpr double kOffsetShare = 1e-4;
// A place closer to an edge of its triangle than this many offsets is checked against the
// triangles around (sideOfSurface); a place that lies on the other side is moved into the
// triangle, towards its centroid by these shares of the way, until it lies on the particle's side.
// Off a crease bent by beta the offset keeps the side at a distance of offset |cot beta| from it:
// 100 offsets covers bends to 179.4 degrees.
constexpr double kCheckedOffsets = 100;
constexpr double kTowardsCentroid[] = {0.01, 0.05, 0.25, 1};

}  // namespace

MembraneBounce::MembraneBounce(std::shared_ptr<const MembranePopulation> population, std::vector<int> species)
    : population_(std::move(population)), species_(std::move(species)) {
  if (!population_) fail("membrane bounce-back: no cell population");
  if (species_.empty()) fail("membrane bounce-back: no species to bounce");
  for (int s : species_)
    if (s == population_->species())
      fail("membrane bounce-back: the membrane's own species cannot be bounced on it");
  // the bins are sized by the edges: a few triangles each, and most of a cell's box empty
  meanEdge_ = std::max(population_->mesh().edgeLengths().mean, 1e-6);
  fans_ = VertexFans(population_->mesh().triangles(), population_->mesh().vertexCount());
}

std::string MembraneBounce::name() const { return "bounce_back " + population_->name(); }

void MembraneBounce::afterRebuild(system::Simulation& sim) {
  if (sim.domain()) {
    // over several ranks a cell is sent whole to every rank that one of its vertices lies
    // within the pair reach (cutoff + skin) of (domain.hpp). A particle of that rank that meets
    // a triangle is within edge / sqrt(3) of one of its vertices (the circumradius of an acute
    // triangle, with the longest edge), and each has moved at most half the skin since the
    // build: so an edge, stretched by half, must stay within sqrt(3) cutoffs
    const double edge = population_->mesh().edgeLengths().max, cutoff = sim.neighborList().cutoff();
    if (1.5 * edge > std::sqrt(3.0) * cutoff)
      fail("bounce_back: over several MPI ranks the membranes' edges (up to ", edge,
           " in the mesh) must be shorter than 1.15 times the pair cutoff ", cutoff,
           ": use a finer mesh or run on one rank");
  }
  listCandidates(sim, (1 + 2 * kStepAllowance) * sim.skin());
}

void MembraneBounce::listCandidates(system::Simulation& sim, double margin) {
  const auto& p = sim.particles();
  const auto& box = sim.box();
  const int cells = population_->cellCount();
  candidates_.assign(cells, {});
  candidateDistance_.assign(cells, {});
  pairStart_.assign(cells, {});
  pairTriangle_.assign(cells, {});
  pairDistance_.assign(cells, {});
  const auto& neighbours = sim.neighborList();
  const float* ref = neighbours.reference().data();
  listedFromReference_ = neighbours.built() && neighbours.reference().size() == p.pos.size();
  // without the list's view of the particles, every particle of the bounced species is a
  // candidate of every cell (until the next rebuild)
  const bool all = !listedFromReference_;
  listedMargin_ = margin;
  if (cells == 0) return;
  // where the list saw particle i
  auto seen = [&](size_t i, int a) { return all ? p.pos[3 * i + a] : double(ref[3 * i + a]); };
  std::vector<bool> bounced(sim.speciesCount(), false);
  for (int s : species_) bounced.at(s) = true;
  // over several ranks: this rank bounces its own particles, off the cells it holds (its own,
  // and the others' sent whole as ghosts)
  const bool cut = !p.ghost.empty();
  // one cell's candidates (the cells are listed in parallel: each writes its own lists)
  auto listCell = [&](int c, std::vector<Vec3>& x, std::vector<uint32_t>& index) {
    if (cut) {
      const uint32_t first = population_->firstId(c);
      if (first >= p.indexOfId.size() || p.indexOfId[first] == UINT32_MAX) return;
    }
    population_->gather(c, box, p, x, nullptr, index);
    // the gathered image of each vertex, where the list saw it
    for (size_t k = 0; k < x.size(); ++k)
      for (int a = 0; a < 3; ++a) x[k][a] += seen(index[k], a) - p.pos[3 * size_t(index[k]) + a];
    Vec3 lo = x[0], hi = x[0];
    for (const auto& v : x) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Vec3 centre = 0.5 * (lo + hi);
    auto& list = candidates_[c];
    auto& distance = candidateDistance_[c];
    if (all) {
      for (size_t i = 0; i < p.size(); ++i)
        if (bounced[p.species[i]] && !(cut && p.ghost[i])) list.push_back(static_cast<uint32_t>(i));
      distance.assign(list.size(), 0.0);
      return;
    }
    // within the margin of its triangles' boxes (the grid turns away a point beyond the margin
    // of the cell's box at once), each with its triangles within the margin: a step tests
    // those, read in order, where a look-up in the bins would read them from all over the bins
    const TriangleBoxGrid grid(population_->mesh().triangles(), x, meanEdge_);
    auto& start = pairStart_[c];
    auto& pairTriangle = pairTriangle_[c];
    auto& pairDistance = pairDistance_[c];
    start.push_back(0);
    std::vector<std::pair<int, double>> near;
    for (size_t i = 0; i < p.size(); ++i) {
      if (!bounced[p.species[i]] || (cut && p.ghost[i])) continue;
      Vec3 q;
      for (int a = 0; a < 3; ++a) q[a] = centre[a] + box.minimumImage(a, seen(i, a) - centre[a]);
      grid.within(q, margin, near);
      if (near.empty()) continue;
      double d = HUGE_VAL;
      for (const auto& [t, dt] : near) {
        d = std::min(d, dt);
        float f = static_cast<float>(dt);
        if (double(f) > dt) f = std::nextafter(f, 0.0f);  // a lower bound still
        pairTriangle.push_back(t);
        pairDistance.push_back(f);
      }
      list.push_back(static_cast<uint32_t>(i));
      distance.push_back(d);
      start.push_back(static_cast<uint32_t>(pairTriangle.size()));
    }
  };
  // an error inside the threads (a missing vertex) is carried out of them and raised after
  ParallelFailure failure;
#pragma omp parallel num_threads(cells > 1 ? sim.threads() : 1)
  {
    std::vector<Vec3> x;
    std::vector<uint32_t> index;
#pragma omp for schedule(dynamic)
    for (int c = 0; c < cells; ++c) failure.run([&] { listCell(c, x, index); });
  }
  failure.rethrow();
}

namespace {

// The square of how far particle i's path of the step (its start or its end, the further) is
// from where the neighbour list saw it.
inline double squaredPathReach(const float* ref, const double* positionBefore, const double* pos,
                               size_t i) {
  double before = 0, after = 0;
  for (int a = 0; a < 3; ++a) {
    const double r = ref[3 * i + a], b = positionBefore[3 * i + a] - r, e = pos[3 * i + a] - r;
    before += b * b;
    after += e * e;
  }
  return std::max(before, after);
}

}  // namespace

double MembraneBounce::pathReach(const system::Simulation& sim, const Drift& drift) const {
  const auto& p = sim.particles();
  const float* ref = sim.neighborList().reference().data();
  const size_t n = p.size();
  double reach2 = 0;
#pragma omp parallel for reduction(max : reach2) schedule(static) num_threads(sim.threads())
  for (size_t i = 0; i < n; ++i)
    reach2 = std::max(reach2, squaredPathReach(ref, drift.positionBefore, p.pos.data(), i));
  return std::sqrt(reach2);
}

namespace {

struct Meeting {
  uint32_t particle;
  int cell, triangle;
  SweptHit hit;
};

}  // namespace

namespace {

// Particle i's path during the step in the frame of the gathered cell: from po to pn (dp), in
// the box from pl to ph.
struct Path {
  Vec3 po, pn, dp, pl, ph;
};

Path pathOf(uint32_t i, const system::Box& box, const system::Particles& p,
            const double* positionBefore, const CellPath& cell) {
  Path path;
  for (int a = 0; a < 3; ++a) {
    path.pn[a] = cell.origin[a] + box.minimumImage(a, p.pos[3 * size_t(i) + a] - cell.origin[a]);
    path.dp[a] = p.pos[3 * size_t(i) + a] - positionBefore[3 * size_t(i) + a];
  }
  path.po = path.pn - path.dp;
  path.pl = path.po.cwiseMin(path.pn);
  path.ph = path.po.cwiseMax(path.pn);
  return path;
}

// Whether the path meets triangle t of the cell, earlier than `best` (or as early, and t is the
// lower-numbered triangle): then `best` becomes that meeting.
inline void meetTriangle(int t, const Path& path, const CellPath& cell,
                         const TriangleSweeps& sweeps,
                         const std::vector<std::array<int, 3>>& triangles, Meeting& best) {
  const Vec3 &pl = path.pl, &ph = path.ph, &po = path.po, &pn = path.pn;
  const auto& tb = sweeps.boxes[t];
  if (ph[0] < tb[0] || ph[1] < tb[1] || ph[2] < tb[2] || pl[0] > tb[3] || pl[1] > tb[4] ||
      pl[2] > tb[5])
    return;
  const auto& slab = sweeps.slabs[t];
  const double so = slab.n[0] * po[0] + slab.n[1] * po[1] + slab.n[2] * po[2],
               sn = slab.n[0] * pn[0] + slab.n[1] * pn[1] + slab.n[2] * pn[2];
  if (std::max(so, sn) < slab.low || std::min(so, sn) > slab.high) return;
  const auto& xn = cell.now;
  const auto& xo = cell.before;
  const auto& tri = triangles[t];
  const Vec3 da = xn[tri[0]] - xo[tri[0]], db = xn[tri[1]] - xo[tri[1]],
             dc = xn[tri[2]] - xo[tri[2]];
  SweptHit hit;
  if (sweptTriangleHit(po.data(), path.dp.data(), xo[tri[0]].data(), da.data(), xo[tri[1]].data(),
                       db.data(), xo[tri[2]].data(), dc.data(), hit) &&
      (hit.t < best.hit.t || (hit.t == best.hit.t && t < best.triangle)))
    best = {best.particle, best.cell, t, hit};
}

// The earliest meeting of particle i with a triangle of cell c during the step (triangle -1 if
// none; of two meetings at the same time, the lower-numbered triangle's), its triangles looked
// up in the cell's bins.
Meeting earliestMeeting(uint32_t i, int c, const system::Box& box, const system::Particles& p,
                        const double* positionBefore, const CellPath& cell,
                        const TriangleBins& bins, const TriangleSweeps& sweeps,
                        const std::vector<std::array<int, 3>>& triangles) {
  const Path path = pathOf(i, box, p, positionBefore, cell);
  Meeting best{i, c, -1, {2, 0, 0, 0, 0}};
  if ((path.pl.array() > bins.hi.array()).any() || (path.ph.array() < bins.lo.array()).any())
    return best;
  int b0[3], b1[3];
  for (int a = 0; a < 3; ++a) {
    b0[a] = bins.bin(a, path.pl[a]);
    b1[a] = bins.bin(a, path.ph[a]);
  }
  for (int bi = b0[0]; bi <= b1[0]; ++bi)
    for (int bj = b0[1]; bj <= b1[1]; ++bj)
      for (int bk = b0[2]; bk <= b1[2]; ++bk) {
        const size_t b = bins.flat(bi, bj, bk);
        for (int m = bins.start[b]; m < bins.start[b + 1]; ++m)
          meetTriangle(bins.members[m], path, cell, sweeps, triangles, best);
      }
  return best;
}

}  // namespace

void MembraneBounce::afterDrift(system::Simulation& sim, Drift& drift) {
  // A particle meets a triangle during the step only if its path comes within the path's reach
  // of where the list saw it and so do the triangle's vertices: the candidates listed then
  // within twice that reach of the triangles are all there can be. A step that reaches further
  // than the listing's margin (a particle moved faster than the allowance) lists them again,
  // with the room it needs.
  //
  // Each candidate is then held to its own bound: its path is within r_i (its start or its end,
  // the further) of where the list saw it, and a point of a triangle within r_c (the furthest
  // vertex of its cell) of where the list saw the triangle, so a candidate that the list saw
  // further than r_i + r_c from the cell's triangles meets none of them.
  const auto& neighbours = sim.neighborList();
  // a candidate further than this from the triangles, where the list saw both, meets none
  double within = HUGE_VAL;
  // floats of the list's view: a hair for their rounding
  const double hair = 1e-6 * (sim.box().length(0) + sim.box().length(1) + sim.box().length(2));
  const bool viewed =
      neighbours.built() && neighbours.reference().size() == sim.particles().pos.size();
  if (!viewed) {
    listCandidates(sim, 0);  // no view of the particles: every one is a candidate
  } else {
    const double reach = pathReach(sim, drift) + 2 * hair;
    // the meeting point on the triangle is within `reach` of where the list saw the triangle
    // (each vertex is), and the particle within `reach` of where it saw the particle
    within = 2 * reach * (1 + 1e-6);
    if (!listedFromReference_ || within > listedMargin_)
      listCandidates(sim, std::max((1 + 2 * kStepAllowance) * sim.skin(), within + sim.skin()));
  }
  auto& p = sim.particles();
  const auto& box = sim.box();
  const auto& triangles = population_->mesh().triangles();
  const int cells = std::min<int>(population_->cellCount(), static_cast<int>(candidates_.size()));
  std::vector<CellPath> paths(cells);
  std::vector<std::vector<Meeting>> found(cells);
  // One cell: its path during the step, its triangles binned, and the earliest meeting of each
  // of its candidates, in the candidates' order; a cell's candidates are shared among the
  // threads when there are fewer cells than threads
  bins_.resize(cells);
  const float* ref = viewed ? neighbours.reference().data() : nullptr;
  // how far particle i's path (its start or its end) is from where the list saw it
  auto ownReach = [&](size_t i) {
    return std::sqrt(squaredPathReach(ref, drift.positionBefore, p.pos.data(), i));
  };
  auto oneCell = [&](int c, TriangleSweeps& sweeps, int threads) {
    CellPath& cell = paths[c];
    population_->gather(c, box, p, cell.now, nullptr, cell.index);
    cell.before.resize(cell.now.size());
    for (size_t k = 0; k < cell.now.size(); ++k)
      for (int a = 0; a < 3; ++a) {
        // the same image as the gathered vertex: the displacement of this step
        const size_t at = 3 * size_t(cell.index[k]) + a;
        cell.before[k][a] = cell.now[k][a] - (p.pos[at] - drift.positionBefore[at]);
      }
    sweeps.compute(triangles, cell);
    cell.origin = 0.5 * (sweeps.lo + sweeps.hi);
    // with the candidates' own triangles listed the bins are not needed
    const bool paired = ref && !pairStart_[c].empty();
    TriangleBins& bins = bins_[c];
    if (!paired && !bins.holds(cell, sweeps.hair))
      bins.build(cell, sweeps, kBinEdges * meanEdge_, kSlackEdges * meanEdge_);
    const auto& list = candidates_[c];
    const auto& distance = candidateDistance_[c];
    // r_c: the furthest of the cell's vertices from where the list saw it
    double cellReach = 0;
    if (paired)
      for (uint32_t i : cell.index) cellReach = std::max(cellReach, ownReach(i));
    std::vector<std::vector<Meeting>> parts(threads);
    ParallelFailure failure;  // (the parts grow)
#pragma omp parallel for schedule(static) num_threads(list.size() > 2048 ? threads : 1)
    for (size_t q = 0; q < list.size(); ++q) {
      if (distance[q] > within) continue;
      Meeting best{list[q], c, -1, {2, 0, 0, 0, 0}};
      if (paired) {
        const double bound = (ownReach(list[q]) + cellReach + 4 * hair) * (1 + 1e-6);
        if (distance[q] > bound) continue;
        const Path path = pathOf(list[q], box, p, drift.positionBefore, cell);
        for (uint32_t m = pairStart_[c][q]; m < pairStart_[c][q + 1]; ++m)
          if (pairDistance_[c][m] <= bound)
            meetTriangle(pairTriangle_[c][m], path, cell, sweeps, triangles, best);
      } else {
        best = earliestMeeting(list[q], c, box, p, drift.positionBefore, cell, bins, sweeps,
                               triangles);
      }
      if (best.triangle >= 0) {
#ifdef _OPENMP
        failure.run([&] { parts[omp_get_thread_num()].push_back(best); });
#else
        parts[0].push_back(best);
#endif
      }
    }
    failure.rethrow();
    for (auto& f : parts) found[c].insert(found[c].end(), f.begin(), f.end());
  };
  const int threads = sim.threads();
  if (cells >= 2 * threads) {
    // an error inside the threads (a missing vertex) is carried out of them and raised after
    ParallelFailure failure;
#pragma omp parallel num_threads(threads)
    {
      TriangleSweeps sweeps;
#pragma omp for schedule(dynamic)
      for (int c = 0; c < cells; ++c) {
        if (candidates_[c].empty()) continue;
        failure.run([&] { oneCell(c, sweeps, 1); });
      }
    }
    failure.rethrow();
  } else {
    TriangleSweeps sweeps;
    for (int c = 0; c < cells; ++c)
      if (!candidates_[c].empty()) oneCell(c, sweeps, threads);
  }
  std::vector<Meeting> meetings;
  for (auto& f : found) meetings.insert(meetings.end(), f.begin(), f.end());
  if (meetings.empty()) return;
  // the earliest meeting of each particle, applied in a fixed order (any thread count)
  std::sort(meetings.begin(), meetings.end(), [](const Meeting& a, const Meeting& b) {
    if (a.particle != b.particle) return a.particle < b.particle;
    return a.hit.t != b.hit.t ? a.hit.t < b.hit.t : a.cell < b.cell;
  });
  uint32_t last = UINT32_MAX;
  for (const Meeting& m : meetings) {
    if (m.particle == last) continue;  // a later meeting of a particle already bounced
    last = m.particle;
    const CellPath& cell = paths[m.cell];
    bounce(sim, drift, m.particle, triangles[m.triangle], cell.now, cell.index, cell.origin, m.hit);
  }
}

void MembraneBounce::bounce(system::Simulation& sim, Drift& drift, uint32_t particle,
                            const std::array<int, 3>& tri, const std::vector<Vec3>& xn,
                            const std::vector<uint32_t>& vertexIndex, const Vec3& origin,
                            const SweptHit& hit) {
  auto& p = sim.particles();
  const auto& box = sim.box();
  double* vh = drift.velocityHalf;
  double* vp = drift.velocityPredicted;
  const double vertexMass = sim.species(population_->species()).mass;
  const double w[3] = {hit.wa, hit.wb, hit.wc};
  const size_t i = particle;
  const double mass = sim.species(p.species[i]).mass;
  // the velocity of the triangle's point where they met - from the vertices' present velocities,
  // which earlier bounces of this step may have changed - and the side the particle came from
  Vec3 U = Vec3::Zero();
  for (int v = 0; v < 3; ++v)
    for (int a = 0; a < 3; ++a) U[a] += w[v] * vh[3 * size_t(vertexIndex[tri[v]]) + a];
  Vec3 pn;
  for (int a = 0; a < 3; ++a) pn[a] = origin[a] + box.minimumImage(a, p.pos[3 * i + a] - origin[a]);
  const double side = hit.side;  // of the triangle's plane, just before they met
  // the end of the step: on the triangle where it is then (weights kept a little inside it),
  // a small share of its size off its surface on the particle's side (kOffsetShare says why)
  double wc[3], total = 0;
  for (int v = 0; v < 3; ++v) total += (wc[v] = std::max(w[v], kMinimumWeight));
  Vec3 onTriangle = Vec3::Zero();
  for (int v = 0; v < 3; ++v) onTriangle += (wc[v] / total) * xn[tri[v]];
  const Vec3 crossNew = (xn[tri[1]] - xn[tri[0]]).cross(xn[tri[2]] - xn[tri[0]]);
  const Vec3 normalNew = crossNew.normalized();
  // the squares of the edges opposite vertices 2, 0 and 1
  const double edge2[3] = {(xn[tri[1]] - xn[tri[0]]).squaredNorm(),
                           (xn[tri[2]] - xn[tri[1]]).squaredNorm(),
                           (xn[tri[0]] - xn[tri[2]]).squaredNorm()};
  const double longestEdge = std::sqrt(std::max({edge2[0], edge2[1], edge2[2]}));
  const double offset = kOffsetShare * longestEdge;
  Vec3 end = onTriangle + side * offset * normalNew;
  // next to an edge of the triangle, where a neighbour bent by more than 89 degrees may put that
  // place on the other side of the surface: checked, and moved into the triangle until it is on
  // the particle's side (kCheckedOffsets). The place's distance from the edge opposite vertex v
  // is its weight there times the triangle's height over that edge.
  const double twiceArea = crossNew.norm();
  double nearestEdge = HUGE_VAL;
  for (int v = 0; v < 3; ++v)
    nearestEdge = std::min(nearestEdge, wc[v] / total * twiceArea / std::sqrt(edge2[(v + 1) % 3]));
  if (nearestEdge < kCheckedOffsets * offset) {
    patch_.clear();
    for (int v = 0; v < 3; ++v) patch_.insert(patch_.end(), fans_.begin(tri[v]), fans_.end(tri[v]));
    const auto& triangles = population_->mesh().triangles();
    if (sideOfSurface(end, patch_, triangles, fans_, xn) != side) {
      ++movedOffCreases_;
      for (double share : kTowardsCentroid) {
        Vec3 inside = Vec3::Zero();
        for (int v = 0; v < 3; ++v)
          inside += ((1 - share) * wc[v] / total + share / 3) * xn[tri[v]];
        end = inside + side * offset * normalNew;
        if (sideOfSurface(end, patch_, triangles, fans_, xn) == side) break;
      }
    }
  }
  // an elastic collision of the particle with the point of the triangle it met, whose mass is
  // M = 1 / sum(w_v^2 / m_v) when an impulse J moves vertex v by w_v J / m_v: the relative
  // velocity reverses, J = 2 mu (v - U) with mu = m M / (m + M), and momentum and kinetic
  // energy are conserved (v' = 2U - v for an infinitely heavy membrane)
  double inverseM = 0;
  for (int v = 0; v < 3; ++v) inverseM += w[v] * w[v] / vertexMass;
  const double mu = mass / (1 + mass * inverseM);
  for (int a = 0; a < 3; ++a) {
    const size_t k = 3 * i + a;
    const double J = 2 * mu * (vh[k] - U[a]);  // the momentum the particle gives up
    p.pos[k] += end[a] - pn[a];
    vh[k] -= J / mass;
    if (vp) vp[k] -= J / mass;
    for (int v = 0; v < 3; ++v) {
      const size_t kv = 3 * size_t(vertexIndex[tri[v]]) + a;
      vh[kv] += w[v] * J / vertexMass;
      if (vp) vp[kv] += w[v] * J / vertexMass;
    }
  }
  drift.moved.push_back(static_cast<uint32_t>(i));
  ++bounces_;
}

std::shared_ptr<MembraneBounce> addBounceBack(system::Simulation& sim,
                                              std::shared_ptr<const MembranePopulation> population,
                                              std::vector<int> species) {
  if (species.empty())
    fail("bounce_back: give the fluid species to keep off the membranes, species = {...}");
  for (int s : species)
    if (s < 0 || s >= sim.speciesCount()) fail("bounce_back: no species with index ", s);
  for (const auto& b : sim.boundaries()) {
    auto other = std::dynamic_pointer_cast<MembraneBounce>(b);
    if (other && &other->population() == population.get())
      fail("bounce_back: these cells already bounce fluid back (one bounce_back per population)");
  }
  auto bounce = std::make_shared<MembraneBounce>(std::move(population), std::move(species));
  sim.addBoundary(bounce);
  return bounce;
}

}  // namespace hemo::cells
