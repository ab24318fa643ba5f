#include "core/forces/pair/dpd.hpp"

#include <algorithm>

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

double DpdForce::cutoff() const {
  double rc = 0;
  for (const auto& c : table_)
    if (c.active) rc = std::max(rc, c.rc);
  return rc;
}

void DpdForce::compute(ForceContext& ctx) {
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
  const int ns = species_;
  const double Lx = box.length(0), Ly = box.length(1), Lz = box.length(2);
  const double ix = box.inversePeriod(0), iy = box.inversePeriod(1), iz = box.inversePeriod(2);

  // even slabs, then odd slabs: a slab writes only into itself and the next one
#pragma omp parallel num_threads(ctx.threads)
  for (int phase = 0; phase < 2; ++phase) {
#pragma omp for schedule(dynamic, 1)
    for (int s = phase; s < slabCount; s += 2) {
      const system::NeighborList::Slab& slab = slabs[s];
      double energy = 0, virial = 0;
      for (uint32_t i = slab.begin; i < slab.end; ++i) {
        const uint32_t kBegin = slab.rowStart[i - slab.begin], kEnd = slab.rowStart[i - slab.begin + 1];
        const double xi = pos[3 * i], yi = pos[3 * i + 1], zi = pos[3 * i + 2];
        const double vxi = vel[3 * i], vyi = vel[3 * i + 1], vzi = vel[3 * i + 2];
        const DpdCoefficients* row = table + species[i] * ns;
        const uint32_t idi = id[i];
        double fxi = 0, fyi = 0, fzi = 0;
        for (uint32_t k = kBegin; k < kEnd; ++k) {
          const uint32_t j = slab.neighbors[k];
          const DpdCoefficients& c = row[species[j]];
          double dx = xi - pos[3 * j], dy = yi - pos[3 * j + 1], dz = zi - pos[3 * j + 2];
          dx -= Lx * std::rint(dx * ix);
          dy -= Ly * std::rint(dy * iy);
          dz -= Lz * std::rint(dz * iz);
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 >= c.rc2) continue;
          const double r = std::sqrt(r2), inverseR = 1 / r;
          const double vDotE = ((vxi - vel[3 * j]) * dx + (vyi - vel[3 * j + 1]) * dy +
                                (vzi - vel[3 * j + 2]) * dz) * inverseR;
          const double xiNoise = pairNoise(key, idi, id[j]);
          const double f = c.force(r, vDotE, xiNoise, noiseScale, energy);
          virial += f * r;
          const double fx = f * dx * inverseR, fy = f * dy * inverseR, fz = f * dz * inverseR;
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
  for (int s = 0; s < slabCount; ++s) {
    ctx.energy += slabEnergy_[s];
    ctx.virial += slabVirial_[s];
  }
}

}  // namespace hemo::forces
