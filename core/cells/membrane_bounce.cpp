#include "core/cells/membrane_bounce.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/base/error.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/system/simulation.hpp"

namespace hemo::cells {

namespace {

// f(t) = c0 + c1 t + c2 t^2 + c3 t^3
double cubic(const double c[4], double t) { return c[0] + t * (c[1] + t * (c[2] + t * c[3])); }

// Barycentric weights of p in triangle (a, b, c) (p projected on its plane).
void barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, double& wa, double& wb, double& wc) {
  const Vec3 e0 = b - a, e1 = c - a, e2 = p - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = e2.dot(e0), d21 = e2.dot(e1);
  const double denominator = d00 * d11 - d01 * d01;
  wb = (d11 * d20 - d01 * d21) / denominator;
  wc = (d00 * d21 - d01 * d20) / denominator;
  wa = 1 - wb - wc;
}

// How far off the surface a bounced particle is put, on the side it came from.
constexpr double kOffset = 1e-7;

}  // namespace

bool sweptTriangleHit(const double* p0_, const double* dp_, const double* a0_, const double* da_, const double* b0_,
                      const double* db_, const double* c0_, const double* dc_, SweptHit& hit) {
  const Vec3 p0(p0_), dp(dp_), a0(a0_), da(da_), b0(b0_), db(db_), c0(c0_), dc(dc_);
  // edges and the particle relative to vertex a, each linear in t
  const Vec3 e1 = b0 - a0, de1 = db - da, e2 = c0 - a0, de2 = dc - da, r = p0 - a0, dr = dp - da;
  // (e1 x e2)(t) = n0 + n1 t + n2 t^2, and f(t) = (e1 x e2) . r: six times the signed volume
  const Vec3 n0 = e1.cross(e2), n1 = e1.cross(de2) + de1.cross(e2), n2 = de1.cross(de2);
  const double c[4] = {n0.dot(r), n1.dot(r) + n0.dot(dr), n2.dot(r) + n1.dot(dr), n2.dot(dr)};
  if (c[0] == 0) return false;  // on the plane at the start: the side is unknown, leave it
  // the end points of the monotone pieces: 0, the extrema of f inside (0, 1), 1
  double knots[4] = {0, 0, 0, 1};
  int count = 1;
  // f'(t) = qc + qb t + qa t^2; its roots in the form that does not cancel when qa is small
  const double qa = 3 * c[3], qb = 2 * c[2], qc = c[1];
  if (std::abs(qa) > 1e-12 * std::abs(qb) && std::abs(qa) > 1e-300) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc > 0) {
      const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
      double t1 = q / qa, t2 = q != 0 ? qc / q : t1;
      if (t1 > t2) std::swap(t1, t2);
      if (t1 > 0 && t1 < 1) knots[count++] = t1;
      if (t2 > 0 && t2 < 1 && t2 != t1) knots[count++] = t2;
    }
  } else if (std::abs(qb) > 1e-300) {
    const double t1 = -qc / qb;
    if (t1 > 0 && t1 < 1) knots[count++] = t1;
  }
  knots[count++] = 1;
  double left = knots[0], fl = c[0];
  for (int k = 1; k < count; ++k) {
    const double right = knots[k], fr = cubic(c, right);
    if ((fl > 0) != (fr > 0)) {
      // a crossing of the plane in (left, right]: bisection between the two sides of the plane
      double lo = left, hi = right;
      for (int it = 0; it < 52 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((cubic(c, mid) > 0) == (fl > 0) ? lo : hi) = mid;
      }
      const double t = hi;
      const Vec3 a = a0 + t * da, b = b0 + t * db, cc = c0 + t * dc, p = p0 + t * dp;
      double wa, wb, wc;
      barycentric(a, b, cc, p, wa, wb, wc);
      const double tolerance = -1e-9;  // shared edges are hit by one of their triangles at least
      if (wa >= tolerance && wb >= tolerance && wc >= tolerance) {
        hit = {t, wa, wb, wc, fl > 0 ? 1.0 : -1.0};
        return true;
      }
    }
    left = right;
    fl = fr;
  }
  return false;
}

MembraneBounce::MembraneBounce(std::shared_ptr<const MembranePopulation> population, std::vector<int> species)
    : population_(std::move(population)), species_(std::move(species)) {
  if (!population_) fail("membrane bounce-back: no cell population");
  if (species_.empty()) fail("membrane bounce-back: no species to bounce");
  for (int s : species_)
    if (s == population_->species())
      fail("membrane bounce-back: the membrane's own species cannot be bounced on it");
  // bins of about an edge length: a few triangles each, and most of a cell's box empty
  const auto stats = population_->mesh().edgeLengths();
  binSize_ = std::max(stats.mean, 1e-6);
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
  std::vector<Vec3> x;
  std::vector<uint32_t> index;
  std::vector<bool> bounced(sim.speciesCount(), false);
  for (int s : species_) bounced.at(s) = true;
  // over several ranks: this rank bounces its own particles, off the cells it holds (its own,
  // and the others' sent whole as ghosts)
  const bool cut = !p.ghost.empty();
  for (int c = 0; c < cells; ++c) {
    if (cut) {
      const uint32_t first = population_->firstId(c);
      if (first >= p.indexOfId.size() || p.indexOfId[first] == UINT32_MAX) continue;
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
    const Vec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo) + Vec3::Constant(margin);
    auto& list = candidates_[c];
    for (size_t i = 0; i < p.size(); ++i) {
      if (!bounced[p.species[i]] || (cut && p.ghost[i])) continue;
      bool near = true;
      for (int a = 0; a < 3 && near && !all; ++a)
        near = std::abs(box.minimumImage(a, seen(i, a) - centre[a])) <= half[a];
      if (near) list.push_back(static_cast<uint32_t>(i));
    }
  }
}

double MembraneBounce::pathReach(const system::Simulation& sim, const Drift& drift) const {
  const auto& p = sim.particles();
  const float* ref = sim.neighborList().reference().data();
  const size_t n = p.size();
  double reach2 = 0;
#pragma omp parallel for reduction(max : reach2) schedule(static) num_threads(sim.threads())
  for (size_t i = 0; i < n; ++i) {
    double before = 0, after = 0;
    for (int a = 0; a < 3; ++a) {
      const double r = ref[3 * i + a], b = drift.positionBefore[3 * i + a] - r,
                   e = p.pos[3 * i + a] - r;
      before += b * b;
      after += e * e;
    }
    reach2 = std::max(reach2, std::max(before, after));
  }
  return std::sqrt(reach2);
}

namespace {

struct Meeting {
  uint32_t particle;
  int cell, triangle;
  SweptHit hit;
};

// One cell during the step: its vertices where they are (as gathered) and where they were, their
// particle indices, and its frame (the centre of the box it sweeps).
struct CellPath {
  std::vector<Vec3> now, before;
  std::vector<uint32_t> index;
  Vec3 origin;
};

// A cell's triangles binned on a grid over the box they sweep during the step.
struct SweptBins {
  Vec3 lo, hi;
  int dims[3];
  std::vector<int> start, members;
  // each triangle's box over the step (lower corner, upper corner), a hair larger than the
  // triangle: a path that misses it cannot meet the triangle, so the cubic is not solved
  std::vector<std::array<double, 6>> boxes;

  double scale[3];                        // bins per unit length along each axis
  std::vector<std::array<int, 6>> range;  // scratch: each triangle's bins, lowest and highest
  std::vector<int> fill;                  // scratch

  int bin(int a, double v) const { return std::clamp(int((v - lo[a]) * scale[a]), 0, dims[a] - 1); }
  size_t flat(int i, int j, int k) const { return (size_t(i) * dims[1] + j) * dims[2] + k; }

  void build(const std::vector<std::array<int, 3>>& triangles, const CellPath& cell, double binSize) {
    const auto& xn = cell.now;
    const auto& xo = cell.before;
    lo = xn[0].cwiseMin(xo[0]);
    hi = xn[0].cwiseMax(xo[0]);
    for (size_t k = 0; k < xn.size(); ++k) {
      lo = lo.cwiseMin(xn[k]).cwiseMin(xo[k]);
      hi = hi.cwiseMax(xn[k]).cwiseMax(xo[k]);
    }
    for (int a = 0; a < 3; ++a) {
      dims[a] = std::clamp(int((hi[a] - lo[a]) / binSize) + 1, 1, 128);
      scale[a] = dims[a] / (hi[a] - lo[a] + 1e-300);
    }
    const size_t bins = size_t(dims[0]) * dims[1] * dims[2];
    start.assign(bins + 1, 0);
    range.resize(triangles.size());
    boxes.resize(triangles.size());
    for (size_t t = 0; t < triangles.size(); ++t) {
      Vec3 tl = xo[triangles[t][0]], th = tl;
      for (int v = 0; v < 3; ++v) {
        tl = tl.cwiseMin(xo[triangles[t][v]]).cwiseMin(xn[triangles[t][v]]);
        th = th.cwiseMax(xo[triangles[t][v]]).cwiseMax(xn[triangles[t][v]]);
      }
      // the hair: a meeting is accepted up to weights of -1e-9 (sweptTriangleHit), just outside
      // the triangle
      const double hair = 1e-6 * (th - tl).maxCoeff() + 1e-9;
      for (int a = 0; a < 3; ++a) {
        boxes[t][a] = tl[a] - hair;
        boxes[t][3 + a] = th[a] + hair;
      }
      for (int a = 0; a < 3; ++a) {
        range[t][a] = bin(a, tl[a]);
        range[t][3 + a] = bin(a, th[a]);
      }
      for (int i = range[t][0]; i <= range[t][3]; ++i)
        for (int j = range[t][1]; j <= range[t][4]; ++j)
          for (int k = range[t][2]; k <= range[t][5]; ++k) ++start[flat(i, j, k) + 1];
    }
    for (size_t b = 0; b < bins; ++b) start[b + 1] += start[b];
    members.resize(start[bins]);
    fill.assign(start.begin(), start.end() - 1);
    for (size_t t = 0; t < triangles.size(); ++t)
      for (int i = range[t][0]; i <= range[t][3]; ++i)
        for (int j = range[t][1]; j <= range[t][4]; ++j)
          for (int k = range[t][2]; k <= range[t][5]; ++k)
            members[fill[flat(i, j, k)]++] = static_cast<int>(t);
  }
};

// The earliest meeting of particle i with a triangle of cell c during the step (triangle -1 if
// none).
Meeting earliestMeeting(uint32_t i, int c, const system::Box& box, const system::Particles& p,
                        const double* positionBefore, const CellPath& cell, const SweptBins& bins,
                        const std::vector<std::array<int, 3>>& triangles) {
  const auto& xn = cell.now;
  const auto& xo = cell.before;
  const Vec3& origin = cell.origin;
  // the particle's path in the frame of the gathered cell
  Vec3 pn, dp;
  for (int a = 0; a < 3; ++a) {
    pn[a] = origin[a] + box.minimumImage(a, p.pos[3 * size_t(i) + a] - origin[a]);
    dp[a] = p.pos[3 * size_t(i) + a] - positionBefore[3 * size_t(i) + a];
  }
  const Vec3 po = pn - dp;
  const Vec3 pl = po.cwiseMin(pn), ph = po.cwiseMax(pn);
  Meeting best{i, c, -1, {2, 0, 0, 0, 0}};
  if ((pl.array() > bins.hi.array()).any() || (ph.array() < bins.lo.array()).any()) return best;
  int b0[3], b1[3];
  for (int a = 0; a < 3; ++a) {
    b0[a] = bins.bin(a, pl[a]);
    b1[a] = bins.bin(a, ph[a]);
  }
  for (int bi = b0[0]; bi <= b1[0]; ++bi)
    for (int bj = b0[1]; bj <= b1[1]; ++bj)
      for (int bk = b0[2]; bk <= b1[2]; ++bk) {
        const size_t b = bins.flat(bi, bj, bk);
        for (int m = bins.start[b]; m < bins.start[b + 1]; ++m) {
          const int t = bins.members[m];
          const auto& tb = bins.boxes[t];
          if (ph[0] < tb[0] || ph[1] < tb[1] || ph[2] < tb[2] || pl[0] > tb[3] || pl[1] > tb[4] ||
              pl[2] > tb[5])
            continue;
          const auto& tri = triangles[t];
          const Vec3 da = xn[tri[0]] - xo[tri[0]], db = xn[tri[1]] - xo[tri[1]], dc = xn[tri[2]] - xo[tri[2]];
          SweptHit hit;
          if (sweptTriangleHit(po.data(), dp.data(), xo[tri[0]].data(), da.data(), xo[tri[1]].data(), db.data(),
                               xo[tri[2]].data(), dc.data(), hit) &&
              hit.t < best.hit.t)
            best = {i, c, t, hit};
        }
      }
  return best;
}

}  // namespace

void MembraneBounce::afterDrift(system::Simulation& sim, Drift& drift) {
  // A particle meets a triangle during the step only if its path comes within the path's reach
  // of where the list saw it and so do the triangle's vertices: the candidates listed then
  // within twice that reach of the cell's box are all there can be. A step that reaches further
  // (a particle moved faster than the allowance) lists them again, with the room it needs.
  const auto& neighbours = sim.neighborList();
  if (!neighbours.built() || neighbours.reference().size() != sim.particles().pos.size()) {
    listCandidates(sim, 0);  // no view of the particles: every one is a candidate
  } else {
    // floats of the list's view: a hair for their rounding
    const double hair = 1e-6 * (sim.box().length(0) + sim.box().length(1) + sim.box().length(2));
    const double reach = pathReach(sim, drift) + 2 * hair;
    if (!listedFromReference_ || 2 * reach > listedMargin_)
      listCandidates(sim, std::max((1 + 2 * kStepAllowance) * sim.skin(),
                                   2 * reach * (1 + 1e-6) + sim.skin()));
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
  auto oneCell = [&](int c, SweptBins& bins, int threads) {
    CellPath& cell = paths[c];
    population_->gather(c, box, p, cell.now, nullptr, cell.index);
    cell.before.resize(cell.now.size());
    for (size_t k = 0; k < cell.now.size(); ++k)
      for (int a = 0; a < 3; ++a) {
        // the same image as the gathered vertex: the displacement of this step
        const size_t at = 3 * size_t(cell.index[k]) + a;
        cell.before[k][a] = cell.now[k][a] - (p.pos[at] - drift.positionBefore[at]);
      }
    bins.build(triangles, cell, binSize_);
    cell.origin = 0.5 * (bins.lo + bins.hi);
    const auto& list = candidates_[c];
    std::vector<std::vector<Meeting>> parts(threads);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (size_t q = 0; q < list.size(); ++q) {
      const Meeting best = earliestMeeting(list[q], c, box, p, drift.positionBefore, cell, bins, triangles);
      if (best.triangle >= 0) {
#ifdef _OPENMP
        parts[omp_get_thread_num()].push_back(best);
#else
        parts[0].push_back(best);
#endif
      }
    }
    for (auto& f : parts) found[c].insert(found[c].end(), f.begin(), f.end());
  };
  const int threads = sim.threads();
  if (cells >= 2 * threads) {
    // an error inside the threads (a missing vertex) is carried out of them and raised after
    std::string error;
#pragma omp parallel num_threads(threads)
    {
      SweptBins bins;
#pragma omp for schedule(dynamic)
      for (int c = 0; c < cells; ++c) {
        if (candidates_[c].empty()) continue;
        try {
          oneCell(c, bins, 1);
        } catch (const std::exception& e) {
#pragma omp critical(membrane_bounce_error)
          if (error.empty()) error = e.what();
        }
      }
    }
    if (!error.empty()) fail(error);
  } else {
    SweptBins bins;
    for (int c = 0; c < cells; ++c)
      if (!candidates_[c].empty()) oneCell(c, bins, candidates_[c].size() > 2048 ? threads : 1);
  }
  std::vector<Meeting> meetings;
  for (auto& f : found) meetings.insert(meetings.end(), f.begin(), f.end());
  if (meetings.empty()) return;
  // the earliest meeting of each particle, applied in a fixed order (any thread count)
  std::sort(meetings.begin(), meetings.end(), [](const Meeting& a, const Meeting& b) {
    return a.particle != b.particle ? a.particle < b.particle : a.hit.t < b.hit.t;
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
  // a hair off its surface on the particle's side
  double wc[3], total = 0;
  for (int v = 0; v < 3; ++v) total += (wc[v] = std::max(w[v], 1e-6));
  Vec3 onTriangle = Vec3::Zero();
  for (int v = 0; v < 3; ++v) onTriangle += (wc[v] / total) * xn[tri[v]];
  const Vec3 normalNew = (xn[tri[1]] - xn[tri[0]]).cross(xn[tri[2]] - xn[tri[0]]).normalized();
  const Vec3 end = onTriangle + side * kOffset * normalNew;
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
