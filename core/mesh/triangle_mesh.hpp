#pragma once
// A closed, oriented triangle mesh with the topology the membrane forces need: unique edges,
// the two triangles on each edge (for the dihedral of the bending term) and vertex neighbours.
// Construction validates: indices in range, no degenerate or duplicate triangles, closed and
// manifold (every edge on exactly two triangles, one fan per vertex), consistently oriented
// with outward normals (positive volume), no unused vertices.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace hemo::mesh {

using Vec3 = Eigen::Vector3d;

struct Edge {
  int a, b;              // vertex indices, a < b
  int left, right;       // triangles: `left` has the directed edge a -> b, `right` has b -> a
  int oppositeLeft;      // the vertex of `left` not on the edge
  int oppositeRight;     // the vertex of `right` not on the edge
};

struct EdgeLengthStats {
  double mean, stddev, min, max;
};

class TriangleMesh {
 public:
  TriangleMesh() = default;
  // Throws hemo::Error naming the offending triangle, edge or vertex.
  TriangleMesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles);

  int vertexCount() const { return static_cast<int>(vertices_.size()); }
  int triangleCount() const { return static_cast<int>(triangles_.size()); }
  int edgeCount() const { return static_cast<int>(edges_.size()); }
  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  const std::vector<Edge>& edges() const { return edges_; }
  // neighbours of vertex v, in CSR form: neighbourIndex_[neighbourStart_[v] .. [v + 1])
  const std::vector<int>& neighbourStart() const { return neighbourStart_; }
  const std::vector<int>& neighbourIndex() const { return neighbourIndex_; }

  double area() const;
  double volume() const;
  Vec3 centroid() const;
  EdgeLengthStats edgeLengths() const;

  // Copies with transformed vertices (same topology).
  TriangleMesh scaled(double factor) const;
  TriangleMesh withVertices(std::vector<Vec3> vertices) const;

 private:
  void buildTopology();
  std::vector<Vec3> vertices_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<Edge> edges_;
  std::vector<int> neighbourStart_, neighbourIndex_;
};

// Area and volume contribution helpers shared with the membrane forces.
inline double triangleArea(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}
// Signed volume of the tetrahedron (origin, a, b, c): sums to the enclosed volume.
inline double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.dot(b.cross(c)) / 6.0;
}

}  // namespace hemo::mesh
