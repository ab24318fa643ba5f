#pragma once
// Which side of a membrane a point just off it lies on, from the triangles around it alone: the
// closest point of a patch of triangles and the angle-weighted pseudo-normal of the face, edge or
// vertex it lies on (Baerentzen & Aanaes, IEEE TVCG 11, 2005). For a closed, consistently
// oriented surface that does not cross itself, the sign of (point - closest point) . pseudo-normal
// is the side, next to a sharp crease or a vertex too, where the plane of the nearest triangle
// alone can say the wrong one. Bounce-back uses it to check where it puts a particle.
#include <array>
#include <vector>

#include "core/mesh/triangle_mesh.hpp"

namespace hemo::cells {

using mesh::Vec3;

// The triangles around each vertex of a mesh, in CSR form.
class VertexFans {
 public:
  VertexFans() = default;
  VertexFans(const std::vector<std::array<int, 3>>& triangles, int vertexCount);
  const int* begin(int v) const { return triangles_.data() + start_[v]; }
  const int* end(int v) const { return triangles_.data() + start_[v + 1]; }

 private:
  std::vector<int> start_, triangles_;
};

// The closest point to q of triangle (a, b, c) and the feature it lies on: 0 inside the face,
// 1, 2, 3 at vertex a, b, c, 4, 5, 6 on edge ab, bc, ca.
Vec3 closestPointOnTriangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                            int& feature);

// The side of the surface (vertices x, triangles, their fans) that q lies on: +1 where the
// triangles' normals (x1 - x0) x (x2 - x0) point, -1 on the other side, 0 on the surface. Only the
// `patch` triangles are searched for the closest point: the answer is the surface's when the
// closest point of the whole surface lies in the patch (q next to it, nothing else as near).
int sideOfSurface(const Vec3& q, const std::vector<int>& patch,
                  const std::vector<std::array<int, 3>>& triangles, const VertexFans& fans,
                  const std::vector<Vec3>& x);

}  // namespace hemo::cells
