#pragma once
// The geometry of bounce-back on membranes (membrane_bounce.hpp): when a moving point meets a
// moving triangle during a step, and the grids that narrow the search to a few triangles.
#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/mesh/triangle_mesh.hpp"

namespace hemo::cells {

using mesh::Vec3;

// The earliest meeting of a moving point with a moving triangle during one step (exposed for
// tests): point p0 + t dp, vertices a0 + t da, b0 + t db, c0 + t dc, t in [0, 1]. Returns false
// when they do not meet; otherwise t, the barycentric weights (wa, wb, wc) of the meeting point
// in the triangle, and the side of the triangle's plane the point was on just before (+1: the
// side its normal (b - a) x (c - a) points to).
struct SweptHit {
  double t, wa, wb, wc, side;
};
bool sweptTriangleHit(const double* p0, const double* dp, const double* a0, const double* da,
                      const double* b0, const double* db, const double* c0, const double* dc,
                      SweptHit& hit);

// Boxes (lower corner, upper corner) listed in the bins of a grid over a region, each in every
// bin that it meets when widened by `widen`: a query of the bins that a box meets finds every
// listed box that meets it.
struct BoxBins {
  Vec3 lo, hi;  // the grid's region
  int dims[3] = {0, 0, 0};
  double scale[3] = {0, 0, 0};  // bins per unit length along each axis
  std::vector<int> start, members;

  void build(const std::vector<std::array<double, 6>>& boxes, const Vec3& regionLo,
             const Vec3& regionHi, double binSize, double widen);
  int bin(int a, double v) const { return std::clamp(int((v - lo[a]) * scale[a]), 0, dims[a] - 1); }
  size_t flat(int i, int j, int k) const { return (size_t(i) * dims[1] + j) * dims[2] + k; }
  // the bins from range[0..2] to range[3..5], inclusive
  template <class F>
  void forBins(const std::array<int, 6>& range, F&& f) const {
    for (int i = range[0]; i <= range[3]; ++i)
      for (int j = range[1]; j <= range[4]; ++j)
        for (int k = range[2]; k <= range[5]; ++k) f(flat(i, j, k));
  }
};

// The bounding boxes of a cell's triangles (vertices at x) binned on a grid, for a lower bound
// of a point's distance from the nearest triangle: its distance from the nearest box, since a box
// holds its triangle.
class TriangleBoxGrid {
 public:
  TriangleBoxGrid(const std::vector<std::array<int, 3>>& triangles, const std::vector<Vec3>& x,
                  double binSize);
  // The distance from p to the nearest box when one lies within `limit`, else infinity.
  double lowerBound(const Vec3& p, double limit) const;
  // Every box within `limit` of p: (triangle, distance from p to its box) in `out` (cleared), in
  // the triangles' order, each once.
  void within(const Vec3& p, double limit, std::vector<std::pair<int, double>>& out) const;

 private:
  std::vector<std::array<double, 6>> boxes_;
  BoxBins bins_;
};

// One cell during the step: its vertices where they are (as gathered) and where they were, their
// particle indices, and its frame (the centre of the box it sweeps).
struct CellPath {
  std::vector<Vec3> now, before;
  std::vector<uint32_t> index;
  Vec3 origin;
};

// Each triangle of a cell over the step, recomputed every step: the box it sweeps, a hair larger
// than the triangle (a path that misses it cannot meet the triangle, so the cubic is not solved),
// and its slab: its normal at the end of the step, unnormalised, and the interval its moving
// points cover along it, a hair wider (for any fixed direction, a point of the moving triangle
// projects between the least and the largest projection of its vertices at the start and the end
// of the step, so a path whose projection stays outside cannot meet it).
struct TriangleSweeps {
  struct Slab {
    double n[3], low, high;
  };
  std::vector<std::array<double, 6>> boxes;  // lower corner, upper corner
  std::vector<Slab> slabs;
  Vec3 lo, hi;      // the box the cell sweeps
  double hair = 0;  // the largest hair of a triangle's box

  void compute(const std::vector<std::array<int, 3>>& triangles, const CellPath& cell);
  std::vector<std::array<double, 6>> vertexBoxes;  // scratch
};

// A cell's triangles binned on a grid, kept over several steps: each triangle is listed in the
// bins that its box over the step of the binning, widened by `slack`, meets. The binning holds
// while every vertex (at the start and the end of a step) is within `slack` less the largest hair
// of where it was binned, axis by axis: every triangle's box with its hair then lies inside the
// region it is listed for. Which triangles a path tests depends on the binning; which meetings it
// finds does not. Kept per cell: about 20 ints a triangle (bins half an edge wide) and the
// vertices' positions.
struct TriangleBins : BoxBins {
  std::vector<Vec3> binnedAt;  // the vertices at the end of the step of the binning
  double slack = 0;

  // whether the binning still holds for the cell's step, whose triangles' largest hair is `hair`
  bool holds(const CellPath& cell, double hair) const;
  // bins of size binSize over the cell's step, with `room` (or twice the largest hair) for its
  // vertices to move
  void build(const CellPath& cell, const TriangleSweeps& sweeps, double binSize, double room);
};

}  // namespace hemo::cells
