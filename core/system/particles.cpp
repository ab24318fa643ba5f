#include "core/system/particles.hpp"

#include <algorithm>
#include <functional>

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

}  // namespace

void Particles::permute(const std::vector<uint32_t>& order, int threads) {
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
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int j = 0; j < count; ++j) {
    std::vector<bool> done(order.size());
    jobs[j](done);
  }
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
