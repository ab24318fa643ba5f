// Where the receptors are: from their particles, or over several MPI ranks from the rank of
// each one's cell (bond_kinetics.hpp).
#include <cmath>

#include "core/adhesion/bond_kinetics.hpp"
#include "core/base/error.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::adhesion {

void BondKinetics::receptorPositions(const system::Simulation& sim) {
  receptorX_ = gatherReceptors(sim);
}

std::vector<double> BondKinetics::gatherReceptors(const system::Simulation& sim) const {
  const system::Particles& p = sim.particles();
  const size_t n = receptorCount();
  std::vector<double> out(3 * n);
  auto wrapped = [&](size_t i, int a) {
    double x = p.pos[3 * i + a];
    if (periodic_[a]) {
      x -= boxLength_[a] * std::floor(x / boxLength_[a]);
      if (x >= boxLength_[a]) x -= boxLength_[a];
    }
    return x;
  };
  if (!sim.domain()) {
    for (size_t r = 0; r < n; ++r) {
      const size_t i = receptorIndex(p, static_cast<uint32_t>(r));
      for (int a = 0; a < 3; ++a) out[3 * r + a] = wrapped(i, a);
    }
    return out;
  }
  // over several ranks: each rank's own receptors as (receptor, x, y, z), from every rank, so
  // that every rank runs the same kinetics on the same positions
  std::vector<double> mine;
  for (size_t r = 0; r < n; ++r) {
    const uint32_t id = receptorId(static_cast<uint32_t>(r));
    if (id >= p.indexOfId.size() || p.indexOfId[id] == UINT32_MAX) continue;
    const size_t i = p.indexOfId[id];
    if (!p.ghost.empty() && p.ghost[i]) continue;
    mine.insert(mine.end(), {double(r), wrapped(i, 0), wrapped(i, 1), wrapped(i, 2)});
  }
  const std::vector<double> all = parallel::gatherAll(mine);
  if (all.size() != 4 * n)
    fail("adhesion '", setup_.name, "': ", all.size() / 4, " of its ", n,
         " receptors found over the ranks");
  for (size_t q = 0; q < all.size(); q += 4)
    for (int a = 0; a < 3; ++a) out[3 * size_t(all[q]) + a] = all[q + 1 + a];
  return out;
}

std::vector<std::array<double, 3>> BondKinetics::bondVectors(const system::Simulation& sim) const {
  std::vector<std::array<double, 3>> out;
  if (!sim.domain()) {
    for (const Bond& b : bonds_) out.push_back(bondVector(sim, b));
    return out;
  }
  const std::vector<double> x = gatherReceptors(sim);
  for (const Bond& b : bonds_) {
    std::array<double, 3> d;
    for (int a = 0; a < 3; ++a)
      d[a] = sim.box().minimumImage(
          a, setup_.ligands[3 * size_t(b.ligand) + a] - x[3 * size_t(b.receptor) + a]);
    out.push_back(d);
  }
  return out;
}

}  // namespace hemo::adhesion
