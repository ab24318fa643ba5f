#pragma once
// Fluid kept on its side of the membranes (section 2.2 of the chapter): bounce-back of fluid
// particles on the moving triangles of a cell population, and the split of a filled box into the
// fluid inside the cells and the fluid outside.
//
// During a step a particle moves on a straight line, x(t) = x0 + t (x1 - x0), and so does each
// vertex; a particle meets a triangle when the tetrahedron of the particle and the triangle's
// three vertices loses its volume - a cubic in t - at a point inside the triangle. The earliest
// such meeting reverses the particle's velocity relative to the triangle's local velocity U
// (interpolated from its vertices with the meeting point's weights w) - no slip - in an elastic
// collision with the triangle's point, whose mass is 1 / sum(w^2 / m_vertex): the momentum J the
// particle gives up goes to the vertices as w J, and total momentum and kinetic energy are
// conserved (v' = 2U - v for a membrane much heavier than a particle; with vertices as light as
// the particles, that rule would pump energy into the membrane). The particle is put on the
// triangle where it is at the end of the step, a hair off the surface on the side it came from.
//
// Candidates: the particles of the bounced species within 1.5 skin of a cell's triangles (of
// their bounding boxes) are listed at every neighbour-list rebuild, from where the list saw them,
// each with that distance. A step's path of a particle or a vertex stays within its reach of
// there (the largest of the step, checked every step: half the skin plus the step's
// displacement), so a particle further than twice the reach from the triangles meets none, and
// the list holds every particle that can meet the cell while no path reaches further than 0.75
// skin (a step that reaches further lists the candidates again with the room it needs). The
// triangles are binned on a grid (kept over the steps while the vertices stay near where they
// were binned), and a candidate tests only the triangles of the bins its path touches whose box
// over the step its path's box meets and whose slab along the normal its path enters (the cubic
// is solved for those alone).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/cells/surface_side.hpp"
#include "core/cells/swept_triangles.hpp"
#include "core/mesh/triangle_mesh.hpp"
#include "core/system/boundary.hpp"

namespace hemo::cells {

class MembranePopulation;

class MembraneBounce : public system::Boundary {
 public:
  MembraneBounce(std::shared_ptr<const MembranePopulation> population, std::vector<int> species);
  std::string name() const override;
  void afterDrift(system::Simulation& sim, Drift& drift) override;
  void afterRebuild(system::Simulation& sim) override;
  bool excludes(int, const double*) const override { return false; }
  // over several ranks: bounces off the ghosts of cells owned elsewhere
  bool usesGhostsAfterDrift() const override { return true; }

  long long bounces() const { return bounces_; }
  // Bounces whose first place for the particle lay on the other side of a sharp crease of the
  // membrane, moved into the triangle it met (MembraneBounce::bounce).
  long long movedOffCreases() const { return movedOffCreases_; }
  void beginStep() override {
    bouncesBeforeStep_ = bounces_;
    movedBeforeStep_ = movedOffCreases_;
  }
  void undoStep(system::Simulation&, bool) override {
    bounces_ = bouncesBeforeStep_;
    movedOffCreases_ = movedBeforeStep_;
  }
  const std::vector<int>& species() const { return species_; }
  const MembranePopulation& population() const { return *population_; }

 private:
  // The collision of particle `particle` with triangle `tri` of a cell whose vertices are now at
  // xn (particle indices vertexIndex, frame origin) at the meeting `hit`.
  void bounce(system::Simulation& sim, Drift& drift, uint32_t particle, const std::array<int, 3>& tri,
              const std::vector<Vec3>& xn, const std::vector<uint32_t>& vertexIndex, const Vec3& origin,
              const SweptHit& hit);
  std::shared_ptr<const MembranePopulation> population_;
  std::vector<int> species_;
  // Lists, per cell, the particles of the bounced species that the neighbour list saw within
  // `margin` of the cell's triangles as it saw them, each with a lower bound of
  // that distance (every such particle, at distance 0, when the list has no view of them), and
  // with the list's view, each candidate's triangles within the margin, with the same bound
  // for each.
  void listCandidates(system::Simulation& sim, double margin);
  // The furthest any particle's path of this step (its start or its end) is from where the
  // neighbour list saw it.
  double pathReach(const system::Simulation& sim, const Drift& drift) const;
  // the margin of the candidates is (1 + 2 allowance) skin: room for paths reaching half the skin
  // plus allowance times the skin in one step
  static constexpr double kStepAllowance = 0.25;
  std::vector<std::vector<uint32_t>> candidates_;  // per cell, particle indices
  // per cell: a lower bound of each candidate's distance from the cell's triangles
  // where the list saw them
  std::vector<std::vector<double>> candidateDistance_;
  // per cell, with the list's view: candidate k's triangles are pairTriangle_[c][m] for m from
  // pairStart_[c][k] to pairStart_[c][k + 1], each with a lower bound of its distance (a float
  // rounded down); empty without the view (a path then looks its triangles up in the bins)
  std::vector<std::vector<uint32_t>> pairStart_;
  std::vector<std::vector<int>> pairTriangle_;
  std::vector<std::vector<float>> pairDistance_;
  double listedMargin_ = 0;
  bool listedFromReference_ = false;
  // the triangles' bins of a step (used by paths without the candidates' own triangles: when the
  // list has no view of the particles) are half an edge wide (a path's bin holds a few
  // triangles), and kept while no vertex moves further than 0.06 edge from where it was binned
  // (tens of steps)
  static constexpr double kBinEdges = 0.5, kSlackEdges = 0.06;
  double meanEdge_;                 // of the mesh
  std::vector<TriangleBins> bins_;  // per cell
  long long bounces_ = 0;
  long long bouncesBeforeStep_ = 0;
  VertexFans fans_;         // of the mesh: the triangles around a place, to check its side
  std::vector<int> patch_;  // (bounce's scratch: the triangles around the one met)
  long long movedOffCreases_ = 0;
  long long movedBeforeStep_ = 0;
};

// Bounce-back of the listed fluid species on the population's membranes, added to the simulation
// (one per population; the species list must not be empty).
std::shared_ptr<MembraneBounce> addBounceBack(system::Simulation& sim,
                                              std::shared_ptr<const MembranePopulation> population,
                                              std::vector<int> species);
// The particles of species `from` inside any cell of the population become species `to`;
// returns how many did. Cells must be closed meshes smaller than half the box.
size_t splitInside(system::Simulation& sim, const MembranePopulation& population, int from, int to);
// The fluid on the wrong side of the membranes: particles of `outer` inside any cell of the
// population and particles of `inner` inside none (bounce-back keeps this at 0).
size_t wrongSide(const system::Simulation& sim, const MembranePopulation& population, int outer,
                 int inner);
// The same particles one by one, in the order of their ids: each with its species and the
// cell it is inside (-1: none). Over several MPI ranks every rank gets the whole list.
struct WrongSideParticle {
  uint32_t id;
  int species;
  int cell;
};
std::vector<WrongSideParticle> wrongSideParticles(const system::Simulation& sim,
                                                  const MembranePopulation& population, int outer,
                                                  int inner);
// The vertices of any cell of the population inside another of its cells: 0 while no two
// membranes cross.
size_t verticesInsideOtherCells(const system::Simulation& sim,
                                const MembranePopulation& population);
// Whether point x (any periodic image) lies inside cell `cell`.
bool insideCell(const system::Simulation& sim, const MembranePopulation& population, int cell,
                const double* x);

}  // namespace hemo::cells
