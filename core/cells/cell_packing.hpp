#pragma once
// Dense suspensions of cells at a chosen hematocrit (section 2.5 of the seed, blood in tubes):
// N cells of one mesh placed at random positions and orientations inside a wall shape, started
// small and grown to their full size. At each growth stage the cells are deformable membranes
// at that stage's size (the springs, bending and area/volume terms of the cell model on the
// scaled reference, so every stage is stress-free at rest) relaxed by overdamped steps with a
// soft repulsion between the vertices of different cells and between vertices and the wall.
// Dense packings (Ht 0.45 in a 10 um tube) need the deformation: rigid discs jam below it.
// Nothing is dropped: the result says how many cells were placed and the hematocrit reached.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/cells/rbc_model.hpp"
#include "core/mesh/triangle_mesh.hpp"
#include "core/walls/shape.hpp"

namespace hemo::cells {

using mesh::Vec3;

struct PackingSetup {
  mesh::TriangleMesh mesh;  // the cell at rest (model units)
  // the cell model (model units) whose springs, bending and area/volume terms hold the shapes
  // during growth; its area0/volume0 targets, if set, are the full-size cell's
  RbcParameters parameters{};
  walls::ShapePtr shape;               // the fluid region (distance < 0); null: no wall
  std::array<double, 3> box{0, 0, 0};  // box lengths, lower corner at the origin
  std::array<bool, 3> periodic{true, true, true};
  double hematocrit = 0;  // target cell volume / fluid volume (or count > 0)
  int count = 0;          // number of cells (instead of a hematocrit)
  // smallest distance between vertices of different cells (the repulsion keeps at least 0.8 of
  // the mesh's mean edge length, so that membranes cannot pass between vertices)
  double gap = 0.5;
  double wallGap = 0.5;         // smallest distance from a vertex to the wall surface
  double startScale = 0.5;      // linear size of the cells when placed (fraction of full size)
  double scaleStep = 0.025;     // growth per stage
  int stageIterations = 1500;   // most relaxation steps per stage
  int finalIterations = 20000;  // most relaxation steps at full size
  uint64_t seed = 1;
  int threads = 1;
  // called after each stage: the size, the relaxation steps so far, the worst gap violation
  std::function<void(double scale, long iterations, double worst)> progress;
};

struct PackingResult {
  std::vector<Vec3> positions;  // every cell's vertices, cell after cell, wrapped into the box
  std::vector<Vec3> centers;    // each cell's centroid (wrapped)
  int requested = 0, placed = 0;
  double fluidVolume = 0;         // volume of the fluid region in the box
  double cellVolume = 0;          // one cell's reference volume
  double targetHematocrit = 0;    // the hematocrit asked for (count x cell volume / fluid volume
                                  // when a count was given)
  double hematocrit = 0;          // placed x cell volume / fluid volume
  double measuredHematocrit = 0;  // the packed shapes' own volumes / fluid volume
  double scale = 0;               // the size reached (1: full size)
  double minGap = 0, minWallDistance = 0;  // measured on the result
  int verticesInsideOthers = 0;            // vertices inside another cell (membranes crossed): 0
  long iterations = 0;
  bool complete = false;  // every cell placed, full size, gaps kept (within 2%), none crossed
  std::string message;    // what stopped it, when not complete
};

// Checks the setup (a closed mesh, a box, a target, gaps >= 0) and packs. The result is a pure
// function of the setup and seed: the same on any thread count.
PackingResult packCells(const PackingSetup& setup);

// The volume of the region with shape distance < 0 inside the box, by a grid of cell-centred
// points (about `points` of them).
double fluidVolume(const walls::Shape& shape, const std::array<double, 3>& box,
                   double points = 2e7);

}  // namespace hemo::cells
