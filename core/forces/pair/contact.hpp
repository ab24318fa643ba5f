#pragma once
// A short-range contact repulsion that keeps cell membranes apart in dense suspensions, between
// the membranes of different cells and between membranes and walls. The chapter's cells meet
// only through DPD, which is soft enough for membranes to pass through each other when cells
// crowd; this adds the purely repulsive Lennard-Jones (Weeks-Chandler-Andersen) form that
// Fedosov and co-workers use between red cells and walls in their blood-flow simulations:
//   U(r) = 4 eps [(sigma / r)^12 - (sigma / r)^6] + eps   for r < rc = 2^(1/6) sigma, 0 beyond,
//   F(r) = -dU/dr = (24 eps / r) [2 (sigma / r)^12 - (sigma / r)^6]   (repulsive, F(rc) = 0).
// Two vertices of the same cell (the same `body`) do not interact unless same_cell = true: the
// membrane's own terms hold a cell together. same_cell_beyond_edges = true lets those that share
// no edge of the mesh repel: a crowded cell's two faces are then kept apart as two cells are
// (without it they can be pressed through each other, and the fluid between them ends up on the
// wrong side).
#include <string>
#include <vector>

#include "core/forces/pair/pair_force.hpp"
#include "core/forces/pair/pair_loop.hpp"

namespace hemo::forces {

struct ContactCoefficients {
  bool active = false;
  double epsilon = 0, sigma = 0, sigma2 = 0, rc = 0, rc2 = 0;
  bool sameCell = false;
  bool sameCellBeyondEdges = false;

  // Keys: epsilon (energy), sigma (length), same_cell = false, same_cell_beyond_edges = false.
  static ContactCoefficients fromParams(Params& params);
  static ContactCoefficients make(double epsilon, double sigma, bool sameCell = false,
                                  bool sameCellBeyondEdges = false);
  // -dU/dr at 1/r = inverseR (r < rc), adding U to energy: the one place of the formula.
  double forceAt(double inverseR, double& energy) const {
    const double s2 = sigma2 * inverseR * inverseR, s6 = s2 * s2 * s2;
    energy += 4 * epsilon * (s6 * s6 - s6) + epsilon;
    return 24 * epsilon * (2 * s6 * s6 - s6) * inverseR;
  }
  // U and the magnitude of -dU/dr at r < rc.
  double energy(double r) const;
  double force(double r) const;
};

class ContactForce : public PairForce {
 public:
  explicit ContactForce(int speciesCount = 0) { resize(speciesCount); }
  std::string name() const override { return "contact"; }
  double cutoff() const override { return table_.cutoff(); }
  void compute(ForceContext& ctx) override;

  void resize(int speciesCount) override { table_.resize(speciesCount); }
  void setPair(int a, int b, Params& params) override {
    set(a, b, ContactCoefficients::fromParams(params));
  }
  bool active(int a, int b) const override { return get(a, b).active; }
  double pairCutoff(int a, int b) const override { return get(a, b).active ? get(a, b).rc : 0; }
  void copyPair(int fromA, int fromB, int toA, int toB, double) override {
    if (get(fromA, fromB).active) set(toA, toB, get(fromA, fromB));
  }

  void set(int a, int b, const ContactCoefficients& c) { table_.set(a, b, c, "contact"); }
  const ContactCoefficients& get(int a, int b) const { return table_.get(a, b); }

 private:
  PairTable<ContactCoefficients> table_;
  std::vector<uint8_t> hasPartner_;  // by species, at the last compute
  // the listed pairs of membranes (and walls) within reach: a few of the list's
  ShortPairList shortList_;
};

}  // namespace hemo::forces
