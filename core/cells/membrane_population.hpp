#pragma once
// A population of cells that share one mesh topology: each cell's vertices are particles of
// the simulation (found by id, as the particle order changes), and the population keeps the
// reference ("stress-free") geometry every membrane force reads: edge lengths, triangle areas,
// total area and volume, dihedral angles.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/mesh/triangle_mesh.hpp"

namespace hemo::system {
class Box;
class Particles;
}  // namespace hemo::system

namespace hemo::cells {

using mesh::Vec3;

class MembranePopulation {
 public:
  // `reference` is the cell at rest in model units; its geometry becomes the stress-free state.
  MembranePopulation(std::string name, mesh::TriangleMesh reference, int species);

  const std::string& name() const { return name_; }
  int species() const { return species_; }
  const mesh::TriangleMesh& mesh() const { return mesh_; }
  int verticesPerCell() const { return mesh_.vertexCount(); }
  int cellCount() const { return static_cast<int>(firstId_.size()); }

  // A new cell whose vertex k has particle id firstId + k.
  void addCell(uint32_t firstId) { firstId_.push_back(firstId); }
  // The particle ids of every cell's first vertex, as a checkpoint gives them.
  void setFirstIds(std::vector<uint32_t> ids) { firstId_ = std::move(ids); }
  uint32_t firstId(int cell) const { return firstId_.at(cell); }

  // reference geometry
  const std::vector<double>& edgeLength0() const { return edgeLength0_; }
  const std::vector<double>& triangleArea0() const { return triangleArea0_; }
  const std::vector<double>& dihedral0() const { return dihedral0_; }
  double area0() const { return area0_; }
  double volume0() const { return volume0_; }
  // Sets the targets of the global area and volume (default: the reference mesh's own).
  void setTargets(double area, double volume);

  // Positions of a cell's vertices, unwrapped around vertex 0 (cells smaller than half the box),
  // and its velocities; indices receives each vertex's particle index.
  void gather(int cell, const system::Box& box, const system::Particles& p, std::vector<Vec3>& x,
              std::vector<Vec3>* v, std::vector<uint32_t>& indices) const;

  // Over several MPI ranks (domain.hpp) a cell is kept whole on the rank that owns its centre:
  // whether this rank owns it (always true on one rank).
  bool ownsCell(int cell, const system::Particles& p) const;
  // The positions of the chosen cells (all when `cells` is empty), unwrapped around each one's
  // vertex 0 as gather does, wherever their vertices are: over several ranks, from every rank's
  // own vertices (a cell just added may still lie on several) when `decomposed`. Collective
  // over the ranks then.
  std::vector<std::vector<Vec3>> gatherWhole(const system::Box& box, const system::Particles& p,
                                             bool decomposed,
                                             const std::vector<int>& cells = {}) const;
  // Every cell gathered at once (cell c's vertices at [c Nv, (c + 1) Nv)), kept until the next
  // force evaluation so the membrane terms share one gather. Over several ranks only the cells
  // this rank owns (`owned`, by cell; empty on one rank, where it owns all).
  struct Gathered {
    std::vector<Vec3> x, v;
    std::vector<uint32_t> index;
    std::vector<uint8_t> owned;
  };
  const Gathered& gatherAll(uint64_t evaluation, const system::Box& box, const system::Particles& p,
                            int threads) const;

 private:
  std::string name_;
  mesh::TriangleMesh mesh_;
  int species_;
  std::vector<uint32_t> firstId_;
  std::vector<double> edgeLength0_, triangleArea0_, dihedral0_;
  double area0_ = 0, volume0_ = 0;
  mutable Gathered gathered_;
  mutable uint64_t gatheredAt_ = 0;
};

// The dihedral angle of eq. (5) on edge (a, b) between triangles (a, b, c) and (b, a, d): zero
// when flat, positive when the surface bends away from its outward normals (convex). With
// gradient != nullptr it receives d theta / d(c, a, b, d).
double dihedralAngle(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d, Vec3* gradient);
// The same from the two triangles' unnormalised normals, nLeft = (b - a) x (c - a) and
// nRight = (a - b) x (d - b), when they are at hand.
void dihedralCosSinFromNormals(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d,
                               const Vec3& nLeft, const Vec3& nRight, double& cosTheta,
                               double& sinTheta, Vec3* gradient);
// The same with the quantities a membrane term already has: 1/|nLeft|, 1/|nRight|, and the
// edge vector a - b with its length and inverse length.
void dihedralCosSinFromGeometry(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d,
                                const Vec3& nLeft, const Vec3& nRight, double inverseLeft,
                                double inverseRight, const Vec3& edge, double edgeLength,
                                double inverseEdgeLength, double& cosTheta, double& sinTheta,
                                Vec3* gradient);
// The same angle as its cosine and sine (no inverse trigonometry), with the same gradient.
void dihedralCosSin(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d, double& cosTheta,
                    double& sinTheta, Vec3* gradient);

}  // namespace hemo::cells
