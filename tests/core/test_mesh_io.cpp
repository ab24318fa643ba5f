// OFF and PLY: round trips, binary PLY, and each kind of broken file.
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/base/error.hpp"
#include "core/mesh/generators.hpp"
#include "core/mesh/mesh_io.hpp"

using namespace hemo::mesh;

namespace {
std::string tempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / "hemodpd_test_mesh_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
std::string writeText(const std::string& name, const std::string& text) {
  std::string p = tempPath(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}
const char* tetraOff = "OFF\n# a tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}  // namespace

TEST_CASE("OFF and PLY round trips keep vertices and triangles exactly") {
  TriangleMesh m = biconcave(200, BiconcaveShape{}, 50);
  for (const char* name : {"cell.off", "cell.ply", "CELL.PLY"}) {
    std::string p = tempPath(name);
    saveMesh(m, p);
    TriangleMesh back = loadMesh(p);
    CHECK(back.vertices() == m.vertices());
    CHECK(back.triangles() == m.triangles());
  }
  CHECK(readOff(writeText("tetra.off", tetraOff)).volume() == doctest::Approx(1.0 / 6));
}

TEST_CASE("binary PLY, little and big endian, with extra properties") {
  for (bool big : {false, true}) {
    std::string header = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                         " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                         "property uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    std::string body;
    auto put = [&](const void* p, int n) {
      std::string bytes(static_cast<const char*>(p), n);
      if (big) std::reverse(bytes.begin(), bytes.end());
      body += bytes;
    };
    float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (auto& x : v) {
      for (float c : x) put(&c, 4);
      unsigned char red = 200;
      put(&red, 1);
    }
    int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (auto& t : f) {
      unsigned char three = 3;
      put(&three, 1);
      for (int i : t) put(&i, 4);
    }
    TriangleMesh m = readPly(writeText(big ? "big.ply" : "little.ply", header + body));
    CHECK(m.vertexCount() == 4);
    CHECK(m.volume() == doctest::Approx(1.0 / 6));
    // truncated: the error names the byte
    CHECK_THROWS_WITH_AS(readPly(writeText("cut.ply", header + body.substr(0, body.size() - 3))),
                         doctest::Contains("truncated binary data"), hemo::Error);
  }
}

TEST_CASE("broken files: each gets an error with the place and the problem") {
  struct Case {
    const char* name;
    std::string text;
    const char* expected;
  };
  std::string ok = tetraOff;
  const Case cases[] = {
      {"a.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n", "unexpected end of file after line 5"},
      {"b.off", "OFF\n4 4 6\n0 0 0\n1 0 x\n", "b.off:4: expected a vertex coordinate, got 'x'"},
      {"c.off", "PLY\n", "not an OFF file"},
      {"d.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2 3\n", "only triangles"},
      {"e.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 9\n3 1 2 3\n", "refers to vertex 9"},
      {"f.off", "OFF\n5 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n", "not closed"},
      {"g.off", "OFF\n-4 4 6\n", "implausible counts"},
      {"h.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n", "unexpected end of file in the PLY header"},
      {"i.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0 0\n", "truncated data"},
      {"j.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "unknown PLY property type 'quad'"},
      {"k.ply", "solid\n", "not a PLY file"},
      {"l.ply", "ply\nelement vertex 0\nend_header\n", "no format line"},
      {"m.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float z\nend_header\n1 2\n", "lacks x, y or z"},
  };
  for (const auto& c : cases) {
    std::string p = writeText(c.name, c.text);
    CHECK_THROWS_WITH_AS(loadMesh(p), doctest::Contains(c.expected), hemo::Error);
  }
  CHECK_THROWS_WITH_AS(loadMesh(tempPath("missing.off")), doctest::Contains("cannot open"), hemo::Error);
  CHECK_THROWS_WITH_AS(loadMesh("cell.stl"), doctest::Contains("unknown extension 'stl'"), hemo::Error);
}
