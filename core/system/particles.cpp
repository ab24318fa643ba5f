#include "core/system/particles.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <type_traits>

#include "core/base/error.hpp"

namespace hemo::system {

void Particles::resize(size_t n) {
  forEachField([n](const FieldInfo& info, auto& array) {
    if (!(info.optional && array.empty())) array.resize(info.width * n);
  });
}

namespace {

// In-place permutation by following cycles (new index k takes old index order[k]); needs one
// bit per particle instead of a second copy of the array.
template <typename T>
void permuteInPlace(std::vector<T>& a, int width, const std::vector<uint32_t>& order,
                    std::vector<bool>& done) {
  const size_t n = order.size();
  std::fill(done.begin(), done.end(), false);
  T saved[3];
  for (size_t start = 0; start < n; ++start) {
    if (done[start] || order[start] == start) continue;
    for (int c = 0; c < width; ++c) saved[c] = a[width * start + c];
    size_t k = start;
    while (true) {
      done[k] = true;
      size_t from = order[k];
      if (from == start) {
        for (int c = 0; c < width; ++c) a[width * k + c] = saved[c];
        break;
      }
      for (int c = 0; c < width; ++c) a[width * k + c] = a[width * from + c];
      k = from;
    }
  }
}

// Gathers a (Width values a particle) by order into the bytes at scratch.
template <typename T, int Width>
void gatherInto(const std::vector<T>& a, const std::vector<uint32_t>& order, unsigned char* scratch,
                int threads) {
  constexpr size_t bytes = sizeof(T) * Width;  // a compile-time size: the copies are moves
  const size_t n = order.size();
  const unsigned char* from = reinterpret_cast<const unsigned char*>(a.data());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (size_t k = 0; k < n; ++k) std::memcpy(scratch + bytes * k, from + bytes * order[k], bytes);
}

// Gathers a by order into the bytes at scratch, then copies them back.
template <typename T>
void permuteThrough(std::vector<T>& a, int width, const std::vector<uint32_t>& order,
                    unsigned char* scratch, int threads) {
  if (width == 1)
    gatherInto<T, 1>(a, order, scratch, threads);
  else if (width == 3)
    gatherInto<T, 3>(a, order, scratch, threads);
  else
    fail("Particles::permute: a field of width ", width, " (1 or 3 expected)");
  std::memcpy(a.data(), scratch, sizeof(T) * width * order.size());
}

}  // namespace

void Particles::permute(const std::vector<uint32_t>& order, int threads, bool forcesStale) {
  const size_t n = order.size();
  if (forcesStale && force.size() == 3 * n) {
    // the double arrays of three a particle are gathered into the force array, which then takes
    // their place (swapped); the other arrays, at most as wide, go through it and back
    forEachField([&](const FieldInfo& info, auto& array) {
      using T = typename std::decay_t<decltype(array)>::value_type;
      if (array.empty() || static_cast<const void*>(&array) == &force) return;
      if constexpr (std::is_same_v<T, double>) {
        if (info.width == 3) {
          const double* from = array.data();
          double* to = force.data();
#pragma omp parallel for schedule(static) num_threads(threads)
          for (size_t k = 0; k < n; ++k)
            for (int c = 0; c < 3; ++c) to[3 * k + c] = from[3 * size_t(order[k]) + c];
          array.swap(force);
          return;
        }
      }
      static_assert(sizeof(T) <= sizeof(double), "a field wider than the force array's scratch");
      permuteThrough(array, info.width, order, reinterpret_cast<unsigned char*>(force.data()),
                     threads);
    });
    reindex(threads);
    return;
  }
  // the arrays are independent: permute them side by side, each with its own marks
  std::vector<std::function<void(std::vector<bool>&)>> jobs;
  forEachField([&](const FieldInfo& info, auto& array) {
    if (array.empty()) return;
    auto* a = &array;
    const int width = info.width;
    jobs.push_back(
        [a, width, &order](std::vector<bool>& done) { permuteInPlace(*a, width, order, done); });
  });
  const int count = static_cast<int>(jobs.size());
  // each thread's marks made first: nothing in the parallel loop allocates (an exception may
  // not leave it, and a permutation stopped half way would leave the arrays out of step)
  const int team = std::max(1, std::min(threads, count));
  std::vector<std::vector<bool>> marks(team, std::vector<bool>(order.size()));
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (int j = 0; j < count; ++j) jobs[j](marks[omp_get_thread_num()]);
  reindex(threads);
}

void Particles::compact(const std::vector<bool>& keep) {
  const size_t n = size();
  forEachField([&](const FieldInfo& info, auto& array) {
    if (array.empty()) return;
    const size_t w = info.width;
    size_t k = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!keep[i]) continue;
      if (k != i)
        for (size_t c = 0; c < w; ++c) array[w * k + c] = array[w * i + c];
      ++k;
    }
    array.resize(w * k);
  });
}

void Particles::reindex(int threads) {
  uint32_t maxId = 0;
  for (uint32_t i : id) maxId = std::max(maxId, i);
  indexOfId.assign(id.empty() ? 0 : size_t(maxId) + 1, UINT32_MAX);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (size_t k = 0; k < id.size(); ++k) indexOfId[id[k]] = static_cast<uint32_t>(k);
}

}  // namespace hemo::system
