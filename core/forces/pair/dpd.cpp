#include "core/forces/pair/dpd.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/forces/pair/pair_loop.hpp"
#include "core/system/box.hpp"
#include "core/system/neighbor_list.hpp"
#include "core/system/particles.hpp"

namespace hemo::forces {

DpdCoefficients DpdCoefficients::make(double a, double gamma, double kBT, double rc, double k,
                                      Dissipation dissipation) {
  if (!std::isfinite(a)) fail("dpd: a must be a finite number, got ", a);
  if (!(gamma >= 0) || !std::isfinite(gamma)) fail("dpd: gamma must be >= 0, got ", gamma);
  if (!(kBT >= 0) || !std::isfinite(kBT)) fail("dpd: kBT must be >= 0, got ", kBT);
  if (!(rc > 0) || !std::isfinite(rc)) fail("dpd: rc must be > 0, got ", rc);
  if (!(k > 0) || !std::isfinite(k)) fail("dpd: k (weight exponent) must be > 0, got ", k);
  DpdCoefficients c;
  c.active = true;
  c.a = a;
  c.gamma = gamma;
  c.kBT = kBT;
  c.rc = rc;
  c.k = k;
  c.sigma = std::sqrt(2 * gamma * kBT);  // eq. (18)
  c.inverseRc = 1 / rc;
  c.rc2 = rc * rc;
  c.weight = k == 1 ? Weight::Linear : k == 0.5 ? Weight::Sqrt : k == 0.25 ? Weight::QuarterRoot
                                                                            : Weight::Power;
  c.dissipation = dissipation;
  if (dissipation == Dissipation::Shardlow) {  // the sweep, not the force, dissipates
    c.sweepGamma = gamma;
    c.gamma = 0;
    c.sigma = 0;
  }
  return c;
}

double DpdCoefficients::dissipativeViscosity(double density) const {
  const double beta = 24 * std::tgamma(2 * k + 1) / std::tgamma(2 * k + 6);  // B(5, 2k + 1)
  return 2 * M_PI * givenGamma() * density * density * std::pow(rc, 5) / 15 * beta;
}

DpdCoefficients DpdCoefficients::fromParams(Params& p) {
  double a = p.number("a");
  double gamma = p.number("gamma");
  double kBT = p.number("kBT");
  double rc = p.number("rc", 1.0);
  double k = p.number("k", 1.0);
  const std::string dissipation = p.string("dissipation", "verlet");
  if (dissipation != "verlet" && dissipation != "shardlow")
    fail(
        "dpd: dissipation must be \"verlet\" (the dissipative and random forces in the step) or "
        "\"shardlow\" (each pair relaxed exactly after the forces), got \"",
        dissipation, "\"");
  p.checkAllUsed();
  return make(a, gamma, kBT, rc, k,
              dissipation == "shardlow" ? Dissipation::Shardlow : Dissipation::Verlet);
}

void DpdForce::copyPair(int fromA, int fromB, int toA, int toB, double dissipationFactor) {
  const DpdCoefficients& c = get(fromA, fromB);
  if (!c.active) return;
  // a wall's copy: the velocity-Verlet force whatever the fluid's pair (a frozen species takes no
  // impulses from the Shardlow sweep)
  set(toA, toB, DpdCoefficients::make(c.a, c.givenGamma() * dissipationFactor, c.kBT, c.rc, c.k));
}

bool DpdForce::anyShardlow() const {
  for (const auto& c : table_.all())
    if (c.active && c.dissipation == DpdCoefficients::Dissipation::Shardlow) return true;
  return false;
}

const DpdCoefficients* DpdForce::uniformCoefficients(const std::vector<uint8_t>& skipped) const {
  const DpdCoefficients* first = nullptr;
  const int species = table_.species();
  for (int a = 0; a < species; ++a)
    for (int b = a; b < species; ++b) {
      const DpdCoefficients& c = table_.get(a, b);
      if (!c.active) {
        // an inactive pair is fine only if the neighbour list never holds it
        const bool neverListed = size_t(a) < skipped.size() && size_t(b) < skipped.size() &&
                                 skipped[a] && skipped[b];
        if (!neverListed) return nullptr;
        continue;
      }
      if (!first) first = &c;
      else if (c.a != first->a || c.gamma != first->gamma || c.kBT != first->kBT ||
               c.rc != first->rc || c.k != first->k)
        return nullptr;
    }
  return first;
}

namespace {

// eq. (16)-(19) for forEachPairInRange. Mode 0-3: every listed pair has the same coefficients,
// of weight kind Mode (coefficients in registers, the weight fixed at compile time); 4: the
// species-pair table.
template <int Mode>
struct DpdKernel {
  static constexpr bool kUniform = Mode < 4;
  static constexpr auto kWeight = static_cast<DpdCoefficients::Weight>(Mode < 4 ? Mode : 0);
  const double* vel;
  const uint8_t* species;
  const uint32_t* id;
  const DpdCoefficients* table;
  DpdCoefficients uniform;
  double uniformRc2;
  int ns;
  uint64_t key;
  double noiseScale;

  struct Row {
    const DpdCoefficients* coefficients;
    double vx, vy, vz;
    uint32_t id;
  };
  Row row(uint32_t i) const {
    return {kUniform ? table : table + species[i] * ns, vel[3 * i], vel[3 * i + 1], vel[3 * i + 2], id[i]};
  }
  double cutoff2(const Row& row, uint32_t j) const {
    return kUniform ? uniformRc2 : row.coefficients[species[j]].rc2;
  }
  double force(const Row& row, uint32_t j, double r, double inverseR, double dx, double dy, double dz,
               double& energy) const {
    const DpdCoefficients& c = kUniform ? uniform : row.coefficients[species[j]];
    const double vDotE = ((row.vx - vel[3 * j]) * dx + (row.vy - vel[3 * j + 1]) * dy +
                          (row.vz - vel[3 * j + 2]) * dz) * inverseR;
    const double xiNoise = pairNoise(key, row.id, id[j]);
    return kUniform ? c.forceFixed<kWeight>(r, vDotE, xiNoise, noiseScale, energy)
                    : c.force(r, vDotE, xiNoise, noiseScale, energy);
  }
  // The same for a long row at once (uniform coefficients): a loop the compiler vectorises,
  // gathering the partners' velocities and ids (forEachPairInSlabs)
  static constexpr bool kBatch = kUniform;
  void batch(const Row& row, const uint32_t* __restrict near, const double* __restrict dx,
             const double* __restrict dy, const double* __restrict dz, const double* __restrict r2,
             uint32_t m, double* __restrict f, double* __restrict r, double* __restrict fr,
             double* __restrict energy) const {
    // the members in locals: the stores below cannot change them
    const double* __restrict v = vel;
    const uint32_t* __restrict ids = id;
    const DpdCoefficients c = uniform;
    const uint64_t k = key;
    const double scale = noiseScale;
    const double vx = row.vx, vy = row.vy, vz = row.vz;
    const uint32_t idI = row.id;
    for (uint32_t q = 0; q < m; ++q) {
      const uint32_t j = near[q];
      const double rq = std::sqrt(r2[q]), inverseR = 1 / rq;
      const double vDotE =
          ((vx - v[3 * j]) * dx[q] + (vy - v[3 * j + 1]) * dy[q] + (vz - v[3 * j + 2]) * dz[q]) *
          inverseR;
      const double xiNoise = pairNoise(k, idI, ids[j]);
      double e = 0;
      const double fq = c.forceFixed<kWeight>(rq, vDotE, xiNoise, scale, e);
      f[q] = fq;
      r[q] = rq;
      fr[q] = fq * inverseR;
      energy[q] = e;
    }
  }
};

template <int Mode>
DpdKernel<Mode> dpdKernel(const ForceContext& ctx, const PairTable<DpdCoefficients>& table,
                          const DpdCoefficients& uniform) {
  return {ctx.particles.vel.data(),
          ctx.particles.species.data(),
          ctx.particles.id.data(),
          table.data(),
          uniform,
          uniform.rc2,
          table.species(),
          ctx.noiseKey,
          1 / std::sqrt(ctx.dt)};
}

template <int Mode>
void runDpd(ForceContext& ctx, const PairTable<DpdCoefficients>& table,
            const DpdCoefficients& uniform, std::vector<double>& slabEnergy,
            std::vector<double>& slabVirial, std::vector<double>& slabSeconds) {
  forEachPairInRange(ctx, dpdKernel<Mode>(ctx, table, uniform), slabEnergy, slabVirial,
                     slabSeconds);
}

}  // namespace

void DpdForce::compute(ForceContext& ctx) {
  if (!ctx.neighbors.built() || cutoff() == 0) return;
  // one coefficient set for every listed pair (the plain fluid, or a fluid and its walls):
  // coefficients in registers and the weight fixed at compile time
  const DpdCoefficients* common = uniformCoefficients(ctx.neighbors.skippedSpecies());
  if (common) {
    const DpdCoefficients uniform = *common;
    switch (uniform.weight) {
      case DpdCoefficients::Weight::Linear:
        return runDpd<0>(ctx, table_, uniform, slabEnergy_, slabVirial_, slabSeconds_);
      case DpdCoefficients::Weight::Sqrt:
        return runDpd<1>(ctx, table_, uniform, slabEnergy_, slabVirial_, slabSeconds_);
      case DpdCoefficients::Weight::QuarterRoot:
        return runDpd<2>(ctx, table_, uniform, slabEnergy_, slabVirial_, slabSeconds_);
      default:
        return runDpd<3>(ctx, table_, uniform, slabEnergy_, slabVirial_, slabSeconds_);
    }
  }
  // species pairs of different reaches (cells in fluid: the solvent's 1.5, the membrane
  // coupling's 1): the force's own list drops the listed pairs beyond each pair's reach plus the
  // skin, in the list's order (the same sums, to the last bit)
  const DpdKernel<4> k = dpdKernel<4>(ctx, table_, table_.get(0, 0));
  shortList_.update(ctx, k, table_.version());
  forEachPairInSlabs(ctx, k, shortList_.slabs(), shortList_.maxRow(), slabEnergy_, slabVirial_,
                     slabSeconds_);
}

}  // namespace hemo::forces
