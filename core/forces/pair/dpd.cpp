#include "core/forces/pair/dpd.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/system/box.hpp"
#include "core/system/neighbor_list.hpp"
#include "core/system/particles.hpp"

namespace hemo::forces {

DpdCoefficients DpdCoefficients::make(double a, double gamma, double kBT, double rc, double k) {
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
  return c;
}

double DpdCoefficients::dissipativeViscosity(double density) const {
  const double beta = 24 * std::tgamma(2 * k + 1) / std::tgamma(2 * k + 6);  // B(5, 2k + 1)
  return 2 * M_PI * gamma * density * density * std::pow(rc, 5) / 15 * beta;
}

DpdCoefficients DpdCoefficients::fromParams(Params& p) {
  double a = p.number("a");
  double gamma = p.number("gamma");
  double kBT = p.number("kBT");
  double rc = p.number("rc", 1.0);
  double k = p.number("k", 1.0);
  p.checkAllUsed();
  return make(a, gamma, kBT, rc, k);
}

void DpdForce::resize(int speciesCount) {
  std::vector<DpdCoefficients> grown(size_t(speciesCount) * speciesCount);
  for (int a = 0; a < std::min(species_, speciesCount); ++a)
    for (int b = 0; b < std::min(species_, speciesCount); ++b)
      grown[a * speciesCount + b] = table_[a * species_ + b];
  table_.swap(grown);
  species_ = speciesCount;
}

void DpdForce::set(int a, int b, const DpdCoefficients& c) {
  if (a < 0 || b < 0 || a >= species_ || b >= species_) fail("dpd: species index out of range");
  table_[a * species_ + b] = c;
  table_[b * species_ + a] = c;
}

const DpdCoefficients* DpdForce::uniformCoefficients(const std::vector<uint8_t>& skipped) const {
  const DpdCoefficients* first = nullptr;
  for (int a = 0; a < species_; ++a)
    for (int b = a; b < species_; ++b) {
      const DpdCoefficients& c = table_[a * species_ + b];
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

double DpdForce::cutoff() const {
  double rc = 0;
  for (const auto& c : table_)
    if (c.active) rc = std::max(rc, c.rc);
  return rc;
}

void DpdForce::compute(ForceContext& ctx) {
  if (!ctx.neighbors.built() || cutoff() == 0) return;
  // one coefficient set for every listed pair (the plain fluid, or a fluid and its walls):
  // coefficients in registers and the weight fixed at compile time
  const DpdCoefficients* common = uniformCoefficients(ctx.neighbors.skippedSpecies());
  if (common) {
    uniform_ = *common;
    switch (uniform_.weight) {
      case DpdCoefficients::Weight::Linear: return kernel<0>(ctx);
      case DpdCoefficients::Weight::Sqrt: return kernel<1>(ctx);
      case DpdCoefficients::Weight::QuarterRoot: return kernel<2>(ctx);
      default: return kernel<3>(ctx);
    }
  }
  kernel<4>(ctx);
}

template <int Mode>
void DpdForce::kernel(ForceContext& ctx) {
  const auto& slabs = ctx.neighbors.slabs();
  const int slabCount = static_cast<int>(slabs.size());
  slabEnergy_.assign(slabCount, 0);
  slabVirial_.assign(slabCount, 0);
  const system::Box& box = ctx.box;
  const double* pos = ctx.particles.pos.data();
  const double* vel = ctx.particles.vel.data();
  double* force = ctx.particles.force.data();
  const uint8_t* species = ctx.particles.species.data();
  const uint32_t* id = ctx.particles.id.data();
  const uint64_t key = ctx.noiseKey;
  const double noiseScale = 1 / std::sqrt(ctx.dt);
  const DpdCoefficients* table = table_.data();
  // Mode 0-3: every particle pair has the same coefficients, of weight kind Mode; 4: table
  constexpr bool kUniform = Mode < 4;
  constexpr auto kWeight = static_cast<DpdCoefficients::Weight>(Mode < 4 ? Mode : 0);
  const DpdCoefficients uniform = kUniform ? uniform_ : table_[0];
  const double uniformRc2 = uniform.rc2;
  const int ns = species_;
  const double Lx = box.length(0), Ly = box.length(1), Lz = box.length(2);
  const double ix = box.inversePeriod(0), iy = box.inversePeriod(1), iz = box.inversePeriod(2);

  const uint32_t maxRow = ctx.neighbors.maxRow();
  constexpr uint32_t kFlag = system::NeighborList::kMinimumImage;
  constexpr uint32_t kMask = system::NeighborList::kIndexMask;

  // even slabs, then odd slabs: a slab writes only into itself and the next one
#pragma omp parallel num_threads(ctx.threads)
  {
    // per-thread scratch: the row's pairs within their cutoff
    std::vector<uint32_t> near(maxRow + 1);
    std::vector<double> nearD(4 * (maxRow + 1));
    for (int phase = 0; phase < 2; ++phase) {
#pragma omp for schedule(dynamic, 1)
      for (int s = phase; s < slabCount; s += 2) {
        const system::NeighborList::Slab& slab = slabs[s];
        double energy = 0, virial = 0;
        for (uint32_t i = slab.begin; i < slab.end; ++i) {
          const uint32_t kBegin = slab.rowStart[i - slab.begin];
          const uint32_t kEnd = slab.rowStart[i - slab.begin + 1];
          const double xi = pos[3 * i], yi = pos[3 * i + 1], zi = pos[3 * i + 2];
          const DpdCoefficients* row = kUniform ? table : table + species[i] * ns;
          // pass 1: distances, keeping the pairs inside the cutoff (branch-free compaction)
          uint32_t m = 0;
          for (uint32_t k = kBegin; k < kEnd; ++k) {
            const uint32_t entry = slab.neighbors[k], j = entry & kMask;
            double dx = xi - pos[3 * j], dy = yi - pos[3 * j + 1], dz = zi - pos[3 * j + 2];
            if (entry & kFlag) {
              dx -= Lx * std::rint(dx * ix);
              dy -= Ly * std::rint(dy * iy);
              dz -= Lz * std::rint(dz * iz);
            }
            const double r2 = dx * dx + dy * dy + dz * dz;
            near[m] = j;
            nearD[4 * m] = dx;
            nearD[4 * m + 1] = dy;
            nearD[4 * m + 2] = dz;
            nearD[4 * m + 3] = r2;
            m += (r2 < (kUniform ? uniformRc2 : row[species[j]].rc2));
          }
          // pass 2: the forces of eq. (16)-(19) on the pairs in range
          const double vxi = vel[3 * i], vyi = vel[3 * i + 1], vzi = vel[3 * i + 2];
          const uint32_t idi = id[i];
          double fxi = 0, fyi = 0, fzi = 0;
          for (uint32_t q = 0; q < m; ++q) {
            const uint32_t j = near[q];
            const DpdCoefficients& c = kUniform ? uniform : row[species[j]];
            const double dx = nearD[4 * q], dy = nearD[4 * q + 1], dz = nearD[4 * q + 2];
            const double r = std::sqrt(nearD[4 * q + 3]), inverseR = 1 / r;
            const double vDotE = ((vxi - vel[3 * j]) * dx + (vyi - vel[3 * j + 1]) * dy +
                                  (vzi - vel[3 * j + 2]) * dz) * inverseR;
            const double xiNoise = pairNoise(key, idi, id[j]);
            const double f =
                kUniform ? c.forceFixed<kWeight>(r, vDotE, xiNoise, noiseScale, energy)
                         : c.force(r, vDotE, xiNoise, noiseScale, energy);
            virial += f * r;
            const double fr = f * inverseR;
            const double fx = fr * dx, fy = fr * dy, fz = fr * dz;
            fxi += fx;
            fyi += fy;
            fzi += fz;
            force[3 * j] -= fx;
            force[3 * j + 1] -= fy;
            force[3 * j + 2] -= fz;
          }
          force[3 * i] += fxi;
          force[3 * i + 1] += fyi;
          force[3 * i + 2] += fzi;
        }
        slabEnergy_[s] = energy;
        slabVirial_[s] = virial;
      }
    }
  }
  for (int s = 0; s < slabCount; ++s) {
    ctx.energy += slabEnergy_[s];
    ctx.virial += slabVirial_[s];
  }
}

}  // namespace hemo::forces
