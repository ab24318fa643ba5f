// The bond kinetics' own state in a checkpoint: the bonds, the counters and the rates.
#include <cmath>
#include <cstring>

#include "core/adhesion/bond_kinetics.hpp"
#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/system/simulation.hpp"

namespace hemo::adhesion {

system::Component::SavedState BondKinetics::checkpointState() const {
  const BondParameters& p = setup_.parameters;
  SavedState s;
  s.integers = {kStateVersion, formed_, ruptured_, static_cast<int64_t>(p.offLaw),
                static_cast<int64_t>(bonds_.size())};
  for (const Bond& b : bonds_) {
    s.integers.push_back(b.receptor);
    s.integers.push_back(b.ligand);
  }
  s.reals = {p.kOn,  p.kOff, p.sigmaOn, p.sigmaOff, p.l0,    p.ks,   p.dOn,
             p.dOff, p.kBT,  p.xBell,   p.xCatch,   p.xSlip, p.kSlip};
  return s;
}

// The sites and the random stream are in it, so that a restart with other ligands or receptors
// (another seed, spacing or region) is refused rather than binding the saved bonds elsewhere.
std::string BondKinetics::checkpointSignature() const {
  uint64_t h = mix64(setup_.stream + 0x51ed27);
  for (double x : setup_.ligands) {
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    h = mix64(h ^ bits);
  }
  for (int v : setup_.receptorVertices) h = mix64(h ^ static_cast<uint64_t>(v));
  return "adhesion of " + setup_.cells->name() + ": " +
         std::to_string(setup_.receptorVertices.size()) + " receptors per cell, " +
         std::to_string(ligandCount()) + " ligands, sites " + hexDigest(h);
}

void BondKinetics::checkCheckpointState(const SavedState& s) const {
  const char* what = "the checkpoint's adhesion state";
  if (s.integers.size() < 5 || s.integers[0] != kStateVersion || s.reals.size() != 13)
    fail(what, " of '", setup_.name, "' is damaged (", s.integers.size(), " integers, ",
         s.reals.size(), " reals)");
  const int64_t n = s.integers[4];
  if (n < 0 || s.integers.size() != 5 + 2 * size_t(n))
    fail(what, " of '", setup_.name, "' is damaged (", n, " bonds in ", s.integers.size(),
         " integers)");
  if (s.integers[3] < 0 || s.integers[3] > 2)
    fail(what, " of '", setup_.name, "' names an unknown off law");
  std::vector<uint8_t> used(ligandCount(), 0);
  for (int64_t k = 0; k < n; ++k) {
    const int64_t r = s.integers[5 + 2 * k], l = s.integers[6 + 2 * k];
    if (r < 0 || size_t(r) >= receptorCount() || l < 0 || size_t(l) >= ligandCount() ||
        used[size_t(l)]++)
      fail(what, " of '", setup_.name, "' is damaged (bond ", k + 1, ": receptor ", r + 1,
           ", ligand ", l + 1, ")");
  }
  BondParameters p;
  p.kOn = s.reals[0], p.kOff = s.reals[1], p.sigmaOn = s.reals[2], p.sigmaOff = s.reals[3],
  p.l0 = s.reals[4];
  p.ks = s.reals[5], p.dOn = s.reals[6], p.dOff = s.reals[7], p.kBT = s.reals[8],
  p.xBell = s.reals[9];
  p.xCatch = s.reals[10], p.xSlip = s.reals[11], p.kSlip = s.reals[12];
  p.offLaw = static_cast<OffLaw>(s.integers[3]);
  p.check();
  checkReach(p);
}

void BondKinetics::restoreCheckpointState(system::Simulation& sim, const SavedState& s) {
  formed_ = s.integers[1];
  ruptured_ = s.integers[2];
  BondParameters& p = setup_.parameters;
  p.offLaw = static_cast<OffLaw>(s.integers[3]);
  bonds_.clear();
  for (int64_t k = 0; k < s.integers[4]; ++k)
    bonds_.push_back({static_cast<uint32_t>(s.integers[5 + 2 * k]),
                      static_cast<uint32_t>(s.integers[6 + 2 * k])});
  p.kOn = s.reals[0], p.kOff = s.reals[1], p.sigmaOn = s.reals[2], p.sigmaOff = s.reals[3],
  p.l0 = s.reals[4];
  p.ks = s.reals[5], p.dOn = s.reals[6], p.dOff = s.reals[7], p.kBT = s.reals[8],
  p.xBell = s.reals[9];
  p.xCatch = s.reals[10], p.xSlip = s.reals[11], p.kSlip = s.reals[12];
  recount();
  bondSums(sim.box(), sim.particles(), false);  // ligand_force() and energy() of the restored state
}

}  // namespace hemo::adhesion
