// Dense packing of cells in a tube (cells::packCells): the count asked for, every cell whole
// inside the wall, no two membranes closer than the gap, no vertex inside another cell, each
// checked here by brute force and independently of the packer's own measurements.
#include <doctest/doctest.h>

#include <cmath>

#include "core/base/error.hpp"
#include "core/base/units.hpp"
#include "core/cells/cell_packing.hpp"
#include "core/cells/rbc_model.hpp"
#include "core/mesh/generators.hpp"
#include "core/mesh/inside.hpp"

using namespace hemo;
using cells::Vec3;

namespace {

struct Tube {
  double D, L, side;
  walls::ShapePtr shape;
};

Tube tube(double D, double L) {
  const double side = D + 4;
  return {D, L, side,
          std::make_shared<walls::Cylinder>(0, walls::Point{0, side / 2, side / 2}, D / 2, true)};
}

cells::PackingSetup setupFor(const Tube& t, const mesh::TriangleMesh& m, double hematocrit) {
  cells::PackingSetup s;
  s.mesh = m;
  s.parameters = cells::rbcParameters(cells::RbcProperties{}, cells::publishedRbcUnits(), m);
  s.shape = t.shape;
  s.box = {t.L, t.side, t.side};
  s.hematocrit = hematocrit;
  s.gap = 0.5;
  s.wallGap = 0.5;
  s.seed = 5;
  return s;
}

double minimumImage(double d, double L) {
  return d - L * std::round(d / L);
}

// The checks of a packing, by brute force over every pair of vertices and every vertex.
void checkPacking(const cells::PackingSetup& s, const cells::PackingResult& r) {
  const int nv = s.mesh.vertexCount();
  REQUIRE(r.placed == r.requested);
  REQUIRE(r.positions.size() == static_cast<size_t>(r.placed * nv));
  // within one cell of the hematocrit asked for
  CHECK(std::abs(r.hematocrit - s.hematocrit) <= 0.5 * r.cellVolume / r.fluidVolume + 1e-12);
  double minGap = 1e300, maxWall = -1e300;
  for (size_t i = 0; i < r.positions.size(); ++i) {
    const Vec3& a = r.positions[i];
    maxWall = std::max(maxWall, s.shape->distance({a.x(), a.y(), a.z()}));
    for (size_t j = i + 1; j < r.positions.size(); ++j) {
      if (static_cast<int>(i) / nv == static_cast<int>(j) / nv) continue;
      const Vec3& b = r.positions[j];
      Vec3 d(minimumImage(a.x() - b.x(), s.box[0]), minimumImage(a.y() - b.y(), s.box[1]),
             minimumImage(a.z() - b.z(), s.box[2]));
      minGap = std::min(minGap, d.norm());
    }
  }
  CHECK(minGap >= 0.98 * s.gap);
  CHECK(-maxWall >= 0.98 * s.wallGap);
  CHECK(r.minGap == doctest::Approx(minGap));
  CHECK(r.minWallDistance == doctest::Approx(-maxWall));
  // every cell whole: its shape unwrapped around its first vertex keeps its volume and area
  // within a few per cent, and no vertex of one cell lies inside another
  std::vector<std::vector<Vec3>> shapes(r.placed);
  for (int c = 0; c < r.placed; ++c) {
    const Vec3 origin = r.positions[c * nv];
    for (int k = 0; k < nv; ++k) {
      const Vec3& x = r.positions[c * nv + k];
      shapes[c].push_back(origin + Vec3(minimumImage(x.x() - origin.x(), s.box[0]),
                                        minimumImage(x.y() - origin.y(), s.box[1]),
                                        minimumImage(x.z() - origin.z(), s.box[2])));
    }
    const auto m = s.mesh.withVertices(shapes[c]);
    CHECK(m.volume() == doctest::Approx(s.mesh.volume()).epsilon(0.03));
    CHECK(m.area() == doctest::Approx(s.mesh.area()).epsilon(0.03));
  }
  int insideOther = 0;
  for (int c = 0; c < r.placed; ++c) {
    const mesh::InsideTest test(shapes[c], s.mesh.triangles());
    const Vec3 centre = 0.5 * (test.lower() + test.upper());
    for (int o = 0; o < r.placed; ++o) {
      if (o == c) continue;
      for (const auto& x : shapes[o]) {
        Vec3 q = centre + Vec3(minimumImage(x.x() - centre.x(), s.box[0]),
                               minimumImage(x.y() - centre.y(), s.box[1]),
                               minimumImage(x.z() - centre.z(), s.box[2]));
        if (test.inside(q)) ++insideOther;
      }
    }
  }
  CHECK(insideOther == 0);
  CHECK(r.verticesInsideOthers == 0);
  CHECK(r.complete);
  CHECK(r.scale == 1.0);
}

}  // namespace

TEST_CASE("fluid volume of a tube by the grid against pi R^2 L") {
  const Tube t = tube(10, 20);
  CHECK(cells::fluidVolume(*t.shape, {t.L, t.side, t.side}) ==
        doctest::Approx(M_PI * 25 * 20).epsilon(0.002));
}

TEST_CASE(
    "red cells packed at Ht 0.45 in a 10 um tube: the count asked for, whole, apart and inside") {
  // a coarse cell keeps the test short; the experiment packs 500-vertex cells the same way
  const auto m = mesh::biconcave(150);
  const Tube t = tube(10, 16);
  auto s = setupFor(t, m, 0.45);
  const auto r = cells::packCells(s);
  CHECK(r.requested == static_cast<int>(std::lround(0.45 * r.fluidVolume / r.cellVolume)));
  checkPacking(s, r);
  // the same packing on two threads
  s.threads = 2;
  const auto r2 = cells::packCells(s);
  REQUIRE(r2.positions.size() == r.positions.size());
  bool same = true;
  for (size_t k = 0; k < r.positions.size(); ++k) same = same && r.positions[k] == r2.positions[k];
  CHECK(same);
}

TEST_CASE("a count instead of a hematocrit, and a packing too dense to reach") {
  const auto m = mesh::biconcave(150);
  const Tube t = tube(10, 16);
  auto s = setupFor(t, m, 0);
  s.count = 3;
  const auto r = cells::packCells(s);
  CHECK(r.placed == 3);
  CHECK(r.targetHematocrit == doctest::Approx(3 * r.cellVolume / r.fluidVolume));
  s.hematocrit = r.targetHematocrit;
  s.count = 0;
  checkPacking(s, r);
  // far beyond what fits: reported, not dropped silently
  auto dense = setupFor(t, m, 0.9);
  dense.finalIterations = 300;
  dense.stageIterations = 50;
  const auto d = cells::packCells(dense);
  CHECK_FALSE(d.complete);
  CHECK(!d.message.empty());
}

TEST_CASE("packing errors name what is wrong") {
  const auto m = mesh::biconcave(150);
  const Tube t = tube(10, 16);
  auto bad = [&](auto change, const char* text) {
    auto s = setupFor(t, m, 0.3);
    change(s);
    CHECK_THROWS_WITH_AS(cells::packCells(s), doctest::Contains(text), Error);
  };
  bad([](auto& s) { s.hematocrit = 1.2; }, "hematocrit must be in (0, 1)");
  bad([](auto& s) { s.count = -2; }, "count must be >= 0");
  bad([](auto& s) { s.count = 2; }, "not both");
  bad([](auto& s) { s.box[1] = 0; }, "box lengths must be positive");
  bad([](auto& s) { s.gap = -1; }, "gap and wall_gap");
  bad([](auto& s) { s.startScale = 0; }, "start_scale");
  bad([](auto& s) { s.parameters.mu0 = 0; }, "parameters");
  bad(
      [&](auto& s) {
        s.shape = std::make_shared<walls::Cylinder>(0, walls::Point{-100, -100, -100}, 1, true);
      },
      "no fluid");
}
