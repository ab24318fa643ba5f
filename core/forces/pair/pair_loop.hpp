#pragma once
// The neighbour loop every pair force shares: the slabs of the neighbour list (even slabs, then
// odd slabs, so threads add forces without atomics and the sum order is the same for any
// thread count), the minimum image for pairs that need it, and a branch-free compaction of each
// row to the pairs inside their cutoff. A pair force supplies only a kernel:
//
//   struct Kernel {
//     struct Row { ... };                                  // what pass 2 needs of particle i
//     Row row(uint32_t i) const;
//     double cutoff2(const Row&, uint32_t j) const;        // squared cutoff of pair (i, j)
//     // the magnitude of the force on i along e_ij = r_ij / r (positive: repulsive); adds the
//     // pair's potential energy to `energy`
//     double force(const Row&, uint32_t j, double r, double inverseR, double dx, double dy,
//                  double dz, double& energy) const;
//   };
//
// and the loop adds f e_ij to i, -f e_ij to j, f r to the virial. A kernel whose force acts
// between a few species only may also supply `bool skip(const Row&) const`: true for a row
// whose particle has no partner at all, which the loop then passes over (its pairs are stored
// once, so a skipped row's pairs are all inactive ones).
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/forces/force.hpp"
#include "core/system/box.hpp"
#include "core/system/neighbor_list.hpp"
#include "core/system/particles.hpp"

namespace hemo::forces {

template <typename K, typename = void>
struct SkipsRows : std::false_type {};
template <typename K>
struct SkipsRows<
    K, std::void_t<decltype(std::declval<const K&>().skip(std::declval<const typename K::Row&>()))>>
    : std::true_type {};

template <typename Kernel>
void forEachPairInRange(ForceContext& ctx, const Kernel& kernel, std::vector<double>& slabEnergy,
                        std::vector<double>& slabVirial) {
  const auto& slabs = ctx.neighbors.slabs();
  const int slabCount = static_cast<int>(slabs.size());
  slabEnergy.assign(slabCount, 0);
  slabVirial.assign(slabCount, 0);
  const system::Box& box = ctx.box;
  const double* pos = ctx.particles.pos.data();
  double* force = ctx.particles.force.data();
  const double Lx = box.length(0), Ly = box.length(1), Lz = box.length(2);
  const double ix = box.inversePeriod(0), iy = box.inversePeriod(1), iz = box.inversePeriod(2);
  const uint32_t maxRow = ctx.neighbors.maxRow();
  constexpr uint32_t kFlag = system::NeighborList::kMinimumImage;
  constexpr uint32_t kMask = system::NeighborList::kIndexMask;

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
          const typename Kernel::Row row = kernel.row(i);
          if constexpr (SkipsRows<Kernel>::value) {
            if (kernel.skip(row)) continue;
          }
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
            m += (r2 < kernel.cutoff2(row, j));
          }
          // pass 2: the kernel's force on the pairs in range
          double fxi = 0, fyi = 0, fzi = 0;
          for (uint32_t q = 0; q < m; ++q) {
            const uint32_t j = near[q];
            const double dx = nearD[4 * q], dy = nearD[4 * q + 1], dz = nearD[4 * q + 2];
            const double r = std::sqrt(nearD[4 * q + 3]), inverseR = 1 / r;
            const double f = kernel.force(row, j, r, inverseR, dx, dy, dz, energy);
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
        slabEnergy[s] = energy;
        slabVirial[s] = virial;
      }
    }
  }
  for (int s = 0; s < slabCount; ++s) {
    ctx.energy += slabEnergy[s];
    ctx.virial += slabVirial[s];
  }
}

}  // namespace hemo::forces
