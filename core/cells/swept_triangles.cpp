#include "core/cells/swept_triangles.hpp"

#include <algorithm>
#include <cmath>

namespace hemo::cells {

namespace {

// f(t) = c0 + c1 t + c2 t^2 + c3 t^3
double cubic(const double c[4], double t) {
  return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

// Barycentric weights of p in triangle (a, b, c) (p projected on its plane).
void barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, double& wa, double& wb,
                 double& wc) {
  const Vec3 e0 = b - a, e1 = c - a, e2 = p - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = e2.dot(e0),
               d21 = e2.dot(e1);
  const double denominator = d00 * d11 - d01 * d01;
  wb = (d11 * d20 - d01 * d21) / denominator;
  wc = (d00 * d21 - d01 * d20) / denominator;
  wa = 1 - wb - wc;
}

}  // namespace

bool sweptTriangleHit(const double* p0_, const double* dp_, const double* a0_, const double* da_,
                      const double* b0_, const double* db_, const double* c0_, const double* dc_,
                      SweptHit& hit) {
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

void BoxBins::build(const std::vector<std::array<double, 6>>& boxes, const Vec3& regionLo,
                    const Vec3& regionHi, double binSize, double widen) {
  lo = regionLo;
  hi = regionHi;
  for (int a = 0; a < 3; ++a) {
    dims[a] = std::clamp(int((hi[a] - lo[a]) / binSize) + 1, 1, 128);
    scale[a] = dims[a] / (hi[a] - lo[a] + 1e-300);
  }
  const size_t bins = size_t(dims[0]) * dims[1] * dims[2];
  start.assign(bins + 1, 0);
  // each box's bins, lowest and highest
  std::vector<std::array<int, 6>> range(boxes.size());
  for (size_t t = 0; t < boxes.size(); ++t) {
    for (int a = 0; a < 3; ++a) {
      range[t][a] = bin(a, boxes[t][a] - widen);
      range[t][3 + a] = bin(a, boxes[t][3 + a] + widen);
    }
    forBins(range[t], [&](size_t b) { ++start[b + 1]; });
  }
  for (size_t b = 0; b < bins; ++b) start[b + 1] += start[b];
  members.resize(start[bins]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t < boxes.size(); ++t)
    forBins(range[t], [&](size_t b) { members[fill[b]++] = static_cast<int>(t); });
}

TriangleBoxGrid::TriangleBoxGrid(const std::vector<std::array<int, 3>>& triangles,
                                 const std::vector<Vec3>& x, double binSize) {
  Vec3 lo = x[0], hi = x[0];
  for (const auto& v : x) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  boxes_.resize(triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int a = 0; a < 3; ++a) {
      const double u = x[triangles[t][0]][a], v = x[triangles[t][1]][a], w = x[triangles[t][2]][a];
      boxes_[t][a] = std::min({u, v, w});
      boxes_[t][3 + a] = std::max({u, v, w});
    }
  bins_.build(boxes_, lo, hi, binSize, 0);
}

double TriangleBoxGrid::lowerBound(const Vec3& p, double limit) const {
  std::array<int, 6> range;
  for (int a = 0; a < 3; ++a) {
    if (p[a] + limit < bins_.lo[a] || p[a] - limit > bins_.hi[a]) return HUGE_VAL;
    range[a] = bins_.bin(a, p[a] - limit);
    range[3 + a] = bins_.bin(a, p[a] + limit);
  }
  double best2 = limit * limit;
  bool found = false;
  bins_.forBins(range, [&](size_t b) {
    for (int m = bins_.start[b]; m < bins_.start[b + 1]; ++m) {
      const auto& box = boxes_[bins_.members[m]];
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double d = std::max({0.0, box[a] - p[a], p[a] - box[3 + a]});
        d2 += d * d;
      }
      if (d2 <= best2) {
        best2 = d2;
        found = true;
      }
    }
  });
  return found ? std::sqrt(best2) : HUGE_VAL;
}

void TriangleBoxGrid::within(const Vec3& p, double limit,
                             std::vector<std::pair<int, double>>& out) const {
  out.clear();
  std::array<int, 6> range;
  for (int a = 0; a < 3; ++a) {
    if (p[a] + limit < bins_.lo[a] || p[a] - limit > bins_.hi[a]) return;
    range[a] = bins_.bin(a, p[a] - limit);
    range[3 + a] = bins_.bin(a, p[a] + limit);
  }
  const double limit2 = limit * limit;
  bins_.forBins(range, [&](size_t b) {
    for (int m = bins_.start[b]; m < bins_.start[b + 1]; ++m) {
      const int t = bins_.members[m];
      const auto& box = boxes_[t];
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double d = std::max({0.0, box[a] - p[a], p[a] - box[3 + a]});
        d2 += d * d;
      }
      if (d2 <= limit2) out.push_back({t, std::sqrt(d2)});
    }
  });
  // a box in several of the bins is met once per bin
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void TriangleSweeps::compute(const std::vector<std::array<int, 3>>& triangles,
                             const CellPath& cell) {
  const auto& xn = cell.now;
  const auto& xo = cell.before;
  const size_t nv = xn.size();
  // each vertex's box over the step
  vertexBoxes.resize(nv);
  lo = xn[0].cwiseMin(xo[0]);
  hi = xn[0].cwiseMax(xo[0]);
  for (size_t k = 0; k < nv; ++k) {
    auto& vb = vertexBoxes[k];
    for (int a = 0; a < 3; ++a) {
      vb[a] = std::min(xo[k][a], xn[k][a]);
      vb[3 + a] = std::max(xo[k][a], xn[k][a]);
      lo[a] = std::min(lo[a], vb[a]);
      hi[a] = std::max(hi[a], vb[3 + a]);
    }
  }
  boxes.resize(triangles.size());
  slabs.resize(triangles.size());
  hair = 0;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    const auto &va = vertexBoxes[tri[0]], &vb = vertexBoxes[tri[1]], &vc = vertexBoxes[tri[2]];
    double extent = 0;
    for (int a = 0; a < 3; ++a) {
      boxes[t][a] = std::min(va[a], std::min(vb[a], vc[a]));
      boxes[t][3 + a] = std::max(va[3 + a], std::max(vb[3 + a], vc[3 + a]));
      extent = std::max(extent, boxes[t][3 + a] - boxes[t][a]);
    }
    // the hair: a meeting is accepted up to weights of -1e-9 (sweptTriangleHit), just outside
    // the triangle
    const double h = 1e-6 * extent + 1e-9;
    hair = std::max(hair, h);
    for (int a = 0; a < 3; ++a) {
      boxes[t][a] -= h;
      boxes[t][3 + a] += h;
    }
    const Vec3& a0 = xn[tri[0]];
    const Vec3 n = (xn[tri[1]] - a0).cross(xn[tri[2]] - a0);
    const double s[6] = {n.dot(a0),         n.dot(xn[tri[1]]), n.dot(xn[tri[2]]),
                         n.dot(xo[tri[0]]), n.dot(xo[tri[1]]), n.dot(xo[tri[2]])};
    double low = s[0], high = s[0];
    for (int k = 1; k < 6; ++k) {
      low = std::min(low, s[k]);
      high = std::max(high, s[k]);
    }
    const double slabHair = h * (std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]));
    slabs[t] = {{n[0], n[1], n[2]}, low - slabHair, high + slabHair};
  }
}

bool TriangleBins::holds(const CellPath& cell, double hair) const {
  if (binnedAt.size() != cell.now.size()) return false;
  const double room = slack - hair;
  for (size_t k = 0; k < binnedAt.size(); ++k)
    if (((cell.now[k] - binnedAt[k]).cwiseAbs().array() > room).any() ||
        ((cell.before[k] - binnedAt[k]).cwiseAbs().array() > room).any())
      return false;
  return true;
}

void TriangleBins::build(const CellPath& cell, const TriangleSweeps& sweeps, double binSize,
                         double room) {
  // room for the vertices to move a few steps; never less than twice the hair
  slack = std::max(room, 2 * sweeps.hair);
  binnedAt = cell.now;
  BoxBins::build(sweeps.boxes, sweeps.lo - Vec3::Constant(slack), sweeps.hi + Vec3::Constant(slack),
                 binSize, slack);
}

}  // namespace hemo::cells
