#pragma once
// Cells placed in a simulation: the particles of their vertices, the population that holds their
// reference geometry, and the membrane terms chosen by name from the registry - the one function
// that tests, benchmarks and sim:add_cells call.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "core/cells/membrane_population.hpp"
#include "core/cells/rbc_model.hpp"
#include "core/forces/membrane/membrane_registry.hpp"

namespace hemo::system {
class Simulation;
}

namespace hemo::cells {

struct CellSetup {
  std::string name = "cells";
  mesh::TriangleMesh mesh;  // the cell at rest in model units (its reference shape)
  int species = -1;         // the species of the vertices
  std::vector<Vec3> centers;
  // one rotation per cell (about its centroid), or none: every cell as the mesh lies
  std::vector<Eigen::Matrix3d> rotations;
  // every cell's vertices, cell after cell (a packing's deformed shapes), instead of the mesh
  // placed at the centres; empty: the mesh at each centre and rotation
  std::vector<Vec3> positions;
  // the cell model in model units (rbcParameters); area0 = volume0 = 0: the mesh's own targets
  RbcParameters parameters{};
  forces::MembraneTermOptions options;
  std::vector<std::string> terms = {"springs", "bending", "area_volume", "viscosity"};
};

// The rotation by `angle` about (ax, ay, az); a zero axis is an error.
Eigen::Matrix3d rotationAbout(double ax, double ay, double az, double angle);

// Checks everything first, then adds the vertices (at rest), the population and one force for all
// its terms; returns the population.
std::shared_ptr<MembranePopulation> addCells(system::Simulation& sim, const CellSetup& setup);

}  // namespace hemo::cells
