#pragma once
// DPD pair interaction of the seed's appendix, eq. (16)-(19):
//   F^C = a_ij (1 - r/rc) e_ij,  F^D = -gamma w^D (v_ij . e_ij) e_ij,
//   F^R = sigma w^R xi_ij / sqrt(dt) e_ij,  w^R = (1 - r/rc)^k,  w^D = (w^R)^2,
//   sigma^2 = 2 gamma kBT.
// One coefficient set per species pair, held in a dense table indexed by the pair.
#include <cmath>
#include <string>
#include <vector>

#include "core/base/params.hpp"
#include "core/forces/pair/pair_force.hpp"
#include "core/forces/pair/pair_loop.hpp"

namespace hemo::forces {

struct DpdCoefficients {
  enum class Weight { Linear, Sqrt, QuarterRoot, Power };
  // How the pair's dissipative and random forces are integrated:
  //   Verlet (the chapter's form): as forces of the velocity-Verlet step, with the others;
  //   Shardlow: after the step's forces, pair by pair, each pair's relative velocity along e_ij
  //     relaxed exactly (Shardlow 2003, the S1 splitting; shardlow_sweep.hpp). The same model,
  //     stable at any gamma dt / m; the pair's force then keeps its conservative part alone
  //     (gamma and sigma are 0 here and the sweep reads sweepGamma).
  enum class Dissipation { Verlet, Shardlow };
  bool active = false;
  double a = 0, gamma = 0, kBT = 0, rc = 1, k = 1;
  double sigma = 0, inverseRc = 1, rc2 = 0;  // rc2 = 0: inactive pair, never within range
  Weight weight = Weight::Linear;
  Dissipation dissipation = Dissipation::Verlet;
  double sweepGamma = 0;  // gamma of a Shardlow pair (its force's gamma is 0)

  // Reads a, gamma, kBT, rc, k and dissipation ("verlet" or "shardlow") from a keyword table
  // and checks them.
  static DpdCoefficients fromParams(Params& params);
  static DpdCoefficients make(double a, double gamma, double kBT, double rc, double k,
                              Dissipation dissipation = Dissipation::Verlet);
  // gamma as given, whichever way it is integrated
  double givenGamma() const { return dissipation == Dissipation::Shardlow ? sweepGamma : gamma; }
  // The dissipative part of the shear viscosity of a fluid of these pairs at number density
  // rho, for an uncorrelated structure (g(r) = 1; Marsh, Backx and Ernst 1997):
  // eta_D = (2 pi gamma rho^2 / 15) int_0^rc w^D(r) r^4 dr with w^D = (w^R)^2 = (1 - r/rc)^(2k),
  // = (2 pi gamma rho^2 rc^5 / 15) 4! Gamma(2k + 1) / Gamma(2k + 6).
  double dissipativeViscosity(double density) const;

  // w^R for a weight kind known at compile time
  template <Weight W>
  double weightFixed(double s) const {
    if constexpr (W == Weight::Linear) return s;
    else if constexpr (W == Weight::Sqrt) return std::sqrt(s);
    else if constexpr (W == Weight::QuarterRoot) return std::sqrt(std::sqrt(s));
    else return std::pow(s, k);
  }

  // Magnitude along e_ij of the pair force on i (eq. 16-18), for r < rc; adds U^C to energy.
  // vDotE = (v_i - v_j) . e_ij, xi the pair's noise, noiseScale = 1/sqrt(dt).
  // a * b + c: on a processor with fused multiply-adds, fused and written out, so that the
  // pair-by-pair and the vectorised loops fuse the same ones whatever each would fuse on its own
  // (without them, nothing is fused: std::fma would be a slow library call)
  static double mulAdd(double x, double y, double z) {
#ifdef __FMA__
    return std::fma(x, y, z);
#else
    return x * y + z;
#endif
  }
  // The force's multiply-adds are fused as the compiler fused them in the uniform loops before
  // they were written out (the same trajectories).
  template <Weight W>
  double forceFixed(double r, double vDotE, double xi, double noiseScale, double& energy) const {
    const double s = mulAdd(-r, inverseRc, 1.0);
    const double wR = weightFixed<W>(s);
    energy += 0.5 * a * rc * s * s;
    const double dissipative = gamma * wR * wR * vDotE;
    const double random = sigma * wR * xi;
    return mulAdd(random, noiseScale, mulAdd(a, s, -dissipative));
  }
  // The same for the weight kind of these coefficients, chosen at run time.
  double force(double r, double vDotE, double xi, double noiseScale, double& energy) const {
    switch (weight) {
      case Weight::Linear: return forceFixed<Weight::Linear>(r, vDotE, xi, noiseScale, energy);
      case Weight::Sqrt: return forceFixed<Weight::Sqrt>(r, vDotE, xi, noiseScale, energy);
      case Weight::QuarterRoot: return forceFixed<Weight::QuarterRoot>(r, vDotE, xi, noiseScale, energy);
      default: return forceFixed<Weight::Power>(r, vDotE, xi, noiseScale, energy);
    }
  }
};

class DpdForce : public PairForce {
 public:
  explicit DpdForce(int speciesCount = 0) { resize(speciesCount); }
  std::string name() const override { return "dpd"; }
  double cutoff() const override { return table_.cutoff(); }
  void compute(ForceContext& ctx) override;

  void resize(int speciesCount) override { table_.resize(speciesCount); }
  void setPair(int a, int b, Params& params) override { set(a, b, DpdCoefficients::fromParams(params)); }
  bool active(int a, int b) const override { return get(a, b).active; }
  double pairCutoff(int a, int b) const override { return get(a, b).active ? get(a, b).rc : 0; }
  void copyPair(int fromA, int fromB, int toA, int toB, double dissipationFactor) override;

  void set(int speciesA, int speciesB, const DpdCoefficients& c) {
    table_.set(speciesA, speciesB, c, "dpd");
  }
  const DpdCoefficients& get(int speciesA, int speciesB) const { return table_.get(speciesA, speciesB); }
  const PairTable<DpdCoefficients>& table() const { return table_; }
  // Whether any pair's dissipation is integrated by the Shardlow sweep.
  bool anyShardlow() const;
  // Whether the table loop computes the rows of one coefficient set with those in registers (on
  // by default; off, every row gathers its pairs' coefficients: the same forces, for the tests)
  void useRowClasses(bool on) { useRowClasses_ = on; }

  // The table's fields in columns, for the vectorised rows of the table loop (dpd.cpp): for the
  // pair (a, b) at a * species + b, and per species a, the weight kind all of a's active pairs
  // share (-1 where they differ). Built again when the table changes.
  struct Columns {
    uint64_t version = 0;
    std::vector<double> a, gamma, sigma, inverseRc, rc, k, rc2;
    std::vector<int> rowWeight;
    // for the pair (a, b): the first species b' whose pair with a has the same force fields,
    // bit for bit (RowClasses: partners of equal coefficients are one class)
    std::vector<uint8_t> samePartner;
  };
  // What each row of the short list holds, found once per build of the list: the species whose
  // pair with the row's has the force fields (a, gamma, sigma, rc, k, weight) that all the
  // row's listed partners' pairs have (the first species of the row's table with them), or
  // kMixed; the squared cutoff all its partners share, or 0. Such a row computes its pairs with
  // those coefficients in registers, as the uniform loops do: the same forces, to the bit, as
  // gathering them pair by pair (the same operations on the same numbers; where the gathering
  // loop would go pair by pair, a row of mixed weight kinds, the batched and the pair-by-pair
  // forces are the same too: pair_loop.hpp).
  struct RowClasses {
    static constexpr uint8_t kMixed = 255;
    uint64_t updates = 0;  // the short list's update they were found for
    std::vector<uint8_t> partner;
    std::vector<double> rc2;
  };
  // the rows' classes of the last table loop that used them (for the tests)
  const RowClasses& rowClasses() const { return rowClasses_; }

 private:
  // The coefficients every pair the neighbour list can hold shares, or nullptr.
  const DpdCoefficients* uniformCoefficients(const std::vector<uint8_t>& skipped) const;

  PairTable<DpdCoefficients> table_;
  ShortPairList shortList_;  // for a table of several reaches
  Columns columns_;
  const Columns& columns();
  RowClasses rowClasses_;
  bool useRowClasses_ = true;
  void classifyRows(const ForceContext& ctx, const Columns& columns);
};

}  // namespace hemo::forces
