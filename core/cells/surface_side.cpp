#include "core/cells/surface_side.hpp"

#include <cmath>
#include <limits>

namespace hemo::cells {

VertexFans::VertexFans(const std::vector<std::array<int, 3>>& triangles, int vertexCount)
    : start_(vertexCount + 1, 0) {
  for (const auto& t : triangles)
    for (int v : t) ++start_[v + 1];
  for (int v = 0; v < vertexCount; ++v) start_[v + 1] += start_[v];
  triangles_.resize(start_[vertexCount]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t k = 0; k < triangles.size(); ++k)
    for (int v : triangles[k]) triangles_[fill[v]++] = static_cast<int>(k);
}

Vec3 closestPointOnTriangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                            int& feature) {
  // by the regions of the plane around the triangle, with q's projections on its edges
  // (the parameters of q - a, q - b, q - c along ab and ac)
  const Vec3 ab = b - a, ac = c - a, aq = q - a;
  const double d1 = ab.dot(aq), d2 = ac.dot(aq);
  if (d1 <= 0 && d2 <= 0) {
    feature = 1;
    return a;
  }
  const Vec3 bq = q - b;
  const double d3 = ab.dot(bq), d4 = ac.dot(bq);
  if (d3 >= 0 && d4 <= d3) {
    feature = 2;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    feature = 4;
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cq = q - c;
  const double d5 = ab.dot(cq), d6 = ac.dot(cq);
  if (d6 >= 0 && d5 <= d6) {
    feature = 3;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    feature = 6;
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    feature = 5;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  feature = 0;
  const double s = 1 / (va + vb + vc);
  return a + (vb * s) * ab + (vc * s) * ac;
}

namespace {

Vec3 unitNormal(const std::array<int, 3>& t, const std::vector<Vec3>& x) {
  return (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).normalized();
}

}  // namespace

int sideOfSurface(const Vec3& q, const std::vector<int>& patch,
                  const std::vector<std::array<int, 3>>& triangles, const VertexFans& fans,
                  const std::vector<Vec3>& x) {
  double best = std::numeric_limits<double>::infinity();
  int nearest = -1, feature = 0;
  Vec3 closest = q;
  for (int k : patch) {
    const auto& t = triangles[k];
    int f;
    const Vec3 p = closestPointOnTriangle(q, x[t[0]], x[t[1]], x[t[2]], f);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = k;
      feature = f;
      closest = p;
    }
  }
  if (nearest < 0) return 0;
  const auto& t = triangles[nearest];
  Vec3 normal;
  if (feature == 0) {
    normal = unitNormal(t, x);
  } else if (feature <= 3) {
    // a vertex: the normals of its triangles, each weighted by its angle there
    const int v = t[feature - 1];
    normal = Vec3::Zero();
    for (const int* k = fans.begin(v); k != fans.end(v); ++k) {
      const auto& s = triangles[*k];
      const int at = s[0] == v ? 0 : s[1] == v ? 1 : 2;
      const Vec3 e1 = x[s[(at + 1) % 3]] - x[v], e2 = x[s[(at + 2) % 3]] - x[v];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      normal += angle * unitNormal(s, x);
    }
  } else {
    // an edge: the normals of its two triangles
    const int u = t[feature - 4], w = t[(feature - 3) % 3];
    normal = unitNormal(t, x);
    for (const int* k = fans.begin(u); k != fans.end(u); ++k) {
      const auto& s = triangles[*k];
      if (*k != nearest && (s[0] == w || s[1] == w || s[2] == w)) normal += unitNormal(s, x);
    }
  }
  const double along = (q - closest).dot(normal);
  return along > 0 ? 1 : along < 0 ? -1 : 0;
}

}  // namespace hemo::cells
