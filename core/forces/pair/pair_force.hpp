#pragma once
// What every pair force shares: a dense table of coefficients indexed by species pair, the
// slab sums of energy and virial, and the calls that walls and cells use without knowing the
// force by name (is a pair set, its cutoff, copy it onto a new species).
//
// Adding a pair force: a coefficient struct with `active` and `rc2`, a kernel for
// forEachPairInRange (pair_loop.hpp), a class deriving from PairForce, one line in
// pair_registry.cpp, one test.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "core/base/error.hpp"
#include "core/base/params.hpp"
#include "core/forces/force.hpp"

namespace hemo::forces {

class PairForce : public Force {
 public:
  // The table grows with the species (pairs of new species start inactive).
  virtual void resize(int speciesCount) = 0;
  // Sets pair (a, b) from a keyword table: every key checked, an unknown key an error.
  virtual void setPair(int a, int b, Params& params) = 0;
  virtual bool active(int a, int b) const = 0;
  virtual double pairCutoff(int a, int b) const = 0;
  // Gives pair (toA, toB) the coefficients of (fromA, fromB), the dissipative part (if the force
  // has one) times dissipationFactor: a wall takes its fluid's interactions so.
  virtual void copyPair(int fromA, int fromB, int toA, int toB, double dissipationFactor) = 0;

 protected:
  // per slab of the last loop over the pairs: energy, virial, and the seconds it took (the
  // next loop's split among the threads)
  std::vector<double> slabEnergy_, slabVirial_, slabSeconds_;
};

// The per-species-pair table of a pair force's coefficients (symmetric).
template <typename Coefficients>
class PairTable {
 public:
  void resize(int speciesCount) {
    std::vector<Coefficients> grown(size_t(speciesCount) * speciesCount);
    for (int a = 0; a < std::min(species_, speciesCount); ++a)
      for (int b = 0; b < std::min(species_, speciesCount); ++b)
        grown[a * speciesCount + b] = table_[a * species_ + b];
    table_.swap(grown);
    species_ = speciesCount;
    ++version_;
  }
  void set(int a, int b, const Coefficients& c, const char* force) {
    if (a < 0 || b < 0 || a >= species_ || b >= species_)
      fail(force, ": species index out of range");
    table_[a * species_ + b] = c;
    table_[b * species_ + a] = c;
    ++version_;
  }
  // counts the changes (a force's ShortPairList is built again after one)
  uint64_t version() const { return version_; }
  const Coefficients& get(int a, int b) const { return table_[a * species_ + b]; }
  int species() const { return species_; }
  const Coefficients* data() const { return table_.data(); }
  const std::vector<Coefficients>& all() const { return table_; }
  double cutoff() const {
    double rc = 0;
    for (const auto& c : table_)
      if (c.active) rc = std::max(rc, c.rc);
    return rc;
  }

 private:
  int species_ = 0;
  std::vector<Coefficients> table_;
  uint64_t version_ = 1;
};

}  // namespace hemo::forces
