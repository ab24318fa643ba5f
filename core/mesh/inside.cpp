#include "core/mesh/inside.hpp"

#include <algorithm>
#include <cmath>

namespace hemo::mesh {

double windingNumber(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles,
                     const Vec3& point) {
  double total = 0;
  for (const auto& t : triangles) {
    const Vec3 a = vertices[t[0]] - point, b = vertices[t[1]] - point, c = vertices[t[2]] - point;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    // tan(Omega / 2) = a . (b x c) / (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|)
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2 * std::atan2(numerator, denominator);
  }
  return total / (4 * M_PI);
}

InsideTest::InsideTest(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles)
    : vertices_(vertices), triangles_(triangles) {
  lo_ = hi_ = vertices.empty() ? Vec3::Zero() : vertices[0];
  for (const auto& v : vertices) {
    lo_ = lo_.cwiseMin(v);
    hi_ = hi_.cwiseMax(v);
  }
}

bool InsideTest::inside(const Vec3& p) const {
  for (int a = 0; a < 3; ++a)
    if (p[a] < lo_[a] || p[a] > hi_[a]) return false;
  return windingNumber(vertices_, triangles_, p) > 0.5;
}

size_t verticesInsideOthers(const std::vector<std::vector<Vec3>>& shapes,
                            const std::vector<std::array<int, 3>>& triangles,
                            const std::function<Vec3(const Vec3&)>& minimumImage, int threads) {
  const int n = static_cast<int>(shapes.size());
  std::vector<Vec3> centre(n);
  double reach = 0;
  for (int c = 0; c < n; ++c) {
    Vec3 s = Vec3::Zero();
    for (const auto& x : shapes[c]) s += x;
    centre[c] = s / static_cast<double>(std::max<size_t>(1, shapes[c].size()));
    for (const auto& x : shapes[c]) reach = std::max(reach, (x - centre[c]).norm());
  }
  size_t inside = 0;
#pragma omp parallel for schedule(dynamic) num_threads(threads) reduction(+ : inside)
  for (int c = 0; c < n; ++c) {
    const InsideTest test(shapes[c], triangles);
    for (int o = 0; o < n; ++o) {
      if (o == c || minimumImage(centre[o] - centre[c]).norm() > 2 * reach) continue;
      for (const auto& x : shapes[o])
        if (test.inside(centre[c] + minimumImage(x - centre[c]))) ++inside;
    }
  }
  return inside;
}

}  // namespace hemo::mesh
