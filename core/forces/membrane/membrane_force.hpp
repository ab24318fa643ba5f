#pragma once
// The common loop of the membrane forces: for each cell of a population, gather its vertices
// (unwrapped), evaluate the term on the cell, and add the forces back to the particles.
#include <memory>
#include <vector>

#include "core/cells/membrane_population.hpp"
#include "core/forces/force.hpp"

namespace hemo::forces {

using cells::Vec3;

// The geometry of one cell that several terms read, computed once per cell and evaluation:
// every edge's vector d = x_a - x_b with its length and inverse length (springs, viscosity,
// bending), every triangle's unnormalised outward normal n = (x1 - x0) x (x2 - x0) with |n|^2 and
// 1 / |n| (bending, area; area = |n| / 2).
struct CellGeometry {
  std::vector<Vec3> edge, normal;
  std::vector<double> length, inverseLength, normalLength2, inverseNormalLength;
  void compute(const mesh::TriangleMesh& mesh, const Vec3* x);
};

class MembraneForce : public Force {
 public:
  explicit MembraneForce(std::shared_ptr<const cells::MembranePopulation> population);
  void compute(ForceContext& ctx) override;

  // One cell: adds its forces into f (sized to the cell, zeroed by the caller) and returns the
  // potential energy. v is empty unless needsVelocities(). x and v point at the cell's Nv
  // vertices, g holds their geometry.
  virtual double cellForces(const CellGeometry& g, const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey,
                            double dt, Vec3* f) const = 0;
  // The same, computing the geometry (for tests).
  double cellForces(const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey, double dt, Vec3* f) const;
  double cellForces(const std::vector<Vec3>& x, const std::vector<Vec3>& v, int cell,
                    uint64_t noiseKey, double dt, std::vector<Vec3>& f) const {
    return cellForces(x.data(), v.empty() ? nullptr : v.data(), cell, noiseKey, dt, f.data());
  }
  virtual bool needsVelocities() const { return false; }
  const cells::MembranePopulation& population() const { return *population_; }

 protected:
  std::shared_ptr<const cells::MembranePopulation> population_;

 private:
  std::vector<double> cellEnergy_, cellVirial_;
};

// Several terms of one population evaluated together: one gather, one pass over the cells, one
// force buffer per cell and one scatter for all of them (the terms stay separate classes).
class MembraneTerms : public Force {
 public:
  explicit MembraneTerms(std::shared_ptr<const cells::MembranePopulation> population);
  void add(std::unique_ptr<MembraneForce> term);
  std::string name() const override { return "membrane_terms"; }
  void compute(ForceContext& ctx) override;
  size_t size() const { return terms_.size(); }

 private:
  std::shared_ptr<const cells::MembranePopulation> population_;
  std::vector<std::unique_ptr<MembraneForce>> terms_;
  std::vector<double> cellEnergy_, cellVirial_;
};

}  // namespace hemo::forces
