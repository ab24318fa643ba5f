#include "core/forces/membrane/membrane_force.hpp"

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/system/box.hpp"
#include "core/system/particles.hpp"

namespace hemo::forces {

MembraneForce::MembraneForce(std::shared_ptr<const cells::MembranePopulation> population)
    : population_(std::move(population)) {
  if (!population_) fail("membrane force: no population");
}

void MembraneForce::compute(ForceContext& ctx) {
  const int cells = population_->cellCount();
  cellEnergy_.assign(cells, 0);
  cellVirial_.assign(cells, 0);
  // a stream of its own for this force's noise (the pair noise of the fluid uses the plain key)
  const uint64_t key = mix64(ctx.noiseKey ^ 0x6d656d6272616e65ULL);
  auto& p = ctx.particles;
#pragma omp parallel num_threads(ctx.threads)
  {
    std::vector<Vec3> x, v, f;
    std::vector<uint32_t> index;
    // cells own disjoint vertices: no two threads write the same particle
#pragma omp for schedule(dynamic, 1)
    for (int c = 0; c < cells; ++c) {
      population_->gather(c, ctx.box, p, x, needsVelocities() ? &v : nullptr, index);
      f.assign(x.size(), Vec3::Zero());
      cellEnergy_[c] = cellForces(x, v, c, key, ctx.dt, f);
      double virial = 0;
      for (size_t k = 0; k < x.size(); ++k) {
        virial += (x[k] - x[0]).dot(f[k]);
        for (int a = 0; a < 3; ++a) p.force[3 * size_t(index[k]) + a] += f[k][a];
      }
      cellVirial_[c] = virial;
    }
  }
  for (int c = 0; c < cells; ++c) {
    ctx.energy += cellEnergy_[c];
    ctx.virial += cellVirial_[c];
  }
}

}  // namespace hemo::forces
