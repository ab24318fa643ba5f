#include "core/mesh/generators.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/base/error.hpp"

namespace hemo::mesh {

namespace {

double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& q) {
  return (b - a).cross(c - a).dot(q - a);
}

struct HullFace {
  int v[3];
  int nb[3];  // neighbour across edge v[k] -> v[k+1]
  bool alive = true;
  int stamp = -1;
};

}  // namespace

namespace {

// The hull under construction: its faces (dead ones kept, so indices stay valid).
struct Hull {
  const std::vector<Vec3>& p;
  std::vector<HullFace> faces;
  int stamp = 0;

  int addFace(int a, int b, int c) {
    HullFace f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    f.nb[0] = f.nb[1] = f.nb[2] = -1;
    faces.push_back(f);
    return static_cast<int>(faces.size()) - 1;
  }
  bool visible(int f, const Vec3& x) const {
    return orient(p[faces[f].v[0]], p[faces[f].v[1]], p[faces[f].v[2]], x) > 0;
  }

  // A first tetrahedron of well separated points; returns its vertices.
  std::array<int, 4> start() {
    const int n = static_cast<int>(p.size());
    int i0 = 0, i1 = 0, i2 = 0, i3 = 0;
    for (int i = 0; i < n; ++i)
      if ((p[i] - p[i0]).squaredNorm() > (p[i1] - p[i0]).squaredNorm()) i1 = i;
    double best = -1;
    for (int i = 0; i < n; ++i) {
      double d = (p[i] - p[i0]).cross(p[i1] - p[i0]).squaredNorm();
      if (d > best) best = d, i2 = i;
    }
    best = -1;
    for (int i = 0; i < n; ++i) {
      double d = std::abs(orient(p[i0], p[i1], p[i2], p[i]));
      if (d > best) best = d, i3 = i;
    }
    if (best <= 0) fail("hull: the points are coplanar");
    if (orient(p[i0], p[i1], p[i2], p[i3]) > 0) std::swap(i1, i2);  // i3 below face (i0, i1, i2)
    addFace(i0, i1, i2);
    addFace(i0, i3, i1);
    addFace(i1, i3, i2);
    addFace(i2, i3, i0);
    // neighbours of the tetrahedron by matching reversed edges
    for (int f = 0; f < 4; ++f)
      for (int k = 0; k < 3; ++k)
        for (int g = 0; g < 4; ++g)
          for (int m = 0; m < 3; ++m)
            if (faces[f].v[k] == faces[g].v[(m + 1) % 3] && faces[f].v[(k + 1) % 3] == faces[g].v[m])
              faces[f].nb[k] = g;
    return {i0, i1, i2, i3};
  }

  // A live face that point q sees: a walk towards it from `last`, then a scan.
  int visibleFace(int q, int last) const {
    const int n = static_cast<int>(p.size());
    const Vec3& x = p[q];
    int f = last;
    if (!faces[f].alive) f = 0;
    while (!faces[f].alive) ++f;
    for (int steps = 0; steps < n && !visible(f, x); ++steps) {
      auto distance = [&](int g) {
        return (p[faces[g].v[0]] + p[faces[g].v[1]] + p[faces[g].v[2]] - 3 * x).squaredNorm();
      };
      int next = f;
      for (int k = 0; k < 3; ++k)
        if (distance(faces[f].nb[k]) < distance(next)) next = faces[f].nb[k];
      if (next == f) break;
      f = next;
    }
    if (!visible(f, x)) {
      f = -1;
      for (int g = 0; g < static_cast<int>(faces.size()) && f < 0; ++g)
        if (faces[g].alive && visible(g, x)) f = g;
      if (f < 0) fail("hull: point ", q, " is inside the hull (the points are not on a sphere)");
    }
    return f;
  }

  // Adds point q, seen from face f: the visible region goes, a cone of new faces closes the
  // horizon; returns one of the new faces.
  int addPoint(int q, int f, std::vector<int>& startsAt, std::vector<int>& endsAt,
               std::vector<int>& stack, std::vector<int>& seen) {
    const Vec3& x = p[q];
    ++stamp;
    seen.clear();
    stack.assign(1, f);
    faces[f].stamp = stamp;
    while (!stack.empty()) {
      int g = stack.back();
      stack.pop_back();
      seen.push_back(g);
      for (int k = 0; k < 3; ++k) {
        int h = faces[g].nb[k];
        if (faces[h].stamp != stamp && visible(h, x)) {
          faces[h].stamp = stamp;
          stack.push_back(h);
        }
      }
    }
    std::vector<int> created;
    for (int g : seen)
      for (int k = 0; k < 3; ++k) {
        int h = faces[g].nb[k];
        if (faces[h].stamp == stamp) continue;
        int a = faces[g].v[k], b = faces[g].v[(k + 1) % 3];
        int nf = addFace(a, b, q);
        faces[nf].nb[0] = h;
        for (int m = 0; m < 3; ++m)
          if (faces[h].nb[m] == g) faces[h].nb[m] = nf;
        startsAt[a] = nf;
        endsAt[b] = nf;
        created.push_back(nf);
      }
    for (int nf : created) {
      faces[nf].nb[1] = startsAt[faces[nf].v[1]];  // edge b -> q meets the face starting at b
      faces[nf].nb[2] = endsAt[faces[nf].v[0]];    // edge q -> a meets the face ending at a
    }
    for (int nf : created) startsAt[faces[nf].v[0]] = endsAt[faces[nf].v[1]] = -1;
    for (int g : seen) faces[g].alive = false;
    return created.front();
  }
};

}  // namespace

std::vector<std::array<int, 3>> sphereHull(const std::vector<Vec3>& p) {
  const int n = static_cast<int>(p.size());
  if (n < 4) fail("hull: need at least 4 points, got ", n);
  Hull hull{p, {}, 0};
  const std::array<int, 4> first = hull.start();
  std::vector<int> startsAt(n, -1), endsAt(n, -1), stack, visible;
  int last = 0;
  for (int q = 0; q < n; ++q) {
    if (q == first[0] || q == first[1] || q == first[2] || q == first[3]) continue;
    last = hull.addPoint(q, hull.visibleFace(q, last), startsAt, endsAt, stack, visible);
  }
  std::vector<std::array<int, 3>> out;
  for (const auto& f : hull.faces)
    if (f.alive) out.push_back({f.v[0], f.v[1], f.v[2]});
  return out;
}

std::vector<Vec3> spherePoints(int count) {
  if (count < 4) fail("sphere: at least 4 vertices, got ", count);
  std::vector<Vec3> u(count);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    double z = 1 - (2 * i + 1.0) / count;
    double r = std::sqrt(std::max(0.0, 1 - z * z));
    u[i] = Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return u;
}

TriangleMesh icosphere(int subdivisions, double radius) {
  if (subdivisions < 0 || subdivisions > 7) fail("icosphere: subdivisions must be 0 to 7, got ", subdivisions);
  if (!(radius > 0)) fail("icosphere: radius must be positive, got ", radius);
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& x : v) x.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return middle[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (auto [a, b, c] : f) {
      int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      g.push_back({a, ab, ca});
      g.push_back({b, bc, ab});
      g.push_back({c, ca, bc});
      g.push_back({ab, bc, ca});
    }
    f.swap(g);
  }
  for (auto& x : v) x *= radius;
  return TriangleMesh(std::move(v), std::move(f));
}

int delaunayFlipPass(const std::vector<Vec3>& x, std::vector<std::array<int, 3>>& tris) {
  // directed edge -> (triangle, slot)
  std::map<std::pair<int, int>, std::pair<int, int>> directed;
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) directed[{tris[t][k], tris[t][(k + 1) % 3]}] = {t, k};
  std::vector<bool> touched(tris.size(), false);
  std::map<std::pair<int, int>, bool> edgeExists;
  for (auto& [key, value] : directed) edgeExists[std::minmax(key.first, key.second)] = true;
  auto angle = [&](int apex, int a, int b) {
    Vec3 u = x[a] - x[apex], w = x[b] - x[apex];
    return std::atan2(u.cross(w).norm(), u.dot(w));
  };
  int flips = 0;
  for (auto& [key, value] : directed) {
    auto [a, b] = key;
    if (a > b) continue;
    auto twin = directed.find({b, a});
    auto [t1, k1] = value;
    auto [t2, k2] = twin->second;
    if (touched[t1] || touched[t2]) continue;
    int c = tris[t1][(k1 + 2) % 3], d = tris[t2][(k2 + 2) % 3];
    if (c == d || edgeExists.count(std::minmax(c, d))) continue;
    if (angle(c, a, b) + angle(d, b, a) <= M_PI + 1e-9) continue;
    // (a, b, c) and (b, a, d) become (c, a, d) and (d, b, c)
    tris[t1] = {c, a, d};
    tris[t2] = {d, b, c};
    touched[t1] = touched[t2] = true;
    edgeExists.erase(std::minmax(a, b));
    edgeExists[std::minmax(c, d)] = true;
    ++flips;
  }
  return flips;
}

namespace {

// Relaxes vertices towards equal edge lengths on a surface given by map(u), u on the unit
// sphere; moves u along the sphere using the map's Jacobian in the tangent plane.
template <typename Map, typename Jacobian>
void relaxOnSurface(std::vector<Vec3>& u, std::vector<std::array<int, 3>>& tris, const Map& map,
                    const Jacobian& jacobian, int iterations) {
  const int n = static_cast<int>(u.size());
  std::vector<Vec3> x(n), move(n);
  for (int it = 0; it < iterations; ++it) {
    for (int i = 0; i < n; ++i) x[i] = map(u[i]);
    if (it % 20 == 0) {
      for (int pass = 0; pass < 5 && delaunayFlipPass(x, tris) > 0; ++pass) {
      }
    }
    // edges from the triangles (each twice, once per direction)
    double meanLength = 0;
    int edgeCount = 0;
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) {
        meanLength += (x[t[k]] - x[t[(k + 1) % 3]]).norm();
        ++edgeCount;
      }
    meanLength /= edgeCount;
    std::fill(move.begin(), move.end(), Vec3::Zero());
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) {
        int a = t[k], b = t[(k + 1) % 3];
        Vec3 d = x[b] - x[a];
        double l = d.norm();
        // each undirected edge is seen twice: half the correction each time
        move[a] += 0.5 * 0.1 * (l - meanLength) / l * d;
        move[b] -= 0.5 * 0.1 * (l - meanLength) / l * d;
      }
    for (int i = 0; i < n; ++i) {
      // tangent basis of the sphere at u, and the least-squares step in it
      Vec3 t1 = u[i].unitOrthogonal(), t2 = u[i].cross(t1);
      Eigen::Matrix3d J = jacobian(u[i]);
      Eigen::Matrix<double, 3, 2> JT;
      JT.col(0) = J * t1;
      JT.col(1) = J * t2;
      Eigen::Vector2d step = (JT.transpose() * JT).ldlt().solve(JT.transpose() * move[i]);
      u[i] = (u[i] + step[0] * t1 + step[1] * t2).normalized();
    }
  }
}

}  // namespace

TriangleMesh sphere(int vertices, double radius, int relaxIterations) {
  if (!(radius > 0)) fail("sphere: radius must be positive, got ", radius);
  std::vector<Vec3> u = spherePoints(vertices);
  auto tris = sphereHull(u);
  relaxOnSurface(
      u, tris, [&](const Vec3& v) { return Vec3(radius * v); },
      [&](const Vec3&) { return Eigen::Matrix3d(radius * Eigen::Matrix3d::Identity()); },
      relaxIterations);
  std::vector<Vec3> x(u.size());
  for (size_t i = 0; i < u.size(); ++i) x[i] = radius * u[i];
  return TriangleMesh(std::move(x), std::move(tris));
}

Vec3 BiconcaveShape::map(const Vec3& u) const {
  // with 2r/D0 = sqrt(ux^2 + uy^2) on the unit sphere, sqrt(1 - 4r^2/D0^2) = |uz|: smooth in u
  const double s = u.x() * u.x() + u.y() * u.y();  // = 4 r^2 / D0^2
  const double g = a0 + a1 * s / 4 + a2 * s * s / 16;
  return Vec3(0.5 * diameter * u.x(), 0.5 * diameter * u.y(), diameter * u.z() * g);
}

TriangleMesh biconcave(int vertices, const BiconcaveShape& shape, int relaxIterations) {
  if (vertices < 12 || vertices > 200000)
    fail("biconcave: vertices must be between 12 and 200000, got ", vertices);
  if (!(shape.diameter > 0)) fail("biconcave: diameter must be positive, got ", shape.diameter);
  std::vector<Vec3> u = spherePoints(vertices);
  auto tris = sphereHull(u);
  const double D0 = shape.diameter;
  auto jacobian = [&](const Vec3& v) {
    const double s = v.x() * v.x() + v.y() * v.y();
    const double g = shape.a0 + shape.a1 * s / 4 + shape.a2 * s * s / 16;
    const double dg = shape.a1 / 4 + shape.a2 * s / 8;  // dg/ds
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    J(0, 0) = J(1, 1) = 0.5 * D0;
    J(2, 0) = D0 * v.z() * dg * 2 * v.x();
    J(2, 1) = D0 * v.z() * dg * 2 * v.y();
    J(2, 2) = D0 * g;
    return J;
  };
  relaxOnSurface(u, tris, [&](const Vec3& v) { return shape.map(v); }, jacobian, relaxIterations);
  std::vector<Vec3> x(u.size());
  for (size_t i = 0; i < u.size(); ++i) x[i] = shape.map(u[i]);
  for (int pass = 0; pass < 10 && delaunayFlipPass(x, tris) > 0; ++pass) {
  }
  return TriangleMesh(std::move(x), std::move(tris));
}

}  // namespace hemo::mesh
