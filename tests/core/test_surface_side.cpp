// The side of a surface next to it (core/cells/surface_side.hpp): the closest point of a triangle
// against a brute-force search over the triangle, and the side from a patch of triangles against
// the generalised winding number of the whole surface, next to sharp creases and vertices.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "core/cells/surface_side.hpp"
#include "core/mesh/generators.hpp"
#include "core/mesh/inside.hpp"
#include "tests/core/chevron_bar.hpp"

using namespace hemo;
using mesh::Vec3;

TEST_CASE("the closest point of a triangle, against a search over the triangle") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  auto random = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  int features[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a = random(), b = random(), c = random(), q = 1.5 * random();
    int feature = -1;
    const Vec3 p = cells::closestPointOnTriangle(q, a, b, c, feature);
    REQUIRE((feature >= 0 && feature <= 6));
    ++features[feature];
    // the search: a grid of 400 x 400 points over the triangle
    const int n = 400;
    double best = HUGE_VAL;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 s = a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a);
        best = std::min(best, (q - s).norm());
      }
    const double grid = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / n;
    CHECK((q - p).norm() <= best + 1e-12);
    CHECK((q - p).norm() >= best - grid);
    // the feature it names
    const Vec3 n0 = (b - a).cross(c - a);
    if (feature == 0) CHECK(std::abs((p - a).dot(n0)) < 1e-12 * n0.norm());
    if (feature >= 1 && feature <= 3)
      CHECK((p - (feature == 1 ? a : feature == 2 ? b : c)).norm() == 0);
    if (feature >= 4) {
      const Vec3 e0 = feature == 4   ? a
                      : feature == 5 ? b
                                     : c,
                 e1 = feature == 4   ? b
                      : feature == 5 ? c
                                     : a;
      CHECK((p - e0).cross(e1 - e0).norm() < 1e-12);
    }
  }
  // every kind of feature was met
  for (int f = 0; f < 7; ++f) CHECK(features[f] > 0);
}

namespace {

// Points next to random places of the surface, their side from the triangles around the place
// against the winding number of the whole surface (outward normals: inside is -1).
void checkSides(const mesh::TriangleMesh& surface, double nearest, double furthest, uint64_t seed) {
  const auto& x = surface.vertices();
  const auto& tris = surface.triangles();
  const cells::VertexFans fans(tris, surface.vertexCount());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> pick(0, surface.triangleCount() - 1);
  int sides[2] = {0, 0};
  for (int trial = 0; trial < 4000; ++trial) {
    const int t = pick(rng);
    // a place of the triangle, often next to an edge or a vertex
    double w[3] = {u(rng), u(rng), u(rng)};
    if (trial % 2) w[trial % 3] *= 1e-6;
    if (trial % 4 == 1) w[(trial + 1) % 3] *= 1e-6;
    const double total = w[0] + w[1] + w[2];
    Vec3 place = Vec3::Zero();
    for (int v = 0; v < 3; ++v) place += (w[v] / total) * x[tris[t][v]];
    Vec3 direction(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
    const Vec3 q = place + std::exp(std::log(nearest) + u(rng) * std::log(furthest / nearest)) *
                               direction.normalized();
    std::vector<int> patch;
    for (int v : tris[t]) patch.insert(patch.end(), fans.begin(v), fans.end(v));
    const double winding = mesh::windingNumber(x, tris, q);
    if (std::abs(winding - 0.5) < 0.4) continue;  // on the surface, within the rounding
    const int expected = winding > 0.5 ? -1 : 1;
    INFO("point ", q.transpose(), " winding ", winding, " next to triangle ", t);
    CHECK(cells::sideOfSurface(q, patch, tris, fans, x) == expected);
    ++sides[expected > 0];
  }
  CHECK(sides[0] > 1000);
  CHECK(sides[1] > 1000);
}

}  // namespace

TEST_CASE(
    "the side of a surface next to a crease bent by 150 degrees, against the winding number") {
  // points within 1e-7 to 1e-3 of the bar's faces, next to its crease and corners too: the
  // triangles around the nearest face hold the closest point
  checkSides(test::chevronBar(), 1e-7, 1e-3, 3);
}

TEST_CASE("the side of a bumpy sphere, against the winding number") {
  auto sphere = mesh::icosphere(2, 1.0);
  std::vector<Vec3> bumpy = sphere.vertices();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.7, 1.3);
  for (auto& v : bumpy) v *= u(rng);
  checkSides(sphere.withVertices(bumpy), 1e-7, 1e-3, 7);
}
