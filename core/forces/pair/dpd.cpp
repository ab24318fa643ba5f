#include "core/forces/pair/dpd.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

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

const DpdForce::Columns& DpdForce::columns() {
  if (columns_.version == table_.version()) return columns_;
  const int n = table_.species();
  Columns& c = columns_;
  for (auto* column : {&c.a, &c.gamma, &c.sigma, &c.inverseRc, &c.rc, &c.k, &c.rc2})
    column->assign(size_t(n) * n, 0.0);
  c.rowWeight.assign(n, -1);
  c.samePartner.assign(size_t(n) * n, 0);
  auto bits = [](double x) {
    uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  };
  // the force fields, bit for bit (dissipation and sweepGamma are the Shardlow sweep's, which
  // does not read the classes)
  auto equal = [&bits](const DpdCoefficients& x, const DpdCoefficients& y) {
    return x.active == y.active && x.weight == y.weight && bits(x.a) == bits(y.a) &&
           bits(x.gamma) == bits(y.gamma) && bits(x.sigma) == bits(y.sigma) &&
           bits(x.rc) == bits(y.rc) && bits(x.inverseRc) == bits(y.inverseRc) &&
           bits(x.rc2) == bits(y.rc2) && bits(x.k) == bits(y.k);
  };
  for (int a = 0; a < n && n <= RowClasses::kMixed; ++a)
    for (int b = 0; b < n; ++b) {
      int first = b;
      for (int e = 0; e < b; ++e)
        if (equal(table_.get(a, e), table_.get(a, b))) {
          first = e;
          break;
        }
      c.samePartner[size_t(a) * n + b] = uint8_t(first);
    }
  for (int a = 0; a < n; ++a) {
    int weight = -2;  // none yet
    for (int b = 0; b < n; ++b) {
      const DpdCoefficients& p = table_.get(a, b);
      const size_t at = size_t(a) * n + b;
      c.a[at] = p.a;
      c.gamma[at] = p.gamma;
      c.sigma[at] = p.sigma;
      c.inverseRc[at] = p.inverseRc;
      c.rc[at] = p.rc;
      c.k[at] = p.k;
      c.rc2[at] = p.rc2;
      if (!p.active) continue;
      weight = weight == -2 || weight == int(p.weight) ? int(p.weight) : -1;
    }
    c.rowWeight[a] = weight < 0 ? -1 : weight;
  }
  c.version = table_.version();
  return c;
}

namespace {

// eq. (16)-(19) for forEachPairInRange. Mode 0-3: every listed pair has the same coefficients,
// of weight kind Mode (coefficients in registers, the weight fixed at compile time); 4: the
// species-pair table, where a row whose listed partners all have the same coefficients
// (DpdForce::RowClasses: a vertex among fluid, a fluid particle away from the cells) goes as in
// the uniform modes, with its coefficients in registers.
template <int Mode>
struct DpdKernel {
  static constexpr bool kUniform = Mode < 4;
  static constexpr auto kWeight = static_cast<DpdCoefficients::Weight>(Mode < 4 ? Mode : 0);
  const double* vel;
  const uint8_t* species;
  const uint32_t* id;
  const DpdCoefficients* table;
  // the table's fields in columns (DpdForce::Columns; table mode only)
  const double *columnA, *columnGamma, *columnSigma, *columnInverseRc, *columnRc, *columnK,
      *columnRc2;
  const int* rowWeight;
  // table mode, per particle (DpdForce::RowClasses; null while the short list is built and with
  // the classes off): the species whose pair's force fields all the row's listed partners
  // share, or kMixed; the squared cutoff they all share, or 0
  const uint8_t* rowPartner;
  const double* rowRc2;
  DpdCoefficients uniform;
  double uniformRc2;
  int ns;
  uint64_t key;
  double noiseScale;

  struct Row {
    const DpdCoefficients* coefficients;
    double vx, vy, vz;
    uint32_t id;
    uint32_t column;  // table mode: where the row's species starts in the columns
    int weight;       // table mode: the weight kind of all the row's pairs, or -1
    const DpdCoefficients* own;  // table mode: the coefficients of all the row's pairs, or null
    double rc2;                  // table mode: the squared cutoff of all the row's pairs, or 0
  };
  Row row(uint32_t i) const {
    const DpdCoefficients* rowTable = kUniform ? table : table + species[i] * ns;
    const bool classed = !kUniform && rowPartner;
    const bool own = classed && rowPartner[i] != DpdForce::RowClasses::kMixed;
    return {rowTable,
            vel[3 * i],
            vel[3 * i + 1],
            vel[3 * i + 2],
            id[i],
            kUniform ? 0u : uint32_t(species[i] * ns),
            kUniform ? 0 : rowWeight[species[i]],
            own ? rowTable + rowPartner[i] : nullptr,
            classed ? rowRc2[i] : 0.0};
  }
  double cutoff2(const Row& row, uint32_t j) const {
    if constexpr (kUniform) return uniformRc2;
    return row.rc2 > 0 ? row.rc2 : columnRc2[row.column + species[j]];
  }
  double force(const Row& row, uint32_t j, double r, double inverseR, double dx, double dy, double dz,
               double& energy) const {
    const DpdCoefficients& c = kUniform  ? uniform
                               : row.own ? *row.own
                                         : row.coefficients[species[j]];
    const double vDotE = ((row.vx - vel[3 * j]) * dx + (row.vy - vel[3 * j + 1]) * dy +
                          (row.vz - vel[3 * j + 2]) * dz) * inverseR;
    const double xiNoise = pairNoise(key, row.id, id[j]);
    return kUniform ? c.forceFixed<kWeight>(r, vDotE, xiNoise, noiseScale, energy)
                    : c.force(r, vDotE, xiNoise, noiseScale, energy);
  }
  // The same for a long row at once: a loop the compiler vectorises, gathering the partners'
  // velocities and ids (forEachPairInSlabs). With uniform coefficients or a row's own, those in
  // registers; with the table, for a row whose pairs share one weight kind, each pair's gathered
  // from the columns (any other row goes pair by pair).
  static constexpr bool kBatch = true;
  bool batches(const Row& row) const { return kUniform || row.own || row.weight >= 0; }
  void batch(const Row& row, const uint32_t* near, const double* dx, const double* dy,
             const double* dz, const double* r2, uint32_t m, double* f, double* r, double* fr,
             double* energy) const {
    using W = DpdCoefficients::Weight;
    if constexpr (kUniform) {
      batchRow<kWeight, false>(uniform, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
    } else if (row.own) {
      const DpdCoefficients& c = *row.own;
      switch (c.weight) {
        case W::Linear:
          return batchRow<W::Linear, false>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
        case W::Sqrt:
          return batchRow<W::Sqrt, false>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
        case W::QuarterRoot:
          return batchRow<W::QuarterRoot, false>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
        default:
          return batchRow<W::Power, false>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
      }
    } else {
      const DpdCoefficients& c = uniform;  // (every field the force reads is gathered per pair)
      switch (row.weight) {
        case int(W::Linear):
          return batchRow<W::Linear, true>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
        case int(W::Sqrt):
          return batchRow<W::Sqrt, true>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
        case int(W::QuarterRoot):
          return batchRow<W::QuarterRoot, true>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
        default:  // Power (a row of mixed kinds is not batched: batches())
          return batchRow<W::Power, true>(c, row, near, dx, dy, dz, r2, m, f, r, fr, energy);
      }
    }
  }
  // One long row of weight kind W: with the coefficients `shared` by all its pairs (kGathered
  // false, in registers) or each pair's gathered from the table's columns by the partner's
  // species
  template <DpdCoefficients::Weight W, bool kGathered>
  void batchRow(const DpdCoefficients& shared, const Row& row, const uint32_t* __restrict near,
                const double* __restrict dx, const double* __restrict dy,
                const double* __restrict dz, const double* __restrict r2, uint32_t m,
                double* __restrict f, double* __restrict r, double* __restrict fr,
                double* __restrict energy) const {
    // the members in locals: the stores below cannot change them
    const double* __restrict v = vel;
    const uint32_t* __restrict ids = id;
    const DpdCoefficients common = shared;
    const double* __restrict ca = kGathered ? columnA + row.column : nullptr;
    const double* __restrict cg = kGathered ? columnGamma + row.column : nullptr;
    const double* __restrict cs = kGathered ? columnSigma + row.column : nullptr;
    const double* __restrict ci = kGathered ? columnInverseRc + row.column : nullptr;
    const double* __restrict cr = kGathered ? columnRc + row.column : nullptr;
    const double* __restrict ck = kGathered ? columnK + row.column : nullptr;
    const uint64_t k = key;
    const double scale = noiseScale;
    const double vx = row.vx, vy = row.vy, vz = row.vz;
    const uint32_t idI = row.id;
    // the partners' species first, in r (as doubles, exact; the loop below reads each before it
    // writes r there): the compiler has no vector gather of bytes
    if constexpr (kGathered)
      for (uint32_t q = 0; q < m; ++q) r[q] = species[near[q]];
    for (uint32_t q = 0; q < m; ++q) {
      const uint32_t j = near[q];
      DpdCoefficients c = common;
      if constexpr (kGathered) {
        const uint32_t b = static_cast<uint32_t>(r[q]);
        c.a = ca[b];
        c.gamma = cg[b];
        c.sigma = cs[b];
        c.inverseRc = ci[b];
        c.rc = cr[b];
        c.k = ck[b];
      }
      const double rq = std::sqrt(r2[q]), inverseR = 1 / rq;
      const double vDotE =
          ((vx - v[3 * j]) * dx[q] + (vy - v[3 * j + 1]) * dy[q] + (vz - v[3 * j + 2]) * dz[q]) *
          inverseR;
      const double xiNoise = pairNoise(k, idI, ids[j]);
      double e = 0;
      const double fq = c.forceFixed<W>(rq, vDotE, xiNoise, scale, e);
      f[q] = fq;
      r[q] = rq;
      fr[q] = fq * inverseR;
      energy[q] = e;
    }
  }
};

template <int Mode>
DpdKernel<Mode> dpdKernel(const ForceContext& ctx, const PairTable<DpdCoefficients>& table,
                          const DpdCoefficients& uniform,
                          const DpdForce::Columns* columns = nullptr,
                          const DpdForce::RowClasses* rows = nullptr) {
  return {ctx.particles.vel.data(),
          ctx.particles.species.data(),
          ctx.particles.id.data(),
          table.data(),
          columns ? columns->a.data() : nullptr,
          columns ? columns->gamma.data() : nullptr,
          columns ? columns->sigma.data() : nullptr,
          columns ? columns->inverseRc.data() : nullptr,
          columns ? columns->rc.data() : nullptr,
          columns ? columns->k.data() : nullptr,
          columns ? columns->rc2.data() : nullptr,
          columns ? columns->rowWeight.data() : nullptr,
          rows ? rows->partner.data() : nullptr,
          rows ? rows->rc2.data() : nullptr,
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
  const Columns& c = columns();
  shortList_.update(ctx, dpdKernel<4>(ctx, table_, table_.get(0, 0), &c), table_.version());
  if (useRowClasses_ && rowClasses_.updates != shortList_.updates()) classifyRows(ctx, c);
  forEachPairInSlabs(
      ctx, dpdKernel<4>(ctx, table_, table_.get(0, 0), &c, useRowClasses_ ? &rowClasses_ : nullptr),
      shortList_.slabs(), shortList_.maxRow(), slabEnergy_, slabVirial_, slabSeconds_);
}

void DpdForce::classifyRows(const ForceContext& ctx, const Columns& columns) {
  const int n = table_.species();
  constexpr uint32_t kIndexMask = system::NeighborList::kIndexMask;
  rowClasses_.updates = 0;  // (set at the end: an allocation that fails leaves them unmade)
  rowClasses_.partner.assign(ctx.particles.size(), RowClasses::kMixed);
  rowClasses_.rc2.assign(ctx.particles.size(), 0.0);
  if (n > RowClasses::kMixed) {  // (a species number would read as kMixed): all rows gather
    rowClasses_.updates = shortList_.updates();
    return;
  }
  const uint8_t* same = columns.samePartner.data();
  const uint8_t* species = ctx.particles.species.data();
  const auto& slabs = shortList_.slabs();
#pragma omp parallel for schedule(dynamic, 1) num_threads(ctx.threads)
  for (size_t s = 0; s < slabs.size(); ++s) {
    const system::NeighborList::Slab& slab = slabs[s];
    for (uint32_t i = slab.begin; i < slab.end; ++i) {
      const uint32_t kBegin = slab.rowStart[i - slab.begin];
      const uint32_t kEnd = slab.rowStart[i - slab.begin + 1];
      if (kBegin == kEnd) continue;  // no partner: the row is never visited
      const size_t row = size_t(species[i]) * n;
      const uint8_t first = same[row + species[slab.neighbors[kBegin] & kIndexMask]];
      const double rc2 = table_.data()[row + first].rc2;
      bool one = true, oneReach = true;
      for (uint32_t k = kBegin + 1; k < kEnd && (one || oneReach); ++k) {
        const uint8_t b = same[row + species[slab.neighbors[k] & kIndexMask]];
        one = one && b == first;
        oneReach = oneReach && table_.data()[row + b].rc2 == rc2;
      }
      if (one) rowClasses_.partner[i] = first;
      if (oneReach) rowClasses_.rc2[i] = rc2;
    }
  }
  rowClasses_.updates = shortList_.updates();
}

}  // namespace hemo::forces
