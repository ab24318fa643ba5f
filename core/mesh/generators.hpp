#pragma once
// Mesh generators: spheres and the biconcave red blood cell of the seed's eq. (1).
#include "core/mesh/triangle_mesh.hpp"

namespace hemo::mesh {

// Convex hull of points that all lie on a sphere around the origin (every point is a vertex);
// triangles counter-clockwise seen from outside.
std::vector<std::array<int, 3>> sphereHull(const std::vector<Vec3>& points);

// Evenly spread points on the unit sphere (Fibonacci spiral), any count >= 4.
std::vector<Vec3> spherePoints(int count);

// Subdivided icosahedron: 10 * 4^k + 2 vertices, projected on a sphere.
TriangleMesh icosphere(int subdivisions, double radius);

// A sphere of exactly `vertices` vertices: spiral points, hull, relaxed edge lengths.
TriangleMesh sphere(int vertices, double radius, int relaxIterations = 200);

// The biconcave shape of eq. (1), with D0 the diameter (a0, a1, a2 of the seed by default):
//   z = +-D0 sqrt(1 - 4 r^2 / D0^2) [a0 + a1 r^2 / D0^2 + a2 r^4 / D0^4].
// Points spread on a sphere, triangulated, mapped onto eq. (1) and relaxed there towards equal
// edge lengths, with Delaunay edge flips in between.
struct BiconcaveShape {
  double diameter = 7.82, a0 = 0.0518, a1 = 2.0026, a2 = -4.491;
  // The surface point for a point u of the unit sphere.
  Vec3 map(const Vec3& u) const;
};
TriangleMesh biconcave(int vertices, const BiconcaveShape& shape = {}, int relaxIterations = 300);

// Flips edges whose two opposite angles sum above pi (one pass); returns the flips made.
int delaunayFlipPass(const std::vector<Vec3>& x, std::vector<std::array<int, 3>>& triangles);

}  // namespace hemo::mesh
