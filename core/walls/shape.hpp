#pragma once
// Wall shapes as signed distance functions (section 2.2 of the seed: walls of any shape). The
// convention: distance(x) < 0 in the fluid, > 0 inside the wall, |distance| the distance to
// the surface (exact for the analytic shapes, interpolated for a sampled grid).
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace hemo::walls {

using Point = std::array<double, 3>;

class Shape {
 public:
  virtual ~Shape() = default;
  virtual double distance(const Point& x) const = 0;
  virtual std::string describe() const = 0;
  // Outward (into the wall) unit normal by central differences of the distance.
  Point gradient(const Point& x, double h = 1e-6) const;
  // The same by forward differences from the distance at x, known already (three evaluations
  // instead of six; less accurate across a kink of the shape).
  Point forwardGradient(const Point& x, double distanceAtX, double h = 1e-6) const;
};

using ShapePtr = std::shared_ptr<const Shape>;

// The half-space beyond a plane: fluid on the side the normal points to.
class Plane : public Shape {
 public:
  Plane(Point point, Point normal);
  double distance(const Point& x) const override;
  std::string describe() const override;

 private:
  Point point_, normal_;
};

// A parallel-plate channel: fluid where lower < x[axis] < upper, wall on both sides.
class Channel : public Shape {
 public:
  Channel(int axis, double lower, double upper);
  double distance(const Point& x) const override;
  std::string describe() const override;
  int axis() const { return axis_; }
  double lower() const { return lower_; }
  double upper() const { return upper_; }

 private:
  int axis_;
  double lower_, upper_;
};

// An infinite cylinder along an axis through `center`: a tube with the fluid inside, or (with
// fluidInside = false) a post with the fluid around it.
class Cylinder : public Shape {
 public:
  Cylinder(int axis, Point center, double radius, bool fluidInside);
  double distance(const Point& x) const override;
  std::string describe() const override;
  int axis() const { return axis_; }
  const Point& center() const { return center_; }
  double radius() const { return radius_; }
  bool fluidInside() const { return inside_; }

 private:
  int axis_;
  Point center_;
  double radius_;
  bool inside_;
};

// A sphere: fluid inside (a cavity) or outside (an obstacle).
class Sphere : public Shape {
 public:
  Sphere(Point center, double radius, bool fluidInside);
  double distance(const Point& x) const override;
  std::string describe() const override;

 private:
  Point center_;
  double radius_;
  bool inside_;
};

// An axis-aligned box: fluid inside (a closed container or a rectangular duct when the box
// spans a periodic axis) or outside (a block).
class BoxShape : public Shape {
 public:
  BoxShape(Point lower, Point upper, bool fluidInside);
  double distance(const Point& x) const override;
  std::string describe() const override;

 private:
  Point lower_, upper_;
  bool inside_;
};

// Several shapes together: the wall is every part of each (the fluid is where all of them
// leave fluid), distance = max of the parts.
class Union : public Shape {
 public:
  explicit Union(std::vector<ShapePtr> parts);
  double distance(const Point& x) const override;
  std::string describe() const override;

 private:
  std::vector<ShapePtr> parts_;
};

// A distance sampled on a regular grid over [lower, upper] (any shape), trilinearly
// interpolated; points outside the grid take the value at the nearest grid point plus the
// distance to it (so the wall continues beyond the grid).
class GridShape : public Shape {
 public:
  GridShape(Point lower, std::array<int, 3> points, double spacing, std::vector<double> values);
  double distance(const Point& x) const override;
  std::string describe() const override;
  const std::array<int, 3>& points() const { return points_; }

 private:
  Point lower_;
  std::array<int, 3> points_;
  double spacing_, inverseSpacing_;
  std::vector<double> values_;  // x fastest
};

}  // namespace hemo::walls
