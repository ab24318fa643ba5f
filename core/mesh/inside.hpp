#pragma once
// Inside or outside a closed, outward-oriented triangle surface, by the generalised winding
// number: the solid angle the surface subtends at the point over 4 pi (Van Oosterom & Strackee's
// formula per triangle). It is 1 inside and 0 outside, also for points next to a vertex or an
// edge (no ray to cast, no special cases); only points on the surface itself give 1/2.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hemo::mesh {

using Vec3 = Eigen::Vector3d;

double windingNumber(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles,
                     const Vec3& point);

// One surface, many points: a bounding-box test first, the winding number for points in the box.
class InsideTest {
 public:
  InsideTest(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles);
  bool inside(const Vec3& point) const;
  const Vec3& lower() const { return lo_; }
  const Vec3& upper() const { return hi_; }

 private:
  const std::vector<Vec3>& vertices_;
  const std::vector<std::array<int, 3>>& triangles_;
  Vec3 lo_, hi_;
};

}  // namespace hemo::mesh
