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
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/base/parallel_failure.hpp"
#include "core/forces/force.hpp"
#include "core/system/box.hpp"
#include "core/system/contiguous_runs.hpp"
#include "core/system/neighbor_list.hpp"
#include "core/system/particles.hpp"

namespace hemo::forces {

// A kernel may also compute the magnitudes of a long row in one call, in a loop the compiler
// vectorises (the loop uses it for rows of at least kBatchFrom pairs in range):
//
//   static constexpr bool kBatch = true;
//   // for q < m: f[q] (as force() returns it), r[q], fr[q] = f[q] * (1 / r[q]) and energy[q]
//   // (the pair's potential energy)
//   void batch(const Row&, const uint32_t* j, const double* dx, const double* dy,
//              const double* dz, const double* r2, uint32_t m, double* f, double* r,
//              double* fr, double* energy) const;
//
// and the loop then adds them up pair by pair, in the same order as with force(). A kernel that
// can batch only some rows also supplies `bool batches(const Row&) const`; the other rows go pair
// by pair through force(). With the same
// operations in both the forces are the same to the last bit (the DPD kernel writes out the
// force's fused multiply-adds, where the two loops' compilations fused differently; the
// relative velocity's dot product is left to the compiler, which fuses it alike in both; the
// uniform fluids' fingerprint, fingerprint_fluid.lua, is the same as before the batches); the
// energy's sum may differ in the last bits.
template <typename K, typename = void>
struct BatchesRows : std::false_type {};
template <typename K>
struct BatchesRows<K, std::void_t<decltype(K::kBatch)>> : std::bool_constant<K::kBatch> {};
constexpr uint32_t kBatchFrom = 12;

template <typename K, typename = void>
struct ChoosesBatchedRows : std::false_type {};
template <typename K>
struct ChoosesBatchedRows<K, std::void_t<decltype(std::declval<const K&>().batches(
                                 std::declval<const typename K::Row&>()))>> : std::true_type {};
template <typename K>
bool batchesRow(const K& kernel, const typename K::Row& row) {
  if constexpr (ChoosesBatchedRows<K>::value)
    return kernel.batches(row);
  else
    return true;
}

template <typename K, typename = void>
struct SkipsRows : std::false_type {};
template <typename K>
struct SkipsRows<
    K, std::void_t<decltype(std::declval<const K&>().skip(std::declval<const typename K::Row&>()))>>
    : std::true_type {};

// Seconds on a steady clock.
inline double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The slabs of one phase (every other slab from `phase`) in contiguous runs of about equal work,
// one run per thread: thread t takes slabs first[t], first[t] + 2, ... below last[t]. The work of
// a slab is the time it took in the last loop over the same slabs (`seconds`), else its listed
// pairs and a few for each row. Contiguous runs keep a thread on the same part of the box in both
// phases and near the particles that the integrator's static split by index gives it, so the
// forces stay in the cache of the core that uses them next. Which thread computes a slab does not
// change the result: the slabs of a phase write to different particles.
inline void phaseRuns(const std::vector<system::NeighborList::Slab>& slabs, int phase, int threads,
                      const std::vector<double>& seconds, std::vector<int>& first,
                      std::vector<int>& last) {
  const int count = static_cast<int>(slabs.size());
  const bool timed = seconds.size() == slabs.size();
  std::vector<double> work;
  for (int s = phase; s < count; s += 2)
    work.push_back(timed
                       ? seconds[s]
                       : double(slabs[s].neighbors.size()) + 4.0 * (slabs[s].end - slabs[s].begin));
  system::contiguousRuns(work, threads, first, last);
  // from the phase's q-th slab to slab numbers
  for (int t = 0; t < threads; ++t) {
    first[t] = phase + 2 * first[t];
    last[t] = phase + 2 * last[t];
  }
}

// The loop over the pairs of `slabs` (the neighbour list's, or a ShortPairList's): rows of at
// most maxRow entries. slabSeconds holds the time each slab took, for the next loop's split.
template <typename Kernel>
void forEachPairInSlabs(ForceContext& ctx, const Kernel& kernel,
                        const std::vector<system::NeighborList::Slab>& slabs, uint32_t maxRow,
                        std::vector<double>& slabEnergy, std::vector<double>& slabVirial,
                        std::vector<double>& slabSeconds) {
  const int slabCount = static_cast<int>(slabs.size());
  slabEnergy.assign(slabCount, 0);
  slabVirial.assign(slabCount, 0);
  std::vector<int> runFirst[2], runLast[2];
  for (int phase = 0; phase < 2; ++phase)
    phaseRuns(slabs, phase, std::max(1, ctx.threads), slabSeconds, runFirst[phase], runLast[phase]);
  slabSeconds.assign(slabCount, 0);
  const system::Box& box = ctx.box;
  const double* pos = ctx.particles.pos.data();
  double* force = ctx.particles.force.data();
  const double Lx = box.length(0), Ly = box.length(1), Lz = box.length(2);
  const double ix = box.inversePeriod(0), iy = box.inversePeriod(1), iz = box.inversePeriod(2);
  constexpr uint32_t kFlag = system::NeighborList::kMinimumImage;
  constexpr uint32_t kMask = system::NeighborList::kIndexMask;

  // the scratch is allocated before the phases: an allocation that fails is carried out of the
  // region (an exception may not leave it), and the thread keeps to the barriers without work
  ParallelFailure failure;
#pragma omp parallel num_threads(ctx.threads)
  {
    // per-thread scratch: the row's pairs within their cutoff, their distance vectors and
    // squared distances, and for a kernel that batches, their magnitudes
    const size_t width = maxRow + 8;  // room to pad a row to a multiple of 8
    std::vector<uint32_t> near;
    std::vector<double> scratch;
    int thread = 0;
#ifdef _OPENMP
    thread = omp_get_thread_num();
    const int team = omp_get_num_threads();
#else
    const int team = 1;
#endif
    // this thread's slabs of each phase (in a team smaller than asked for, thread t takes the
    // runs of t, t + team, ...)
    std::vector<int> mine[2];
    bool ready = false;  // a thread whose allocation failed does no work
    failure.run([&] {
      near.resize(width);
      scratch.resize((BatchesRows<Kernel>::value ? 8 : 4) * width);
      for (int phase = 0; phase < 2; ++phase)
        for (int owner = thread; owner < std::max(1, ctx.threads); owner += team)
          for (int s = runFirst[phase][owner]; s < runLast[phase][owner]; s += 2)
            mine[phase].push_back(s);
      ready = true;
    });
    if (!ready) {
      mine[0].clear();
      mine[1].clear();
    }
    double* nearX = scratch.data();
    double* nearY = nearX + width;
    double* nearZ = nearY + width;
    double* nearR2 = nearZ + width;
    for (int phase = 0; phase < 2; ++phase) {
      for (int s : mine[phase]) {
        const double started = wallSeconds();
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
            nearX[m] = dx;
            nearY[m] = dy;
            nearZ[m] = dz;
            nearR2[m] = r2;
            m += (r2 < kernel.cutoff2(row, j));
          }
          // pass 2: the kernel's force on the pairs in range; each pair adds f e_ij to i,
          // -f e_ij to j and f r to the virial (fr = f / r as f * (1 / r))
          double fxi = 0, fyi = 0, fzi = 0;
          auto add = [&](uint32_t q, double f, double r, double fr) {
            const uint32_t j = near[q];
            virial += f * r;
            const double fx = fr * nearX[q], fy = fr * nearY[q], fz = fr * nearZ[q];
            fxi += fx;
            fyi += fy;
            fzi += fz;
            force[3 * j] -= fx;
            force[3 * j + 1] -= fy;
            force[3 * j + 2] -= fz;
          };
          if constexpr (BatchesRows<Kernel>::value) {
            if (m >= kBatchFrom && batchesRow(kernel, row)) {
              double* const f = nearR2 + width;
              double* const r = f + width;
              double* const fr = r + width;
              double* const e = fr + width;
              // padded to whole vectors of 8 with copies of the first pair, never summed
              const uint32_t padded = (m + 7) & ~7u;
              for (uint32_t q = m; q < padded; ++q) {
                near[q] = near[0];
                nearX[q] = nearX[0];
                nearY[q] = nearY[0];
                nearZ[q] = nearZ[0];
                nearR2[q] = nearR2[0];
              }
              kernel.batch(row, near.data(), nearX, nearY, nearZ, nearR2, padded, f, r, fr, e);
              for (uint32_t q = 0; q < m; ++q) {
                energy += e[q];
                add(q, f[q], r[q], fr[q]);
              }
              m = 0;  // done: the loop below has nothing left
            }
          }
          for (uint32_t q = 0; q < m; ++q) {
            const double r = std::sqrt(nearR2[q]), inverseR = 1 / r;
            const double f =
                kernel.force(row, near[q], r, inverseR, nearX[q], nearY[q], nearZ[q], energy);
            add(q, f, r, f * inverseR);
          }
          force[3 * i] += fxi;
          force[3 * i + 1] += fyi;
          force[3 * i + 2] += fzi;
        }
        slabEnergy[s] = energy;
        slabVirial[s] = virial;
        slabSeconds[s] = wallSeconds() - started;
      }
#pragma omp barrier
    }
  }
  failure.rethrow();
  for (int s = 0; s < slabCount; ++s) {
    ctx.energy += slabEnergy[s];
    ctx.virial += slabVirial[s];
  }
}

template <typename Kernel>
void forEachPairInRange(ForceContext& ctx, const Kernel& kernel, std::vector<double>& slabEnergy,
                        std::vector<double>& slabVirial, std::vector<double>& slabSeconds) {
  forEachPairInSlabs(ctx, kernel, ctx.neighbors.slabs(), ctx.neighbors.maxRow(), slabEnergy,
                     slabVirial, slabSeconds);
}

// A pair force's own shorter list, for a force whose reach is much shorter than the list's
// cutoff or whose pairs are few among the listed ones (the contact force: membrane pairs within
// 0.5 um, in a list of all pairs within 1.5 um plus the skin). It keeps the list's pairs that
// the kernel may reach before the next rebuild: those that were closer than the pair's cutoff
// plus the skin where the list saw the particles (no particle moves further than half the skin
// from there before a rebuild, so a pair closes in by less than the skin). Rows, slabs and the
// order of the pairs within a row are the list's, so the forces are summed in the same order,
// to the last bit, as a loop over the whole list. `update` builds it again after each rebuild of
// the list and when the force's coefficients changed (a new `version`).
class ShortPairList {
 public:
  template <typename Kernel>
  void update(const ForceContext& ctx, const Kernel& kernel, uint64_t version) {
    const system::NeighborList& list = ctx.neighbors;
    if (&list == list_ && list.buildCount() == builtFor_ && version == version_) return;
    const auto& whole = list.slabs();
    const float* ref = list.reference().data();
    const system::Box& box = ctx.box;
    const double Lx = box.length(0), Ly = box.length(1), Lz = box.length(2);
    const double ix = box.inversePeriod(0), iy = box.inversePeriod(1), iz = box.inversePeriod(2);
    // the reference positions are floats: a hair for their rounding
    const double hair = 1e-6 * (std::max({Lx, Ly, Lz}) + list.cutoff() + list.skin());
    const double reach = list.skin() + hair;
    constexpr uint32_t kFlag = system::NeighborList::kMinimumImage;
    constexpr uint32_t kMask = system::NeighborList::kIndexMask;
    slabs_.resize(whole.size());
    std::vector<uint32_t> longest(whole.size(), 0);
    ParallelFailure failure;  // (the short rows grow)
#pragma omp parallel for schedule(dynamic, 1) num_threads(ctx.threads)
    for (size_t s = 0; s < whole.size(); ++s)
      failure.run([&] {
        const system::NeighborList::Slab& from = whole[s];
        system::NeighborList::Slab& to = slabs_[s];
        to.begin = from.begin;
        to.end = from.end;
        to.rowStart.assign(from.end - from.begin + 1, 0);
        to.neighbors.clear();
        for (uint32_t i = from.begin; i < from.end; ++i) {
          const typename Kernel::Row row = kernel.row(i);
          bool visit = true;
          if constexpr (SkipsRows<Kernel>::value) visit = !kernel.skip(row);
          if (visit) {
            const double xi = ref[3 * i], yi = ref[3 * i + 1], zi = ref[3 * i + 2];
            for (uint32_t k = from.rowStart[i - from.begin]; k < from.rowStart[i - from.begin + 1];
                 ++k) {
              const uint32_t entry = from.neighbors[k], j = entry & kMask;
              const double c2 = kernel.cutoff2(row, j);
              if (!(c2 > 0)) continue;
              double dx = xi - ref[3 * j], dy = yi - ref[3 * j + 1], dz = zi - ref[3 * j + 2];
              if (entry & kFlag) {
                dx -= Lx * std::rint(dx * ix);
                dy -= Ly * std::rint(dy * iy);
                dz -= Lz * std::rint(dz * iz);
              }
              const double keep = std::sqrt(c2) + reach;
              if (dx * dx + dy * dy + dz * dz < keep * keep) to.neighbors.push_back(entry);
            }
          }
          to.rowStart[i - from.begin + 1] = static_cast<uint32_t>(to.neighbors.size());
          longest[s] =
              std::max(longest[s], to.rowStart[i - from.begin + 1] - to.rowStart[i - from.begin]);
        }
      });
    failure.rethrow();  // (the list is made afresh at the next call: builtFor_ is not set)
    maxRow_ = longest.empty() ? 0 : *std::max_element(longest.begin(), longest.end());
    list_ = &list;
    builtFor_ = list.buildCount();
    version_ = version;
    ++updates_;
  }
  // how many times the short list was made: a change tells a force that its rows changed
  uint64_t updates() const {
    return updates_;
  }
  const std::vector<system::NeighborList::Slab>& slabs() const {
    return slabs_;
  }
  uint32_t maxRow() const {
    return maxRow_;
  }
  size_t pairCount() const {
    size_t n = 0;
    for (const auto& s : slabs_) n += s.neighbors.size();
    return n;
  }

 private:
  const system::NeighborList* list_ = nullptr;
  long long builtFor_ = -1;
  uint64_t version_ = 0;
  uint32_t maxRow_ = 0;
  uint64_t updates_ = 0;
  std::vector<system::NeighborList::Slab> slabs_;
};

}  // namespace hemo::forces
