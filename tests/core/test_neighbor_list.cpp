// The cell-list neighbour search against an O(N^2) brute force.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "core/base/error.hpp"
#include "core/system/contiguous_runs.hpp"
#include "core/system/neighbor_list.hpp"

using hemo::system::Box;
using hemo::system::NeighborList;
using hemo::system::Particles;

namespace {

Particles randomParticles(const Box& box, size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      // some particles slightly outside on periodic axes, as between rebuilds
      double x = u(gen) * box.length(a);
      if (box.periodic(a) && i % 17 == 0) x += (u(gen) - 0.5) * 0.4;
      p.pos[3 * i + a] = x;
    }
    p.id[i] = static_cast<uint32_t>(i);
  }
  p.reindex();
  return p;
}

// pairs of ids closer than reach, by the minimum image (without pairs of two species-1
// particles when frozenPairs is false)
std::set<std::pair<uint32_t, uint32_t>> bruteForce(const Box& box, const Particles& p, double reach,
                                                   bool frozenPairs = true) {
  std::set<std::pair<uint32_t, uint32_t>> pairs;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      if (!frozenPairs && p.species[i] == 1 && p.species[j] == 1) continue;
      double r2 = 0;
      for (int a = 0; a < 3; ++a) {
        double d = box.minimumImage(a, p.pos[3 * i + a] - p.pos[3 * j + a]);
        r2 += d * d;
      }
      if (r2 < reach * reach) pairs.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return pairs;
}

// frozenEvery > 0: every frozenEvery-th particle is of species 1, whose pairs among themselves
// are skipped (frozen wall particles)
void compare(const Box& box, size_t n, double cutoff, double skin, int threads, unsigned seed,
             int frozenEvery = 0) {
  Particles p = randomParticles(box, n, seed);
  std::vector<uint8_t> skip{0, 1};
  if (frozenEvery > 0)
    for (size_t i = 0; i < n; ++i) p.species[i] = (i % frozenEvery == 0) ? 1 : 0;
  NeighborList list;
  list.build(box, p, cutoff, skin, threads, frozenEvery > 0 ? &skip : nullptr);
  // every pair within the reach, and none beyond the hair that the search in floats may add
  const double longest = std::max({box.length(0), box.length(1), box.length(2)});
  const double hair = 1e-6 * (longest + cutoff + skin);
  auto expected = bruteForce(box, p, cutoff + skin, frozenEvery == 0);
  auto allowed = bruteForce(box, p, cutoff + skin + 2 * hair, frozenEvery == 0);
  std::set<std::pair<uint32_t, uint32_t>> found;
  size_t stored = 0;
  list.forEachPair([&](uint32_t i, uint32_t j) {
    found.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    ++stored;
  });
  CHECK(stored == found.size());  // no pair twice
  CHECK(std::includes(found.begin(), found.end(), expected.begin(), expected.end()));
  CHECK(std::includes(allowed.begin(), allowed.end(), found.begin(), found.end()));
  // slab ownership: a pair lies within one slab or between a slab and the next
  const auto& slabs = list.slabs();
  auto slabOf = [&](uint32_t i) {
    for (size_t s = 0; s < slabs.size(); ++s)
      if (i >= slabs[s].begin && i < slabs[s].end) return static_cast<int>(s);
    return -1;
  };
  const int S = static_cast<int>(slabs.size());
  for (int s = 0; s < S; ++s)
    for (uint32_t i = slabs[s].begin; i < slabs[s].end; ++i)
      for (uint32_t k = slabs[s].rowStart[i - slabs[s].begin]; k < slabs[s].rowStart[i - slabs[s].begin + 1]; ++k) {
        int sj = slabOf(slabs[s].neighbors[k] & NeighborList::kIndexMask);
        CHECK((sj == s || sj == (s + 1) % S || S <= 2));
      }
}

}  // namespace

TEST_CASE("random configurations, periodic box") {
  compare(Box({8, 9, 10}, {true, true, true}), 2000, 1.0, 0.3, 1, 1);
  compare(Box({8, 9, 10}, {true, true, true}), 2000, 1.0, 0.3, 2, 2);
  compare(Box({12, 6, 7.3}, {true, true, true}), 2500, 1.0, 0.0, 2, 3);
  compare(Box({9, 9, 9}, {true, true, true}), 2000, 1.5, 0.2, 2, 4);
}

TEST_CASE("bounded and mixed axes") {
  compare(Box({8, 9, 10}, {false, false, false}), 2000, 1.0, 0.3, 2, 5);
  compare(Box({8, 9, 10}, {true, false, true}), 2000, 1.0, 0.3, 2, 6);
  compare(Box({8, 9, 10}, {false, true, false}), 2000, 1.0, 0.3, 1, 7);
}

TEST_CASE("sparse: most cells empty") {
  // a cell's neighbour cells are those of the last cell with particles in its row, moved along
  // the last axis (buildSlab): here that cell is often several cells back
  compare(Box({12, 11, 13}, {true, true, true}), 300, 1.0, 0.3, 2, 14);
  compare(Box({12, 11, 13}, {false, true, false}), 300, 1.0, 0.3, 1, 15);
  compare(Box({12, 11, 13}, {true, false, true}), 200, 1.0, 0.3, 2, 16, 3);
}

TEST_CASE("small boxes: one and two cells wide, odd plane counts") {
  compare(Box({2.2, 2.1, 2.5}, {true, true, true}), 60, 1.0, 0.3, 2, 8);   // one cell per axis
  compare(Box({2.7, 3.0, 2.9}, {true, true, true}), 80, 1.0, 0.3, 2, 9);   // two cells
  compare(Box({4.0, 2.0, 3.9}, {true, true, true}), 120, 1.0, 0.3, 2, 10);  // three cells
  compare(Box({1.5, 6.6, 1.2}, {false, true, false}), 50, 1.0, 0.3, 1, 11);
  compare(Box({7.0, 7.0, 7.0}, {true, true, true}), 1000, 1.0, 0.3, 2, 12);  // 5 planes
  compare(Box({20, 3, 3}, {true, true, true}), 600, 1.0, 0.3, 2, 13);        // long thin
}

TEST_CASE("frozen particles pair with the others only") {
  compare(Box({8, 9, 10}, {true, true, true}), 2000, 1.0, 0.3, 2, 21, 3);
  compare(Box({8, 9, 10}, {true, false, true}), 2000, 1.0, 0.3, 1, 22, 2);
  compare(Box({8, 9, 10}, {false, false, false}), 1500, 1.0, 0.3, 2, 23, 5);
  compare(Box({2.7, 3.0, 2.9}, {true, true, true}), 80, 1.0, 0.3, 2, 24, 2);    // two cells
  compare(Box({2.2, 2.1, 2.5}, {true, true, true}), 60, 1.0, 0.3, 1, 25, 3);    // one cell
  compare(Box({7.0, 7.0, 7.0}, {true, true, true}), 1000, 1.0, 0.3, 2, 26, 1);  // all frozen
}

TEST_CASE("pairs just inside the reach are found far from the origin (the search in floats)") {
  // x near 900 in a box 1000 long: a float position is off by up to 3e-5 there
  Box box({1000, 4, 4}, {true, false, false});
  const double reach = 1.35;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    double d[3] = {u(gen), u(gen), u(gen)};
    const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    Particles p;
    p.resize(3);
    const double inside = reach * (1 - 1e-9), outside = reach + 3e-3;  // the hair is 1e-3
    for (int a = 0; a < 3; ++a) {
      p.pos[a] = a == 0 ? 900.123456789 : 2.0 + 0.01 * a;
      p.pos[3 + a] = p.pos[a] + inside * d[a] / norm;
      p.pos[6 + a] = p.pos[a] - outside * d[a] / norm;
    }
    for (uint32_t k = 0; k < 3; ++k) p.id[k] = k;
    p.reindex();
    NeighborList list;
    list.build(box, p, 1.0, reach - 1.0, 1);
    std::set<std::pair<uint32_t, uint32_t>> found;
    list.forEachPair([&](uint32_t i, uint32_t j) {
      found.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    });
    CHECK(found.count({0, 1}) == 1);
    CHECK(found.count({0, 2}) == 0);
  }
}

TEST_CASE("the slab axis: an even plane count, from 8 on a multiple of 4; one plane per slab") {
  // 17.6 / 1.85 = 9.5: nine planes of at least the reach fit, eight are used (the pairs are
  // still all found: the random-configuration tests above have odd counts too)
  Box box({17.6, 17.6, 17.6}, {true, true, true});
  Particles p = randomParticles(box, 3000, 31);
  NeighborList list;
  list.build(box, p, 1.5, 0.35, 2);
  CHECK(list.cellsPerAxis()[2] == 8);
  CHECK(list.cellsPerAxis()[0] == 9);
  CHECK(list.slabs().size() == 8);
  // three planes stay three (two would make every pair take the minimum image)
  Box narrow({5.7, 5.7, 5.7}, {true, true, true});
  Particles q = randomParticles(narrow, 300, 32);
  list.build(narrow, q, 1.5, 0.35, 1);
  CHECK(list.cellsPerAxis()[2] == 3);
  CHECK(list.slabs().size() == 2);
  compare(box, 3000, 1.5, 0.35, 2, 33);
  // from 8 planes on, a multiple of 4: 17.6 / 1.7 = 10.4 gives 8 planes, 6.8 / 1.7 = 4 gives 4
  // and 25.6 / 1.7 = 15.1 gives 12 (two threads share each phase's slabs evenly)
  list.build(box, p, 1.5, 0.2, 2);
  CHECK(list.cellsPerAxis()[2] == 8);
  CHECK(list.cellsPerAxis()[0] == 10);
  Box wide({25.6, 6.8, 6.8}, {true, true, true});
  Particles w = randomParticles(wide, 1200, 34);
  list.build(wide, w, 1.5, 0.2, 2);
  CHECK(list.cellsPerAxis()[0] == 12);
  CHECK(list.slabs().size() == 12);
  compare(wide, 1200, 1.5, 0.2, 2, 35);
}

TEST_CASE("a periodic axis shorter than twice the cutoff is rejected") {
  Box box({1.5, 8, 8}, {true, true, true});
  Particles p = randomParticles(box, 20, 1);
  NeighborList list;
  CHECK_THROWS_WITH_AS(list.build(box, p, 1.0, 0.3, 1), doctest::Contains("along x"), hemo::Error);
}

TEST_CASE("re-sorting keeps ids and the id -> index table consistent") {
  Box box({6, 6, 6}, {true, true, true});
  Particles p = randomParticles(box, 500, 3);
  std::vector<double> before(p.pos);
  NeighborList list;
  list.build(box, p, 1.0, 0.3, 1);
  for (size_t k = 0; k < p.size(); ++k) {
    CHECK(p.indexOfId[p.id[k]] == k);
    for (int a = 0; a < 3; ++a) {
      // positions wrapped into the box; unwrapped = pos + image L equals the original
      double unwrapped = p.pos[3 * k + a] + p.image[3 * k + a] * 6.0;
      CHECK(unwrapped == doctest::Approx(before[3 * p.id[k] + a]));
      CHECK(p.pos[3 * k + a] >= 0);
      CHECK(p.pos[3 * k + a] < 6);
    }
  }
}

TEST_CASE("the re-sort by cell is a stable counting sort, the same order for any thread count") {
  // 30,000 particles, every third frozen (each cell's frozen part after the others): the order
  // of a stable sort by (cell, frozen), checked from the cells of the particles' own positions
  Box box({20, 20, 25}, {true, true, true});
  const double cutoff = 1.0, skin = 0.3;
  std::vector<uint8_t> skip{0, 1};
  std::vector<std::vector<uint32_t>> orders;
  for (int threads : {1, 2, 3}) {
    Particles p = randomParticles(box, 30000, 11);
    for (size_t i = 0; i < p.size(); ++i) p.species[i] = i % 3 == 0 ? 1 : 0;
    NeighborList list;
    list.build(box, p, cutoff, skin, threads, &skip);
    orders.push_back(p.id);
    // the particles of one cell and kind (frozen or not) lie together, in the order of their
    // ids (the order they were made in: a stable sort), the frozen after the others
    const auto cells = list.cellsPerAxis();
    std::map<long, size_t> lastAt;  // (cell, kind) -> its last index so far
    long apart = 0, unordered = 0, frozenFirst = 0;
    for (size_t k = 0; k < p.size(); ++k) {
      long cell = 0;
      for (int a = 0; a < 3; ++a)
        cell =
            cell * cells[a] + Box::cellIndex(p.pos[3 * k + a], cells[a] / box.length(a), cells[a]);
      const long key = 2 * cell + p.species[k];
      const auto seen = lastAt.find(key);
      if (seen != lastAt.end()) {
        apart += seen->second != k - 1;
        unordered += p.id[seen->second] > p.id[k];
      } else if (p.species[k] == 0) {
        frozenFirst += lastAt.count(2 * cell + 1);  // the cell's frozen part began already
      }
      lastAt[key] = k;
    }
    CHECK(lastAt.size() > 5000);
    CHECK(apart == 0);
    CHECK(unordered == 0);
    CHECK(frozenFirst == 0);
  }
  CHECK(orders[1] == orders[0]);
  CHECK(orders[2] == orders[0]);
}

TEST_CASE("a re-sort through stale forces moves every other field as the in-place one does") {
  // Particles::permute with forcesStale gathers through the force array; without, it follows
  // the permutation's cycles in place. Every field but the forces must come out the same.
  Box box({7, 6, 6.5}, {true, true, true});
  for (int threads : {1, 2}) {
    Particles a = randomParticles(box, 900, 11);
    a.velHalf.resize(a.pos.size());
    for (size_t i = 0; i < a.size(); ++i) {
      a.species[i] = static_cast<uint8_t>(i % 3);
      a.body[i] = static_cast<int32_t>(i % 7) - 1;
      for (int c = 0; c < 3; ++c) {
        a.vel[3 * i + c] = 0.1 * double(i) + c;
        a.velHalf[3 * i + c] = -0.2 * double(i) - c;
        a.image[3 * i + c] = static_cast<int32_t>(i % 5) - 2 + c;
      }
    }
    Particles b = a;
    // a random order (long cycles)
    std::vector<uint32_t> order(a.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<uint32_t>(k);
    std::mt19937 gen(5);
    std::shuffle(order.begin(), order.end(), gen);
    a.permute(order, threads, false);
    b.permute(order, threads, true);
    CHECK(b.force.size() == a.force.size());  // kept at its size, its values unspecified
    CHECK(b.pos == a.pos);
    CHECK(b.vel == a.vel);
    CHECK(b.velHalf == a.velHalf);
    CHECK(b.image == a.image);
    CHECK(b.species == a.species);
    CHECK(b.id == a.id);
    CHECK(b.body == a.body);
    CHECK(b.indexOfId == a.indexOfId);
    // and both against the definition: new index k holds what old index order[k] held
    Particles c = randomParticles(box, 900, 11);
    for (size_t k = 0; k < order.size(); ++k)
      for (int x = 0; x < 3; ++x) CHECK(b.pos[3 * k + x] == c.pos[3 * order[k] + x]);
  }
}

TEST_CASE("slabs split into contiguous runs of about equal work, one per thread") {
  std::vector<int> first, last;
  hemo::system::contiguousRuns({1, 1, 1, 1}, 2, first, last);
  CHECK(first == std::vector<int>{0, 2});
  CHECK(last == std::vector<int>{2, 4});
  // a heavy first item: it alone for the first thread (its middle, 1.5, lies in the first half)
  hemo::system::contiguousRuns({3, 1, 1, 1}, 2, first, last);
  CHECK(first == std::vector<int>{0, 1});
  CHECK(last == std::vector<int>{1, 4});
  // more threads than items: each item to the thread whose share holds its middle (1 and 3),
  // the others an empty run
  hemo::system::contiguousRuns({1, 1}, 4, first, last);
  for (int t = 0; t < 4; ++t) CHECK(last[t] - first[t] == (t == 1 || t == 3 ? 1 : 0));
  // no work measured: everything to the first thread; nothing at all: empty runs
  hemo::system::contiguousRuns({0, 0, 0}, 2, first, last);
  CHECK(first == std::vector<int>{0, 3});
  CHECK(last == std::vector<int>{3, 3});
  hemo::system::contiguousRuns({}, 2, first, last);
  CHECK(first == std::vector<int>{0, 0});
  CHECK(last == std::vector<int>{0, 0});
}

#if defined(__AVX512F__)
#include "core/system/float_search.hpp"

TEST_CASE("the block search in floats gives each particle the single search's entries") {
  // floats in a 4 x 4 x 4 box, candidates [5, 90) against particles 20..(20 + count): each
  // block row must be the single search's row, to the entry and in order, with and without j > i
  std::mt19937 gen(21);
  std::uniform_real_distribution<float> u(0, 4);
  std::vector<float> ref(3 * 100);
  for (float& x : ref) x = u(gen);
  const float loose2 = 1.3f * 1.3f;
  for (uint32_t count : {1u, 7u, 16u})
    for (bool later : {false, true}) {
      const uint32_t first = 20, jBegin = 5, jEnd = 90, flag = later ? 0u : 1u << 31;
      float sx[16], sy[16], sz[16];
      for (uint32_t k = 0; k < count; ++k) {
        sx[k] = 0.5f - ref[3 * (first + k)];
        sy[k] = -ref[3 * (first + k) + 1];
        sz[k] = -0.25f - ref[3 * (first + k) + 2];
      }
      const size_t width = (jEnd - jBegin) + 16;
      std::vector<uint32_t> rows(count * width);
      size_t fill[16] = {};
      fill[0] = 3;  // rows continue from where they are
      hemo::system::appendNearInFloatsBlock(ref.data(), jBegin, jEnd, sx, sy, sz, count, first,
                                            later, loose2, flag, rows.data(), width, fill);
      size_t total = 0;
      for (uint32_t k = 0; k < count; ++k) {
        std::vector<uint32_t> single(width + 16);
        const uint32_t from = later ? std::max(jBegin, first + k + 1) : jBegin;
        const size_t start = k == 0 ? 3 : 0;
        const size_t n = hemo::system::appendNearInFloats(
            ref.data(), from, jEnd, sx[k], sy[k], sz[k], loose2, flag, single.data(), start);
        REQUIRE(fill[k] == n);
        for (size_t e = start; e < n; ++e) CHECK(rows[k * width + e] == single[e]);
        total += n - start;
      }
      CHECK(total > 4 * count);  // the test has pairs to compare
    }
}
#endif
