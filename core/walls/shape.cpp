#include "core/walls/shape.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"

namespace hemo::walls {

namespace {
const char* kAxis = "xyz";

std::string point(const Point& p) {
  return message("(", p[0], ", ", p[1], ", ", p[2], ")");
}

void checkFinite(const Point& p, const char* what, const char* shape) {
  for (double c : p)
    if (!std::isfinite(c)) fail(shape, ": ", what, " must have finite components");
}

void checkAxis(int axis, const char* shape) {
  if (axis < 0 || axis > 2) fail(shape, ": axis must be x, y or z");
}
}  // namespace

Point Shape::gradient(const Point& x, double h) const {
  Point g{};
  double norm2 = 0;
  for (int a = 0; a < 3; ++a) {
    Point up = x, down = x;
    up[a] += h;
    down[a] -= h;
    g[a] = (distance(up) - distance(down)) / (2 * h);
    norm2 += g[a] * g[a];
  }
  if (norm2 > 0)
    for (double& c : g) c /= std::sqrt(norm2);
  return g;
}

Point Shape::forwardGradient(const Point& x, double distanceAtX, double h) const {
  Point g{};
  double norm2 = 0;
  for (int a = 0; a < 3; ++a) {
    Point up = x;
    up[a] += h;
    g[a] = (distance(up) - distanceAtX) / h;
    norm2 += g[a] * g[a];
  }
  if (norm2 > 0)
    for (double& c : g) c /= std::sqrt(norm2);
  return g;
}

// ---------------------------------------------------------------- plane

Plane::Plane(Point point, Point normal) : point_(point), normal_(normal) {
  checkFinite(point, "point", "plane");
  checkFinite(normal, "normal", "plane");
  double n = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  if (!(n > 0)) fail("plane: the normal must not be zero");
  for (double& c : normal_) c /= n;
}

double Plane::distance(const Point& x) const {
  // the normal points into the fluid
  return -((x[0] - point_[0]) * normal_[0] + (x[1] - point_[1]) * normal_[1] +
           (x[2] - point_[2]) * normal_[2]);
}

std::string Plane::describe() const {
  return message("plane through ", point(point_), ", fluid towards ", point(normal_));
}

// ---------------------------------------------------------------- channel

Channel::Channel(int axis, double lower, double upper) : axis_(axis), lower_(lower), upper_(upper) {
  checkAxis(axis, "channel");
  if (!std::isfinite(lower) || !std::isfinite(upper))
    fail("channel: lower and upper must be finite");
  if (!(upper > lower))
    fail("channel: upper (", upper, ") must be above lower (", lower, "), or no fluid is left");
}

double Channel::distance(const Point& x) const {
  return std::max(lower_ - x[axis_], x[axis_] - upper_);
}

std::string Channel::describe() const {
  return message("channel with fluid between ", kAxis[axis_], " = ", lower_, " and ", upper_);
}

// ---------------------------------------------------------------- cylinder

Cylinder::Cylinder(int axis, Point center, double radius, bool fluidInside)
    : axis_(axis), center_(center), radius_(radius), inside_(fluidInside) {
  checkAxis(axis, "cylinder");
  checkFinite(center, "center", "cylinder");
  if (!(radius > 0) || !std::isfinite(radius)) fail("cylinder: radius must be > 0, got ", radius);
}

double Cylinder::distance(const Point& x) const {
  const int b = (axis_ + 1) % 3, c = (axis_ + 2) % 3;
  const double db = x[b] - center_[b], dc = x[c] - center_[c];
  const double d = std::sqrt(db * db + dc * dc) - radius_;
  return inside_ ? d : -d;
}

std::string Cylinder::describe() const {
  return message(inside_ ? "tube" : "post", " of radius ", radius_, " along ", kAxis[axis_],
                 " through ", point(center_));
}

// ---------------------------------------------------------------- sphere

Sphere::Sphere(Point center, double radius, bool fluidInside)
    : center_(center), radius_(radius), inside_(fluidInside) {
  checkFinite(center, "center", "sphere");
  if (!(radius > 0) || !std::isfinite(radius)) fail("sphere: radius must be > 0, got ", radius);
}

double Sphere::distance(const Point& x) const {
  double r2 = 0;
  for (int a = 0; a < 3; ++a) r2 += (x[a] - center_[a]) * (x[a] - center_[a]);
  const double d = std::sqrt(r2) - radius_;
  return inside_ ? d : -d;
}

std::string Sphere::describe() const {
  return message(inside_ ? "spherical cavity" : "sphere", " of radius ", radius_, " at ",
                 point(center_));
}

// ---------------------------------------------------------------- box

BoxShape::BoxShape(Point lower, Point upper, bool fluidInside)
    : lower_(lower), upper_(upper), inside_(fluidInside) {
  checkFinite(lower, "lower", "box");
  checkFinite(upper, "upper", "box");
  for (int a = 0; a < 3; ++a)
    if (!(upper[a] > lower[a])) fail("box: upper must exceed lower along ", kAxis[a]);
}

double BoxShape::distance(const Point& x) const {
  // exact distance to the surface of the box: outside, the length of the excess; inside, minus
  // the distance to the nearest face
  double outside2 = 0, inside = -HUGE_VAL;
  for (int a = 0; a < 3; ++a) {
    const double half = 0.5 * (upper_[a] - lower_[a]);
    const double q = std::fabs(x[a] - 0.5 * (upper_[a] + lower_[a])) - half;
    if (q > 0) outside2 += q * q;
    inside = std::max(inside, q);
  }
  const double d = outside2 > 0 ? std::sqrt(outside2) : inside;
  return inside_ ? d : -d;
}

std::string BoxShape::describe() const {
  return message(inside_ ? "box container " : "block ", point(lower_), " to ", point(upper_));
}

// ---------------------------------------------------------------- union

Union::Union(std::vector<ShapePtr> parts) : parts_(std::move(parts)) {
  if (parts_.empty()) fail("union: needs at least one shape");
  for (const auto& p : parts_)
    if (!p) fail("union: a part is missing");
}

double Union::distance(const Point& x) const {
  double d = -HUGE_VAL;
  for (const auto& p : parts_) d = std::max(d, p->distance(x));
  return d;
}

std::string Union::describe() const {
  std::string s = "union of";
  for (size_t k = 0; k < parts_.size(); ++k) s += (k ? "; " : " ") + parts_[k]->describe();
  return s;
}

// ---------------------------------------------------------------- sampled grid

GridShape::GridShape(Point lower, std::array<int, 3> points, double spacing,
                     std::vector<double> values)
    : lower_(lower), points_(points), spacing_(spacing), values_(std::move(values)) {
  checkFinite(lower, "lower", "grid");
  if (!(spacing > 0) || !std::isfinite(spacing)) fail("grid: spacing must be > 0, got ", spacing);
  size_t n = 1;
  for (int a = 0; a < 3; ++a) {
    if (points[a] < 2) fail("grid: needs at least 2 points along ", kAxis[a], ", got ", points[a]);
    n *= size_t(points[a]);
  }
  if (values_.size() != n) fail("grid: expected ", n, " values, got ", values_.size());
  for (size_t k = 0; k < n; ++k)
    if (!std::isfinite(values_[k])) fail("grid: value ", k + 1, " is not a finite number");
  inverseSpacing_ = 1 / spacing;
}

double GridShape::distance(const Point& x) const {
  int cell[3];
  double frac[3], beyond2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double top = (points_[a] - 1) * spacing_;
    double u = x[a] - lower_[a];
    if (u < 0 || u > top) {  // outside the grid: clamp and add the distance to the grid
      const double clamped = std::clamp(u, 0.0, top);
      beyond2 += (u - clamped) * (u - clamped);
      u = clamped;
    }
    const double s = u * inverseSpacing_;
    cell[a] = std::min(static_cast<int>(s), points_[a] - 2);
    frac[a] = s - cell[a];
  }
  auto at = [&](int i, int j, int k) {
    return values_[(size_t(k) * points_[1] + j) * points_[0] + i];
  };
  double d = 0;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const double w = (di ? frac[0] : 1 - frac[0]) * (dj ? frac[1] : 1 - frac[1]) *
                         (dk ? frac[2] : 1 - frac[2]);
        d += w * at(cell[0] + di, cell[1] + dj, cell[2] + dk);
      }
  return d + std::sqrt(beyond2);
}

std::string GridShape::describe() const {
  return message("sampled distance on ", points_[0], " x ", points_[1], " x ", points_[2],
                 " points, spacing ", spacing_, " from ", point(lower_));
}

}  // namespace hemo::walls
