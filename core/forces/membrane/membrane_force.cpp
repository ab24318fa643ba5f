#include "core/forces/membrane/membrane_force.hpp"

#include <cmath>
#include <exception>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/system/box.hpp"
#include "core/system/particles.hpp"

namespace hemo::forces {

MembraneForce::MembraneForce(std::shared_ptr<const cells::MembranePopulation> population)
    : population_(std::move(population)) {
  if (!population_) fail("membrane force: no population");
}

void CellGeometry::compute(const mesh::TriangleMesh& mesh, const Vec3* x) {
  const auto& edges = mesh.edges();
  const auto& tris = mesh.triangles();
  edge.resize(edges.size());
  length.resize(edges.size());
  inverseLength.resize(edges.size());
  for (size_t k = 0; k < edges.size(); ++k) {
    edge[k] = x[edges[k].a] - x[edges[k].b];
    length[k] = edge[k].norm();
    inverseLength[k] = 1 / length[k];
  }
  normal.resize(tris.size());
  normalLength2.resize(tris.size());
  inverseNormalLength.resize(tris.size());
  for (size_t t = 0; t < tris.size(); ++t) {
    const Vec3& a = x[tris[t][0]];
    normal[t] = (x[tris[t][1]] - a).cross(x[tris[t][2]] - a);
    normalLength2[t] = normal[t].squaredNorm();
    inverseNormalLength[t] = 1 / std::sqrt(normalLength2[t]);
  }
}

double MembraneForce::cellForces(const Vec3* x, const Vec3* v, int cell, uint64_t noiseKey, double dt,
                                 Vec3* f) const {
  CellGeometry g;
  g.compute(population_->mesh(), x);
  return cellForces(g, x, v, cell, noiseKey, dt, f);
}

namespace {

// The loop both share: gather once, evaluate `terms` on each cell (in parallel: cells own
// disjoint vertices), add the forces back, and sum energy and virial in cell order.
template <typename Terms>
void evaluateCells(const cells::MembranePopulation& population, ForceContext& ctx,
                   std::vector<double>& cellEnergy, std::vector<double>& cellVirial,
                   const Terms& terms) {
  const int cells = population.cellCount();
  cellEnergy.assign(cells, 0);
  cellVirial.assign(cells, 0);
  // a stream of its own for the membrane noise (the pair noise of the fluid uses the plain key)
  const uint64_t key = mix64(ctx.noiseKey ^ 0x6d656d6272616e65ULL);
  auto& p = ctx.particles;
  const auto& g = population.gatherAll(ctx.evaluation, ctx.box, p, ctx.threads);
  const int nv = population.verticesPerCell();
  // an exception must not leave an OpenMP region (it would end the process): the first one is
  // kept, the remaining cells are skipped, and it is thrown again after the region
  std::exception_ptr failure;
  bool failed = false;
#pragma omp parallel num_threads(ctx.threads)
  {
    std::vector<Vec3> f;
    CellGeometry geometry;
#pragma omp for schedule(dynamic, 1)
    for (int c = 0; c < cells; ++c) {
      bool stop;
#pragma omp atomic read
      stop = failed;
      if (stop) continue;
      if (!g.owned.empty() && !g.owned[c]) continue;  // over several ranks: another rank's cell
      try {
        const Vec3* x = g.x.data() + size_t(c) * nv;
        const uint32_t* index = g.index.data() + size_t(c) * nv;
        f.assign(nv, Vec3::Zero());
        geometry.compute(population.mesh(), x);
        cellEnergy[c] = terms(geometry, x, g.v.data() + size_t(c) * nv, c, key, ctx.dt, f.data());
        double virial = 0;
        for (int k = 0; k < nv; ++k) {
          virial += (x[k] - x[0]).dot(f[k]);
          for (int a = 0; a < 3; ++a) p.force[3 * size_t(index[k]) + a] += f[k][a];
        }
        cellVirial[c] = virial;
      } catch (...) {
#pragma omp critical(membrane_failure)
        if (!failure) failure = std::current_exception();
#pragma omp atomic write
        failed = true;
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
  for (int c = 0; c < cells; ++c) {
    ctx.energy += cellEnergy[c];
    ctx.virial += cellVirial[c];
  }
}

}  // namespace

void MembraneForce::compute(ForceContext& ctx) {
  evaluateCells(*population_, ctx, cellEnergy_, cellVirial_,
                [this](const CellGeometry& g, const Vec3* x, const Vec3* v, int c, uint64_t key, double dt,
                       Vec3* f) { return cellForces(g, x, v, c, key, dt, f); });
}

MembraneTerms::MembraneTerms(std::shared_ptr<const cells::MembranePopulation> population)
    : population_(std::move(population)) {
  if (!population_) fail("membrane terms: no population");
}

void MembraneTerms::add(std::unique_ptr<MembraneForce> term) {
  if (&term->population() != population_.get()) fail("membrane terms: a term of another population");
  terms_.push_back(std::move(term));
}

void MembraneTerms::compute(ForceContext& ctx) {
  evaluateCells(*population_, ctx, cellEnergy_, cellVirial_,
                [this](const CellGeometry& g, const Vec3* x, const Vec3* v, int c, uint64_t key, double dt,
                       Vec3* f) {
                  double energy = 0;
                  for (const auto& term : terms_) energy += term->cellForces(g, x, v, c, key, dt, f);
                  return energy;
                });
}

}  // namespace hemo::forces
