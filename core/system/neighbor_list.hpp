#pragma once
// Cell-list neighbour search with a Verlet skin. At each build the particles are re-sorted by
// cell (locality), and every pair closer than cutoff + skin is stored once (a half list). With
// AVX-512 the distances are tested in floats, 16 at a time, so the list may also hold pairs up
// to 1e-6 (longest box side + cutoff + skin) beyond: they stay beyond every cutoff until the
// next build, and the force loops test each pair's own cutoff.
// Particles of skipped (frozen) species come after the others within each cell, so their
// search covers only the unfrozen part of the neighbouring cells.
//
// Pairs are grouped in slabs of cell planes along the axis with the most cells. A pair is
// stored with the slab of its lower plane (mod the periodic wrap), so a slab's pairs touch only
// its own particles and those of the next slab. Processing even slabs, then odd slabs, lets
// threads add forces without atomics or private buffers, and since the slabs depend only on
// the box, the summation order (and so the trajectory) is the same for any thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "core/system/box.hpp"
#include "core/system/particles.hpp"

namespace hemo::system {

class NeighborList {
 public:
  // Entries are particle indices; this bit marks a pair found through a periodic wrap (or in a
  // box too small to tell images apart), which needs the minimum image in force loops.
  static constexpr uint32_t kMinimumImage = 0x80000000u;
  static constexpr uint32_t kIndexMask = 0x7fffffffu;

  struct Slab {
    uint32_t begin = 0, end = 0;     // particle index range
    std::vector<uint32_t> rowStart;  // (end - begin + 1) offsets into neighbors
    std::vector<uint32_t> neighbors;
  };

  // Wraps positions into the box, re-sorts particles by cell and builds the list. Throws if a
  // periodic axis is shorter than twice the cutoff (the nearest image would not be unique).
  // With skipBoth (a flag per species), pairs of two flagged particles are left out (frozen
  // wall particles never act on each other). With forcesStale the re-sort leaves the forces
  // unspecified (Particles::permute): for a build just before the forces are computed again.
  void build(const Box& box, Particles& particles, double cutoff, double skin, int threads,
             const std::vector<uint8_t>* skipBoth = nullptr, bool forcesStale = false);
  // The species flags of the last build's skipBoth (empty: none).
  const std::vector<uint8_t>& skippedSpecies() const { return skipped_; }

  // True when some particle moved more than skin/2 since the last build (or never built).
  bool needsRebuild(const Particles& particles) const;
  // Squared displacement beyond which a rebuild is due (used by the integrator's own check).
  double rebuildThreshold2() const { return threshold2_; }
  const std::vector<float>& reference() const { return reference_; }

  bool built() const { return built_; }
  void invalidate() { built_ = false; }
  // Marks a list that was invalidated but not rebuilt since as built again (an undone step puts
  // the particles back where this list saw them).
  void revalidate() { built_ = true; }
  // The last build's re-sort: new index k took old index lastOrder()[k]. resorted(): whether the
  // last build, finished or not (an error after its re-sort), re-sorted the particles.
  const std::vector<uint32_t>& lastOrder() const { return order_; }
  bool resorted() const { return resorted_; }
  double cutoff() const { return cutoff_; }
  double skin() const { return skin_; }
  const std::vector<Slab>& slabs() const { return slabs_; }
  size_t pairCount() const;
  long long buildCount() const { return builds_; }
  const std::array<int, 3>& cellsPerAxis() const { return cells_; }
  // The longest row of the list (for scratch buffers in force loops).
  uint32_t maxRow() const { return maxRow_; }
  size_t memoryBytes() const;

  // Calls f(i, j) for every stored pair, sequentially (for tests and analysis).
  template <typename F>
  void forEachPair(F&& f) const {
    for (const Slab& s : slabs_)
      for (uint32_t i = s.begin; i < s.end; ++i)
        for (uint32_t k = s.rowStart[i - s.begin]; k < s.rowStart[i - s.begin + 1]; ++k)
          f(i, s.neighbors[k] & kIndexMask);
  }

 private:
  double cutoff_ = 0, skin_ = 0, threshold2_ = 0;
  bool built_ = false;
  bool resorted_ = false;
  long long builds_ = 0;
  uint32_t maxRow_ = 0;
  std::array<int, 3> cells_{1, 1, 1};
  std::vector<Slab> slabs_;
  std::vector<uint8_t> skipped_;
  // one neighbour cell of a cell: its index, whether it lies in the same slab, the periodic
  // shift of its image and the minimum-image flag of its pairs
  struct NeighbourCell {
    size_t cell;
    bool same;
    uint32_t flag;
    double shift[3];
  };
  // Wraps the positions, bins them in cells and re-sorts the particles by cell.
  void sortByCell(const Box& box, Particles& p, int threads, const std::vector<uint8_t>* skipBoth,
                  bool forcesStale);
  // The distinct neighbour cells of cell (pa, pb, pc) that slab s owns pairs with; returns the count.
  int neighbourCells(const Box& box, int s, int pa, int pb, int pc, NeighbourCell* out) const;
  // Lists the pairs of slab s; returns its longest row.
  uint32_t buildSlab(int s, const Box& box, const Particles& p);
  // a cell's particles, and the end of its unflagged ones
  uint32_t cellBegin(size_t c) const { return binStart_[c * stride_]; }
  uint32_t cellEnd(size_t c) const { return binStart_[(c + 1) * stride_]; }
  uint32_t unflaggedEnd(size_t c) const { return binStart_[c * stride_ + stride_ - 1]; }

  std::array<int, 3> axes_{2, 0, 1};  // the slab axis, then the other two
  size_t stride_ = 1;                 // bins per cell (2 with skipBoth)
  std::vector<int> slabOfPlane_;
  std::vector<float> reference_;  // 3N positions at the last build
  std::vector<uint32_t> binStart_;  // by cell (and, with skipBoth, unflagged/flagged part)
  std::vector<uint32_t> order_;
};

}  // namespace hemo::system
