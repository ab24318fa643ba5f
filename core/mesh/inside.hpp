#pragma once
// Inside or outside a closed, outward-oriented triangle surface, by the generalised winding
// number: the solid angle the surface subtends at the point over 4 pi (Van Oosterom & Strackee's
// formula per triangle). It is 1 inside and 0 outside, also for points next to a vertex or an
// edge (no ray to cast, no special cases); only points on the surface itself give 1/2.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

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

// Several closed surfaces of one topology (cells): how many vertices of any of them lie inside
// another (0 while no two surfaces cross). `minimumImage` maps a separation to the one to use
// (periodic boxes); surfaces further apart than twice the largest centroid-vertex distance are
// not compared.
size_t verticesInsideOthers(const std::vector<std::vector<Vec3>>& shapes,
                            const std::vector<std::array<int, 3>>& triangles,
                            const std::function<Vec3(const Vec3&)>& minimumImage, int threads);

}  // namespace hemo::mesh
