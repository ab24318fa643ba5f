// Triangle meshes: topology, validation, generators.
#include <doctest/doctest.h>

#include <cmath>

#include "core/base/error.hpp"
#include "core/mesh/generators.hpp"
#include "core/mesh/triangle_mesh.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using namespace hemo::mesh;

namespace {
std::vector<Vec3> tetraVertices() { return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }
std::vector<std::array<int, 3>> tetraTriangles() { return {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}; }
}  // namespace

TEST_CASE("a tetrahedron: topology, area and volume by hand") {
  TriangleMesh m(tetraVertices(), tetraTriangles());
  CHECK(m.vertexCount() == 4);
  CHECK(m.triangleCount() == 4);
  CHECK(m.edgeCount() == 6);
  CHECK(m.volume() == doctest::Approx(1.0 / 6));
  CHECK(m.area() == doctest::Approx(1.5 + std::sqrt(3.0) / 2));
  for (const auto& e : m.edges()) {
    // the opposite vertices are the two vertices not on the edge
    CHECK(e.oppositeLeft != e.a);
    CHECK(e.oppositeLeft != e.b);
    CHECK(e.oppositeRight != e.oppositeLeft);
  }
  CHECK(m.neighbourStart()[4] == 12);
}

TEST_CASE("broken meshes are rejected with the element and the problem") {
  auto v = tetraVertices();
  auto t = tetraTriangles();
  auto expectError = [&](std::vector<Vec3> vv, std::vector<std::array<int, 3>> tt, const char* what) {
    CHECK_THROWS_WITH_AS(TriangleMesh(vv, tt), doctest::Contains(what), hemo::Error);
  };
  auto flipped = t;
  std::swap(flipped[3][0], flipped[3][1]);
  expectError(v, flipped, "appears twice with the same direction");
  auto inward = t;
  for (auto& tri : inward) std::swap(tri[0], tri[1]);
  expectError(v, inward, "volume is not positive");
  auto open = t;
  open.pop_back();
  open.push_back({1, 2, 0});
  expectError(v, open, "");
  auto out = t;
  out[2][1] = 7;
  expectError(v, out, "triangle 2 refers to vertex 7");
  auto degenerate = t;
  degenerate[1] = {0, 0, 3};
  expectError(v, degenerate, "triangle 1 is degenerate");
  auto extra = v;
  extra.push_back({5, 5, 5});
  expectError(extra, t, "vertex 4 belongs to no triangle");
  auto nan = v;
  nan[2].x() = NAN;
  expectError(nan, t, "vertex 2 has a non-finite");
  auto dup = t;
  dup.push_back(t[0]);
  expectError(v, dup, "duplicates");
  auto flat = v;
  flat[3] = {0.5, 0.5, 0};
  expectError(flat, t, "");
}

TEST_CASE("icosphere: counts and convergence to the sphere") {
  for (int k = 0; k <= 4; ++k) {
    TriangleMesh m = icosphere(k, 2.0);
    CHECK(m.vertexCount() == 10 * (1 << (2 * k)) + 2);
    CHECK(m.edgeCount() == 3 * m.triangleCount() / 2);
    CHECK(m.vertexCount() - m.edgeCount() + m.triangleCount() == 2);
  }
  TriangleMesh fine = icosphere(5, 2.0);
  CHECK(fine.area() == within(4 * M_PI * 4, 0.002));
  CHECK(fine.volume() == within(4.0 / 3 * M_PI * 8, 0.003));
}

TEST_CASE("the hull of spiral points is a closed sphere mesh with every point a vertex") {
  for (int n : {4, 5, 17, 100, 501, 3000}) {
    auto u = spherePoints(n);
    auto tris = sphereHull(u);
    CHECK(tris.size() == size_t(2 * n - 4));
    TriangleMesh m(u, tris);
    CHECK(m.vertexCount() == n);
  }
}

TEST_CASE("sphere of any vertex count, evenly spread") {
  TriangleMesh m = sphere(500, 1.0);
  CHECK(m.vertexCount() == 500);
  auto s = m.edgeLengths();
  CHECK(s.stddev / s.mean < 0.12);
}

TEST_CASE("biconcave cell of eq. (1): exact vertex count, converging area and volume") {
  double previousAreaError = 1e9;
  for (int n : {100, 500, 1000, 3000}) {
    TriangleMesh m = biconcave(n);
    CHECK(m.vertexCount() == n);
    auto s = m.edgeLengths();
    MESSAGE("N_v = ", n, ": area ", m.area(), " volume ", m.volume(), " edge ", s.mean, " +- ",
            s.stddev, " [", s.min, ", ", s.max, "]");
    CHECK(s.stddev / s.mean < 0.15);
    CHECK(s.min > 0.4 * s.mean);
    double areaError = std::abs(m.area() - 134.1) / 134.1;
    CHECK(areaError < previousAreaError);
    previousAreaError = areaError;
    CHECK(m.area() < 134.1 + 0.1);  // an inscribed mesh underestimates
    CHECK(m.volume() < 94.1 + 0.1);
  }
  TriangleMesh fine = biconcave(10000, BiconcaveShape{}, 200);
  CHECK(fine.area() == within(134.1, 0.005));
  CHECK(fine.volume() == within(94.1, 0.005));
  // symmetric about z = 0 and of the asked diameter
  double xmax = 0, zmax = 0;
  for (const auto& x : fine.vertices()) {
    xmax = std::max(xmax, std::abs(x.x()));
    zmax = std::max(zmax, std::abs(x.z()));
  }
  CHECK(2 * xmax == within(7.82, 0.005));
  CHECK(zmax < 1.4);
}
