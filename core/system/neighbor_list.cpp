#include "core/system/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/base/parallel_failure.hpp"
#include "core/system/contiguous_runs.hpp"
#include "core/system/float_search.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace hemo::system {

namespace {
// The distinct neighbour offsets along one axis of n cells (no cell visited twice).
struct Offsets {
  int value[3];
  int count;
  const int* begin() const { return value; }
  const int* end() const { return value + count; }
};
Offsets axisOffsets(int n, bool periodic) {
  if (n == 1) return {{0, 0, 0}, 1};
  if (n == 2 && periodic) return {{0, 1, 0}, 2};
  return {{-1, 0, 1}, 3};
}

}  // namespace

void NeighborList::build(const Box& box, Particles& p, double cutoff, double skin, int threads,
                         const std::vector<uint8_t>* skipBoth, bool forcesStale) {
  const char* axisName = "xyz";
  built_ = resorted_ = false;
  if (!(cutoff > 0)) fail("neighbour list: cutoff must be positive, got ", cutoff);
  if (skin < 0) fail("neighbour list: skin must not be negative, got ", skin);
  for (int a = 0; a < 3; ++a)
    if (box.periodic(a) && box.length(a) < 2 * cutoff)
      fail("box length ", box.length(a), " along ", axisName[a],
           " is shorter than twice the interaction cutoff ", cutoff,
           " on a periodic axis: make the box at least ", 2 * cutoff, " long there");
  cutoff_ = cutoff;
  skin_ = skin;
  threshold2_ = 0.25 * skin * skin * (1 - 1e-4);
  const size_t n = p.size();
  sortByCell(box, p, threads, skipBoth, forcesStale);
  // slabs: one plane each, an even count (the last takes two planes when nA is 3)
  const int nA = cells_[axes_[0]], nB = cells_[axes_[1]], nC = cells_[axes_[2]];
  const int slabCount = (nA == 1) ? 1 : (nA % 2 == 0 ? nA : nA - 1);
  slabOfPlane_.resize(nA);
  for (int plane = 0; plane < nA; ++plane) slabOfPlane_[plane] = std::min(plane, slabCount - 1);
  slabs_.resize(slabCount);
  for (int s = 0; s < slabCount; ++s) {
    int firstPlane = s, endPlane = (s == slabCount - 1) ? nA : s + 1;
    slabs_[s].begin = cellBegin(size_t(firstPlane) * nB * nC);
    slabs_[s].end = cellBegin(size_t(endPlane) * nB * nC);
  }
  // the reference positions first: the search's first test reads them
  reference_.resize(3 * n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (size_t k = 0; k < 3 * n; ++k) reference_[k] = static_cast<float>(p.pos[k]);
  maxRow_ = 0;
  uint32_t maxRow = 0;
  // each thread builds a contiguous run of slabs, balanced by the pairs each held at the last
  // build and its rows: the pair loops give each thread contiguous runs too, so a thread mostly
  // builds the rows it reads next (which thread builds a slab does not change the list)
  std::vector<double> work(slabCount);
  for (int s = 0; s < slabCount; ++s)
    work[s] = double(slabs_[s].neighbors.size()) + 4.0 * (slabs_[s].end - slabs_[s].begin);
  std::vector<int> first, last;
  contiguousRuns(work, std::max(1, threads), first, last);
  ParallelFailure failure;  // (the slabs' growth allocates)
#pragma omp parallel num_threads(threads) reduction(max : maxRow)
  {
#ifdef _OPENMP
    const int thread = omp_get_thread_num(), team = omp_get_num_threads();
#else
    const int thread = 0, team = 1;
#endif
    // in a team smaller than asked for, thread t takes the runs of t, t + team, ...
    failure.run([&] {
      for (int owner = thread; owner < std::max(1, threads); owner += team)
        for (int s = first[owner]; s < last[owner]; ++s)
          maxRow = std::max(maxRow, buildSlab(s, box, p));
    });
  }
  failure.rethrow();
  maxRow_ = maxRow;
  built_ = true;
  ++builds_;
}

void NeighborList::sortByCell(const Box& box, Particles& p, int threads,
                              const std::vector<uint8_t>* skipBoth, bool forcesStale) {
  const double reach = cutoff_ + skin_;
  const size_t n = p.size();
  // wrap into the box (the integrator lets positions drift out between builds)
#pragma omp parallel for schedule(static) num_threads(threads)
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) box.wrap(a, p.pos[3 * i + a], p.image[3 * i + a]);

  // cells of at least `reach` per axis; the slab axis is the one with the most cells
  std::array<double, 3> inverseCell;
  for (int a = 0; a < 3; ++a) {
    cells_[a] = std::max(1, static_cast<int>(std::floor(box.length(a) / reach)));
    inverseCell[a] = cells_[a] / box.length(a);
  }
  int axisA = 2;
  for (int a : {1, 0})
    if (cells_[a] > cells_[axisA]) axisA = a;
  // an even number of planes along the slab axis: one slab each, and the even and odd phases
  // of the force loops hold as many planes (an odd count would give the last slab two planes,
  // and the phase that holds it more work than the threads can share evenly). From 8 planes
  // on, a multiple of 4: each phase's slabs then split evenly between two threads (5 slabs a
  // phase went 3 and 2, and the pair loop ran at 0.83 of an even split). The count does not
  // depend on the thread count, so neither does the trajectory.
  const int planes = cells_[axisA];
  const int used = planes >= 8 ? planes - planes % 4 : planes >= 5 ? planes - planes % 2 : planes;
  if (used != planes) {
    cells_[axisA] = used;
    inverseCell[axisA] = cells_[axisA] / box.length(axisA);
  }
  const int axisB = (axisA + 1) % 3, axisC = (axisA + 2) % 3;
  axes_ = {axisA, axisB, axisC};
  const int nB = cells_[axisB], nC = cells_[axisC];
  const size_t cellCount = size_t(cells_[axisA]) * nB * nC;
  auto cellCoord = [&](size_t i, int a) {
    return Box::cellIndex(p.pos[3 * i + a], inverseCell[a], cells_[a]);
  };

  // counting sort by cell (stable, so the order is a pure function of the previous one). With
  // skipBoth, each cell keeps its flagged (frozen) particles after the others, so a frozen
  // particle's search can stop at the end of each cell's unflagged part.
  if (skipBoth)
    skipped_ = *skipBoth;
  else
    skipped_.clear();
  const uint8_t* skip = skipped_.empty() ? nullptr : skipped_.data();
  const uint8_t* species = p.species.data();
  // over several MPI ranks, the particles outside this rank's box (ghosts, and vertices of cells
  // owned here that lie in another box) are flagged too: no pair of two of them is listed here
  const uint8_t* ghost = p.outside.empty() ? nullptr : p.outside.data();
  stride_ = (skip || ghost) ? 2 : 1;
  const size_t stride = stride_;
  std::vector<uint32_t> binOf(n);
  binStart_.assign(cellCount * stride + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (size_t i = 0; i < n; ++i)
    binOf[i] = static_cast<uint32_t>(
        ((size_t(cellCoord(i, axisA)) * nB + cellCoord(i, axisB)) * nC + cellCoord(i, axisC)) *
            stride +
        ((skip && skip[species[i]]) || (ghost && ghost[i]) ? 1 : 0));
  for (size_t i = 0; i < n; ++i) ++binStart_[size_t(binOf[i]) + 1];
  for (size_t b = 0; b < cellCount * stride; ++b) binStart_[b + 1] += binStart_[b];
  order_.resize(n);
  {
    std::vector<uint32_t> fill(binStart_.begin(), binStart_.end() - 1);
    for (size_t i = 0; i < n; ++i) order_[fill[binOf[i]]++] = static_cast<uint32_t>(i);
  }
  std::vector<uint32_t>().swap(binOf);
  p.permute(order_, threads, forcesStale);
  resorted_ = true;
}

int NeighborList::neighbourCells(const Box& box, int s, int pa, int pb, int pc,
                                 NeighbourCell* out) const {
  const int axisA = axes_[0], axisB = axes_[1], axisC = axes_[2];
  const int nA = cells_[axisA], nB = cells_[axisB], nC = cells_[axisC];
  const int slabCount = static_cast<int>(slabs_.size());
  // an axis with fewer than 3 cells on a periodic axis reaches a cell both directly and
  // through the wrap: pairs there always take the minimum image
  const bool small = (box.periodic(axisA) && nA < 3) || (box.periodic(axisB) && nB < 3) ||
                     (box.periodic(axisC) && nC < 3);
  int count = 0;
  for (int da : axisOffsets(nA, box.periodic(axisA))) {
    int qa = pa + da, wa = 0;
    if (qa < 0 || qa >= nA) {
      if (!box.periodic(axisA)) continue;
      wa = qa < 0 ? -1 : 1;
      qa -= wa * nA;
    }
    const int sj = slabOfPlane_[qa];
    const bool same = sj == s;
    if (!same && !(slabCount == 2 ? s == 0 : sj == (s + 1) % slabCount)) continue;
    for (int db : axisOffsets(nB, box.periodic(axisB))) {
      int qb = pb + db, wb = 0;
      if (qb < 0 || qb >= nB) {
        if (!box.periodic(axisB)) continue;
        wb = qb < 0 ? -1 : 1;
        qb -= wb * nB;
      }
      for (int dc : axisOffsets(nC, box.periodic(axisC))) {
        int qc = pc + dc, wc = 0;
        if (qc < 0 || qc >= nC) {
          if (!box.periodic(axisC)) continue;
          wc = qc < 0 ? -1 : 1;
          qc -= wc * nC;
        }
        NeighbourCell& nb = out[count++];
        nb.cell = (size_t(qa) * nB + qb) * nC + qc;
        nb.same = same;
        nb.flag = (wa || wb || wc || small) ? kMinimumImage : 0;
        double shift[3] = {0, 0, 0};
        shift[axisA] = wa * box.length(axisA);
        shift[axisB] = wb * box.length(axisB);
        shift[axisC] = wc * box.length(axisC);
        for (int a = 0; a < 3; ++a) nb.shift[a] = shift[a];
      }
    }
  }
  return count;
}

uint32_t NeighborList::buildSlab(int s, const Box& box, const Particles& p) {
  const int axisA = axes_[0], axisB = axes_[1], axisC = axes_[2];
  const int nA = cells_[axisA], nB = cells_[axisB], nC = cells_[axisC];
  const int slabCount = static_cast<int>(slabs_.size());
  const double reach = cutoff_ + skin_, reach2 = reach * reach;
  const size_t n = p.size();
  const double expectedPairs = double(n) * n / box.volume() * 4.18879 * reach2 * reach / 2;
  const bool smallBox = (box.periodic(axisA) && nA < 3) || (box.periodic(axisB) && nB < 3) ||
                        (box.periodic(axisC) && nC < 3);
  const bool flagged = stride_ == 2;  // frozen particles or ghosts after the others in a cell
  // (over several ranks: outside this rank's box, domain.hpp)
  const uint8_t* ghost = p.outside.empty() ? nullptr : p.outside.data();
  const uint32_t* id = p.id.data();
  const uint8_t* skip = skipped_.empty() ? nullptr : skipped_.data();  // frozen species
  const uint8_t* species = p.species.data();
#if defined(__AVX512F__)
  // the test in floats keeps every pair within the reach, and some a hair beyond (a float
  // position is off by at most half an ulp of the box's largest coordinate): those stay beyond
  // every cutoff until the next build, so the forces are the same as with an exact list
  const double longest = std::max({box.length(0), box.length(1), box.length(2)});
  const double loose = reach + 1e-6 * (longest + reach);
  const float loose2 = static_cast<float>(loose * loose);
  const float* ref = reference_.data();
#endif
  uint32_t maxRow = 0;
  Slab& slab = slabs_[s];
  slab.rowStart.assign(slab.end - slab.begin + 1, 0);
  size_t used = 0;
  int firstPlane = s, endPlane = (s == slabCount - 1) ? nA : s + 1;
  // the mean density's count and 3% (a slab of 20,000 particles varies by well under 1%; one
  // that holds more grows by a quarter below, once), never more than every pair of the slab's
  // particles with all
  const double slabPairs = std::min(expectedPairs * (endPlane - firstPlane) / nA * 1.03,
                                    double(slab.end - slab.begin) * double(n));
  slab.neighbors.reserve(static_cast<size_t>(slabPairs) + 64);
  // room for `extra` more entries and 16 beyond (the vector stores write whole registers)
  auto room = [&](size_t extra) {
    if (slab.neighbors.size() < used + extra + 16) {
      // use the reserved capacity first, then grow by a quarter (memory per particle)
      size_t need = used + extra + 64;
      if (need > slab.neighbors.capacity())
        slab.neighbors.reserve(std::max(need, slab.neighbors.capacity() * 5 / 4));
      slab.neighbors.resize(slab.neighbors.capacity());
    }
  };
  // Appends the pairs of i with the particles [jBegin, jEnd) of one neighbour cell, or of a run
  // of consecutive cells with the same image shift, in index order
  auto appendPairs = [&](uint32_t i, uint32_t jBegin, uint32_t jEnd, const NeighbourCell& cell) {
    if (jBegin >= jEnd) return;
    room(jEnd - jBegin);
    uint32_t* out = slab.neighbors.data();
    const double xi = p.pos[3 * i], yi = p.pos[3 * i + 1], zi = p.pos[3 * i + 2];
    const uint32_t flag = cell.flag;
    if (smallBox) {
      // one cell stands for several images: take the nearest
      for (uint32_t j = jBegin; j < jEnd; ++j) {
        const double dx = box.minimumImage(0, p.pos[3 * j] - xi),
                     dy = box.minimumImage(1, p.pos[3 * j + 1] - yi),
                     dz = box.minimumImage(2, p.pos[3 * j + 2] - zi);
        out[used] = j | flag;
        used += (dx * dx + dy * dy + dz * dz < reach2);
      }
      return;
    }
    // positions are wrapped here, so the image is the cell's shift: no rounding
    const double sx = cell.shift[0] - xi, sy = cell.shift[1] - yi, sz = cell.shift[2] - zi;
#if defined(__AVX512F__)
    used = appendNearInFloats(ref, jBegin, jEnd, static_cast<float>(sx), static_cast<float>(sy),
                              static_cast<float>(sz), loose2, flag, out, used);
#else
    for (uint32_t j = jBegin; j < jEnd; ++j) {
      const double dx = p.pos[3 * j] + sx, dy = p.pos[3 * j + 1] + sy, dz = p.pos[3 * j + 2] + sz;
      out[used] = j | flag;
      used += (dx * dx + dy * dy + dz * dz < reach2);
    }
#endif
  };
  // the neighbour cells of the cell at hand, and their runs
  NeighbourCell nb[27];
  int nbCount = 0, runFirst[27], runLast[27], runCount = 0;
  // With AVX-512, a cell's particles (the unflagged ones) are searched in blocks of up to 16,
  // each chunk of candidates loaded once for the block: rows of the block's particles, copied
  // to the list one by one in order (the same entries as one particle at a time)
  [[maybe_unused]] uint32_t blockFirst = 0, blockCount = 0;
#if defined(__AVX512F__)
  std::vector<uint32_t> blockRows;
  size_t blockFill[16];
  size_t blockWidth = 0;
  auto searchBlock = [&](uint32_t i0, uint32_t count) {
    size_t candidates = 0;
    for (int r = 0; r < runCount; ++r)
      candidates += cellEnd(nb[runLast[r]].cell) - cellBegin(nb[runFirst[r]].cell);
    blockWidth = candidates + 16;
    if (blockRows.size() < count * blockWidth) blockRows.resize(count * blockWidth);
    std::fill(blockFill, blockFill + count, size_t(0));
    float sx[16], sy[16], sz[16];
    for (int r = 0; r < runCount; ++r) {
      const NeighbourCell& first = nb[runFirst[r]];
      const uint32_t jBegin = cellBegin(first.cell), jEnd = cellEnd(nb[runLast[r]].cell);
      if (jBegin >= jEnd) continue;
      for (uint32_t k = 0; k < count; ++k) {
        const size_t i = i0 + k;
        sx[k] = static_cast<float>(first.shift[0] - p.pos[3 * i]);
        sy[k] = static_cast<float>(first.shift[1] - p.pos[3 * i + 1]);
        sz[k] = static_cast<float>(first.shift[2] - p.pos[3 * i + 2]);
      }
      // (in the same slab, the pairs with j > i only: each pair once)
      appendNearInFloatsBlock(ref, jBegin, jEnd, sx, sy, sz, count, i0, first.same, loose2,
                              first.flag, blockRows.data(), blockWidth, blockFill);
    }
    blockFirst = i0;
    blockCount = count;
  };
  // row i from its block (searched first when i is not in the last one), when the block search
  // applies; `end`: the end of the cell's unflagged particles
  auto fromBlock = [&](uint32_t i, uint32_t end) {
    if (smallBox) return false;
    if (i >= blockFirst + blockCount) searchBlock(i, std::min<uint32_t>(16, end - i));
    const uint32_t k = i - blockFirst;
    room(blockFill[k]);
    std::copy_n(blockRows.data() + k * blockWidth, blockFill[k], slab.neighbors.data() + used);
    used += blockFill[k];
    return true;
  };
#else
  auto fromBlock = [](uint32_t, uint32_t) { return false; };
#endif
  for (int pa = firstPlane; pa < endPlane; ++pa)
    for (int pb = 0; pb < nB; ++pb) {
      // the last cell of this row that had particles: a cell away from both ends of the last
      // axis has its neighbour cells, moved along it
      int lastPc = -1;
      auto inside = [nC](int q) { return nC >= 3 && q >= 1 && q <= nC - 2; };
      for (int pc = 0; pc < nC; ++pc) {
        const size_t c = (size_t(pa) * nB + pb) * nC + pc;
        if (cellBegin(c) == cellEnd(c)) continue;  // (over several ranks, most of the box)
        // the distinct neighbour cells of c that this slab owns pairs with
        if (inside(pc) && inside(lastPc))
          for (int q = 0; q < nbCount; ++q) nb[q].cell += size_t(pc - lastPc);
        else
          nbCount = neighbourCells(box, s, pa, pb, pc, nb);
        lastPc = pc;
        // runs of them that lie next to each other in memory (consecutive cells along the
        // last axis, with the same shift): their particles are one index range
        runCount = 0;
        for (int q = 0; q < nbCount; ++q) {
          const NeighbourCell& prev = nb[q > 0 ? q - 1 : 0];
          const bool joins = q > 0 && nb[q].cell == prev.cell + 1 && nb[q].same == prev.same &&
                             nb[q].flag == prev.flag && nb[q].shift[0] == prev.shift[0] &&
                             nb[q].shift[1] == prev.shift[1] && nb[q].shift[2] == prev.shift[2];
          if (joins) {
            runLast[runCount - 1] = q;
          } else {
            runFirst[runCount] = runLast[runCount] = q;
            ++runCount;
          }
        }
        const uint32_t frozenBegin = unflaggedEnd(c);
        blockFirst = cellBegin(c);
        blockCount = 0;
        for (uint32_t i = cellBegin(c); i < cellEnd(c); ++i) {
          const size_t rowBegin = used;
          if (flagged && i >= frozenBegin) {
            // a frozen particle pairs only with the unflagged particles of each cell
            for (int q = 0; q < nbCount; ++q) {
              const uint32_t jBegin =
                  nb[q].same ? std::max(cellBegin(nb[q].cell), i + 1) : cellBegin(nb[q].cell);
              appendPairs(i, jBegin, unflaggedEnd(nb[q].cell), nb[q]);
            }
          } else if (fromBlock(i, flagged ? frozenBegin : cellEnd(c))) {
            // (searched with the particles after it in its cell)
          } else {
            for (int r = 0; r < runCount; ++r) {
              const NeighbourCell& first = nb[runFirst[r]];
              const uint32_t jBegin =
                  first.same ? std::max(cellBegin(first.cell), i + 1) : cellBegin(first.cell);
              appendPairs(i, jBegin, cellEnd(nb[runLast[r]].cell), first);
            }
          }
          if (ghost) {
            // a pair of a particle in this rank's box and one outside it is listed on the rank
            // whose box holds the particle of the smaller id only (domain.hpp): the other rank
            // drops it here. A frozen one outside (a wall particle) is the exception: the rank
            // whose box holds it flags both it and the other and never lists the pair, so the
            // rank of the moving particle keeps it
            uint32_t* out = slab.neighbors.data();
            size_t kept = rowBegin;
            for (size_t e = rowBegin; e < used; ++e) {
              const uint32_t j = out[e] & kIndexMask;
              const bool keep =
                  ghost[i] == ghost[j] || (ghost[i] ? (skip && skip[species[i]]) || id[j] < id[i]
                                                    : (skip && skip[species[j]]) || id[i] < id[j]);
              out[kept] = out[e];
              kept += keep;
            }
            used = kept;
          }
          slab.rowStart[i - slab.begin + 1] = static_cast<uint32_t>(used);
          maxRow = std::max(maxRow, static_cast<uint32_t>(used - rowBegin));
        }
      }
    }
  slab.neighbors.resize(used);
  return maxRow;
}

bool NeighborList::needsRebuild(const Particles& p) const {
  if (!built_ || reference_.size() != p.pos.size()) return true;
  for (size_t i = 0; i < p.size(); ++i) {
    double dx = p.pos[3 * i] - reference_[3 * i], dy = p.pos[3 * i + 1] - reference_[3 * i + 1],
           dz = p.pos[3 * i + 2] - reference_[3 * i + 2];
    if (dx * dx + dy * dy + dz * dz > threshold2_) return true;
  }
  return false;
}

size_t NeighborList::pairCount() const {
  size_t total = 0;
  for (const Slab& s : slabs_) total += s.neighbors.size();
  return total;
}

size_t NeighborList::memoryBytes() const {
  size_t bytes =
      reference_.capacity() * sizeof(float) + binStart_.capacity() * 4 + order_.capacity() * 4;
  for (const Slab& s : slabs_) bytes += (s.rowStart.capacity() + s.neighbors.capacity()) * 4;
  return bytes;
}

}  // namespace hemo::system

