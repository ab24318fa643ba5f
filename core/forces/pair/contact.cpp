#include "core/forces/pair/contact.hpp"

#include <cmath>

#include "core/base/error.hpp"
#include "core/forces/pair/pair_loop.hpp"
#include "core/system/body_topology.hpp"

namespace hemo::forces {

ContactCoefficients ContactCoefficients::make(double epsilon, double sigma, bool sameCell,
                                              bool sameCellBeyondEdges) {
  if (sameCell && sameCellBeyondEdges)
    fail(
        "contact: same_cell = true already takes every pair of one cell; same_cell_beyond_edges "
        "leaves out those that share an edge: give one of them");
  if (!(epsilon > 0) || !std::isfinite(epsilon))
    fail("contact: epsilon must be > 0, got ", epsilon);
  if (!(sigma > 0) || !std::isfinite(sigma)) fail("contact: sigma must be > 0, got ", sigma);
  ContactCoefficients c;
  c.active = true;
  c.epsilon = epsilon;
  c.sigma = sigma;
  c.sigma2 = sigma * sigma;
  c.rc = std::pow(2.0, 1.0 / 6.0) * sigma;  // the minimum of the full Lennard-Jones potential
  c.rc2 = c.rc * c.rc;
  c.sameCell = sameCell;
  c.sameCellBeyondEdges = sameCellBeyondEdges;
  return c;
}

ContactCoefficients ContactCoefficients::fromParams(Params& p) {
  if (p.context().empty()) p.setContext("contact");
  const double epsilon = p.number("epsilon"), sigma = p.number("sigma");
  const bool sameCell = p.boolean("same_cell", false);
  const bool beyondEdges = p.boolean("same_cell_beyond_edges", false);
  p.checkAllUsed();
  return make(epsilon, sigma, sameCell, beyondEdges);
}

double ContactCoefficients::energy(double r) const {
  double u = 0;
  forceAt(1 / r, u);
  return u;
}

double ContactCoefficients::force(double r) const {
  double u = 0;
  return forceAt(1 / r, u);
}

namespace {

struct ContactKernel {
  const uint8_t* species;
  const int32_t* body;
  const ContactCoefficients* table;
  int ns;
  const uint8_t* hasPartner;  // by species: any active pair
  const uint32_t* id;
  const system::BodyTopology* bodies;  // nullptr: no cells' edges known

  struct Row {
    const ContactCoefficients* coefficients;
    int32_t body;
    uint32_t id;
    bool active;
  };
  Row row(uint32_t i) const {
    return {table + species[i] * ns, body[i], id[i], hasPartner[species[i]] != 0};
  }
  // a species with no contact partner (the fluids, among cells) has no pairs to visit
  bool skip(const Row& row) const { return !row.active; }
  // a pair within one cell is out of range (a cutoff of 0) unless same_cell, or
  // same_cell_beyond_edges and the two share no edge
  double cutoff2(const Row& row, uint32_t j) const {
    const ContactCoefficients& c = row.coefficients[species[j]];
    if (row.body < 0 || row.body != body[j] || c.sameCell) return c.rc2;
    if (!c.sameCellBeyondEdges || !bodies || size_t(row.body) >= bodies->firstId.size()) return 0.0;
    return bodies->shareEdge(row.body, row.id, id[j]) ? 0.0 : c.rc2;
  }
  double force(const Row& row, uint32_t j, double, double inverseR, double, double, double,
               double& energy) const {
    return row.coefficients[species[j]].forceAt(inverseR, energy);
  }
};

}  // namespace

void ContactForce::compute(ForceContext& ctx) {
  if (!ctx.neighbors.built() || cutoff() == 0) return;
  const int ns = table_.species();
  hasPartner_.assign(ns, 0);
  for (int a = 0; a < ns; ++a)
    for (int b = 0; b < ns; ++b)
      if (table_.data()[a * ns + b].active) hasPartner_[a] = 1;
  ContactKernel k{ctx.particles.species.data(), ctx.particles.body.data(), table_.data(), ns,
                  hasPartner_.data(),           ctx.particles.id.data(),   ctx.bodies};
  shortList_.update(ctx, k, table_.version());
  forEachPairInSlabs(ctx, k, shortList_.slabs(), shortList_.maxRow(), slabEnergy_, slabVirial_,
                     slabSeconds_);
}

}  // namespace hemo::forces
