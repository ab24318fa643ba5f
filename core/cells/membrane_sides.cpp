// The sides of the membranes (section 2.2 of the chapter): the split of a filled box into the
// fluid inside the cells and the fluid outside, the count of fluid on the wrong side, and the
// vertices of a cell inside another (declared in membrane_bounce.hpp). Over several MPI ranks
// the cells' shapes come from every rank (MembranePopulation::gatherWhole), each rank tests its
// own particles and the counts are summed: every rank calls these together.
#include <algorithm>
#include <vector>

#include "core/base/error.hpp"
#include "core/cells/membrane_bounce.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/mesh/inside.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::cells {

bool insideCell(const system::Simulation& sim, const MembranePopulation& population, int cell,
                const double* x) {
  const std::vector<Vec3> v =
      population.gatherWhole(sim.box(), sim.particles(), sim.domain() != nullptr, {cell})[0];
  const mesh::InsideTest test(v, population.mesh().triangles());
  const Vec3 centre = 0.5 * (test.lower() + test.upper());
  Vec3 q;
  for (int a = 0; a < 3; ++a) q[a] = centre[a] + sim.box().minimumImage(a, x[a] - centre[a]);
  return test.inside(q);
}

size_t splitInside(system::Simulation& sim, const MembranePopulation& population, int from,
                   int to) {
  if (from < 0 || from >= sim.speciesCount() || to < 0 || to >= sim.speciesCount())
    fail("split_inside: no such species");
  if (from == to) fail("split_inside: 'from' and 'to' are the same species");
  if (sim.species(to).frozen || sim.species(from).frozen)
    fail("split_inside: wall species cannot be split");
  if (from == population.species() || to == population.species())
    fail("split_inside: the membrane's own species cannot be split");
  auto& p = sim.particles();
  const std::vector<std::vector<Vec3>> shapes =
      population.gatherWhole(sim.box(), p, sim.domain() != nullptr);
  long long moved = 0;
  for (int c = 0; c < population.cellCount(); ++c) {
    const std::vector<Vec3>& v = shapes[c];
    const mesh::InsideTest test(v, population.mesh().triangles());
    const Vec3 origin = 0.5 * (test.lower() + test.upper());
    std::vector<char> inside(p.size(), 0);
#pragma omp parallel for schedule(dynamic, 256) num_threads(sim.threads())
    for (size_t i = 0; i < p.size(); ++i) {
      // (a ghost is its owner's to split: the next list build sends it again)
      if (p.species[i] != from || (!p.ghost.empty() && p.ghost[i])) continue;
      Vec3 q;
      for (int a = 0; a < 3; ++a)
        q[a] = origin[a] + sim.box().minimumImage(a, p.pos[3 * i + a] - origin[a]);
      inside[i] = test.inside(q);
    }
    for (size_t i = 0; i < p.size(); ++i)
      if (inside[i]) {
        p.species[i] = static_cast<uint8_t>(to);
        ++moved;
      }
  }
  sim.invalidate();
  if (sim.domain()) parallel::sum(&moved, 1);
  return static_cast<size_t>(moved);
}

std::vector<WrongSideParticle> wrongSideParticles(const system::Simulation& sim,
                                                  const MembranePopulation& population, int outer,
                                                  int inner) {
  if (outer < 0 || outer >= sim.speciesCount() || inner < 0 || inner >= sim.speciesCount())
    fail("wrong_side: no such species");
  if (outer == inner) fail("wrong_side: 'outer' and 'inner' are the same species");
  const auto& p = sim.particles();
  // the cell each particle is inside (-1: none; the first found, if cells crossed)
  std::vector<int> inside(p.size(), -1);
  const std::vector<std::vector<Vec3>> shapes =
      population.gatherWhole(sim.box(), p, sim.domain() != nullptr);
  for (int c = 0; c < population.cellCount(); ++c) {
    const std::vector<Vec3>& v = shapes[c];
    const mesh::InsideTest test(v, population.mesh().triangles());
    const Vec3 origin = 0.5 * (test.lower() + test.upper());
#pragma omp parallel for schedule(dynamic, 256) num_threads(sim.threads())
    for (size_t i = 0; i < p.size(); ++i) {
      if ((p.species[i] != outer && p.species[i] != inner) || inside[i] >= 0) continue;
      Vec3 q;
      for (int a = 0; a < 3; ++a)
        q[a] = origin[a] + sim.box().minimumImage(a, p.pos[3 * i + a] - origin[a]);
      if (test.inside(q)) inside[i] = c;
    }
  }
  std::vector<WrongSideParticle> wrong;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.ghost.empty() && p.ghost[i]) continue;
    if ((p.species[i] == outer && inside[i] >= 0) || (p.species[i] == inner && inside[i] < 0))
      wrong.push_back({p.id[i], p.species[i], inside[i]});
  }
  if (sim.domain()) wrong = parallel::gatherAll(wrong);  // every rank gets the whole list
  std::sort(wrong.begin(), wrong.end(),
            [](const WrongSideParticle& a, const WrongSideParticle& b) { return a.id < b.id; });
  return wrong;
}

size_t wrongSide(const system::Simulation& sim, const MembranePopulation& population, int outer,
                 int inner) {
  return wrongSideParticles(sim, population, outer, inner).size();
}

size_t verticesInsideOtherCells(const system::Simulation& sim,
                                const MembranePopulation& population) {
  const auto& box = sim.box();
  const std::vector<std::vector<Vec3>> shapes =
      population.gatherWhole(box, sim.particles(), sim.domain() != nullptr);
  auto image = [&box](const Vec3& d) {
    return Vec3(box.minimumImage(0, d[0]), box.minimumImage(1, d[1]), box.minimumImage(2, d[2]));
  };
  return mesh::verticesInsideOthers(shapes, population.mesh().triangles(), image, sim.threads());
}

}  // namespace hemo::cells
