#include "core/mesh/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/base/error.hpp"

namespace hemo::mesh {

TriangleMesh::TriangleMesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  const int nv = vertexCount();
  if (nv < 4) fail("mesh: a closed mesh needs at least 4 vertices, got ", nv);
  if (triangleCount() < 4) fail("mesh: a closed mesh needs at least 4 triangles, got ", triangleCount());
  for (int v = 0; v < nv; ++v)
    if (!vertices_[v].allFinite()) fail("mesh: vertex ", v, " has a non-finite coordinate");
  std::set<std::array<int, 3>> seen;
  double scale = 0;
  for (const auto& x : vertices_) scale = std::max(scale, x.cwiseAbs().maxCoeff());
  for (int t = 0; t < triangleCount(); ++t) {
    const auto& tri = triangles_[t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] < 0 || tri[k] >= nv)
        fail("mesh: triangle ", t, " refers to vertex ", tri[k], ", but there are ", nv, " vertices");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      fail("mesh: triangle ", t, " is degenerate (repeats vertex ", (tri[0] == tri[1] ? tri[0] : tri[2]), ")");
    if (triangleArea(vertices_[tri[0]], vertices_[tri[1]], vertices_[tri[2]]) <= 1e-14 * scale * scale)
      fail("mesh: triangle ", t, " has zero area");
    std::array<int, 3> key = tri;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) fail("mesh: triangle ", t, " duplicates an earlier triangle");
  }
  buildTopology();
  if (!(volume() > 0))
    fail("mesh: the enclosed volume is not positive (", volume(),
         "): triangles must be ordered counter-clockwise seen from outside");
}

void TriangleMesh::buildTopology() {
  const int nv = vertexCount();
  // each directed edge once: a second copy means inconsistent orientation or a non-manifold edge
  std::map<std::pair<int, int>, std::pair<int, int>> directed;  // (from, to) -> (triangle, opposite)
  for (int t = 0; t < triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = triangles_[t][k], b = triangles_[t][(k + 1) % 3], c = triangles_[t][(k + 2) % 3];
      if (!directed.emplace(std::pair{a, b}, std::pair{t, c}).second)
        fail("mesh: edge ", a, "-", b, " appears twice with the same direction (triangles ",
             directed[{a, b}].first, " and ", t,
             "): the mesh is non-manifold or inconsistently oriented");
    }
  edges_.clear();
  for (const auto& [key, value] : directed) {
    auto [a, b] = key;
    auto twin = directed.find({b, a});
    if (twin == directed.end())
      fail("mesh: edge ", a, "-", b, " of triangle ", value.first,
           " has no neighbouring triangle: the mesh is not closed");
    if (a < b) edges_.push_back({a, b, value.first, twin->second.first, value.second, twin->second.second});
  }
  // vertex neighbours, and one closed fan of triangles around each vertex
  std::vector<std::vector<int>> neighbours(nv);
  for (const auto& e : edges_) {
    neighbours[e.a].push_back(e.b);
    neighbours[e.b].push_back(e.a);
  }
  std::vector<int> trianglesAt(nv, 0);
  for (const auto& tri : triangles_)
    for (int v : tri) ++trianglesAt[v];
  for (int v = 0; v < nv; ++v) {
    if (neighbours[v].empty()) fail("mesh: vertex ", v, " belongs to no triangle");
    // walk the fan: from v's outgoing edge v -> w, the next is the triangle's edge v -> w'
    int start = neighbours[v][0], w = start, steps = 0;
    do {
      auto it = directed.find({v, w});
      if (it == directed.end()) fail("mesh: vertex ", v, " has a broken fan of triangles");
      w = it->second.second;  // the opposite vertex becomes the next outgoing neighbour
      ++steps;
    } while (w != start && steps <= trianglesAt[v]);
    if (steps != trianglesAt[v])
      fail("mesh: vertex ", v, " is non-manifold (its triangles form more than one fan)");
  }
  neighbourStart_.assign(nv + 1, 0);
  neighbourIndex_.clear();
  for (int v = 0; v < nv; ++v) {
    std::sort(neighbours[v].begin(), neighbours[v].end());
    neighbourIndex_.insert(neighbourIndex_.end(), neighbours[v].begin(), neighbours[v].end());
    neighbourStart_[v + 1] = static_cast<int>(neighbourIndex_.size());
  }
}

double TriangleMesh::area() const {
  double a = 0;
  for (const auto& t : triangles_) a += triangleArea(vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]);
  return a;
}

double TriangleMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles_) v += signedVolume(vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]);
  return v;
}

Vec3 TriangleMesh::centroid() const {
  Vec3 c = Vec3::Zero();
  for (const auto& x : vertices_) c += x;
  return c / vertexCount();
}

EdgeLengthStats TriangleMesh::edgeLengths() const {
  EdgeLengthStats s{0, 0, HUGE_VAL, 0};
  double sum2 = 0;
  for (const auto& e : edges_) {
    double l = (vertices_[e.a] - vertices_[e.b]).norm();
    s.mean += l;
    sum2 += l * l;
    s.min = std::min(s.min, l);
    s.max = std::max(s.max, l);
  }
  s.mean /= edges_.size();
  s.stddev = std::sqrt(std::max(0.0, sum2 / edges_.size() - s.mean * s.mean));
  return s;
}

TriangleMesh TriangleMesh::scaled(double factor) const {
  std::vector<Vec3> v = vertices_;
  for (auto& x : v) x *= factor;
  return withVertices(std::move(v));
}

TriangleMesh TriangleMesh::withVertices(std::vector<Vec3> vertices) const {
  if (vertices.size() != vertices_.size()) fail("mesh: expected ", vertices_.size(), " vertices");
  TriangleMesh m = *this;
  m.vertices_ = std::move(vertices);
  return m;
}

}  // namespace hemo::mesh
