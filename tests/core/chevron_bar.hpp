#pragma once
// A closed test surface with a sharp concave crease (tests of bounce-back and of the side of a
// surface next to it).
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "core/mesh/triangle_mesh.hpp"

namespace hemo::test {

// A closed bar bent like a V, its cross-section a chevron (arms 15 degrees off its axis) drawn
// out along z: the inner faces of the two arms meet at a crease bent by 150 degrees, a valley
// seen from outside. Face (2, 3, 9) and face (3, 10, 9) meet at the crease, the edge 3-9.
inline mesh::TriangleMesh chevronBar() {
  const double alpha = 15 * M_PI / 180, Y = 2, h = 1, t = std::tan(alpha);
  const double section[6][2] = {{0, -h}, {(Y + h) * t, Y}, {Y * t, Y},
                                {0, 0},  {-Y * t, Y},      {-(Y + h) * t, Y}};
  std::vector<mesh::Vec3> x;
  for (double z : {0.0, 1.0})
    for (const auto& q : section) x.emplace_back(q[0], q[1], z);
  std::vector<std::array<int, 3>> tris;
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    tris.push_back({i, j, j + 6});
    tris.push_back({i, j + 6, i + 6});
  }
  for (int i = 1; i < 5; ++i) {  // the ends: fans from the outer apex, which sees every corner
    tris.push_back({0, i + 1, i});
    tris.push_back({6, 6 + i, 7 + i});
  }
  mesh::TriangleMesh bar(x, tris);
  if (bar.volume() < 0) {
    for (auto& tri : tris) std::swap(tri[1], tri[2]);
    bar = mesh::TriangleMesh(x, tris);
  }
  return bar;
}

}  // namespace hemo::test
