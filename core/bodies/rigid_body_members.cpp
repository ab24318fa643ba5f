// Where a rigid body's members are: their particle indices on this rank, and their state
// gathered from every rank (rigid_body.hpp).
#include "core/base/error.hpp"
#include "core/bodies/rigid_body.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::bodies {

void RigidBody::findIndices(const system::Simulation& sim) {
  const system::Particles& p = sim.particles();
  const std::vector<uint32_t> ids = memberIds();
  index_.resize(ids.size());
  long long here = 0;
  for (size_t k = 0; k < ids.size(); ++k) {
    const uint32_t id = ids[k];
    const bool present =
        id < p.indexOfId.size() && p.indexOfId[id] < p.size() && p.id[p.indexOfId[id]] == id;
    if (sim.domain()) {
      // over several ranks: this rank's own members
      const bool own = present && (p.ghost.empty() || !p.ghost[p.indexOfId[id]]);
      index_[k] = own ? p.indexOfId[id] : kAbsent;
      here += own ? 1 : 0;
      continue;
    }
    if (!present) fail("rigid body '", setup_.name, "': its particle ", id, " is not there");
    index_[k] = p.indexOfId[id];
  }
  if (sim.domain()) {
    parallel::sum(&here, 1);
    if (here != static_cast<long long>(ids.size()))
      fail("rigid body '", setup_.name, "': ", here, " of its ", ids.size(),
           " particles are there over the ranks");
  }
}

RigidBody::Members RigidBody::members(const system::Simulation& sim) const {
  const system::Particles& p = sim.particles();
  const system::Box& box = sim.box();
  const size_t n = index_.size();
  Members m;
  m.x.assign(3 * n, 0);
  m.v.assign(3 * n, 0);
  m.mass.assign(n, 0);
  m.species.assign(n, 0);
  // this rank's members as (k, x, v, mass, species); over several ranks, every rank's
  std::vector<double> mine;
  for (size_t k = 0; k < n; ++k) {
    const size_t i = index_[k];
    if (i == kAbsent) continue;
    mine.push_back(double(k));
    for (int a = 0; a < 3; ++a)
      mine.push_back(p.pos[3 * i + a] + p.image[3 * i + a] * box.length(a));
    for (int a = 0; a < 3; ++a) mine.push_back(p.vel[3 * i + a]);
    mine.push_back(sim.species(p.species[i]).mass);
    mine.push_back(double(p.species[i]));
  }
  const std::vector<double> rows = sim.domain() ? parallel::gatherAll(mine) : mine;
  for (size_t q = 0; q + 9 <= rows.size(); q += 9) {
    const size_t k = size_t(rows[q]);
    for (int a = 0; a < 3; ++a) {
      m.x[3 * k + a] = rows[q + 1 + a];
      m.v[3 * k + a] = rows[q + 4 + a];
    }
    m.mass[k] = rows[q + 7];
    m.species[k] = int(rows[q + 8]);
  }
  return m;
}

}  // namespace hemo::bodies
