#include "core/system/particles.hpp"

#include <algorithm>

namespace hemo::system {

void Particles::resize(size_t n) {
  pos.resize(3 * n);
  vel.resize(3 * n);
  force.resize(3 * n);
  if (!velHalf.empty()) velHalf.resize(3 * n);
  image.resize(3 * n);
  species.resize(n);
  id.resize(n);
}

namespace {

// In-place permutation by following cycles (new index k takes old index order[k]); needs one
// bit per particle instead of a second copy of the array.
template <typename T, int W>
void permuteInPlace(std::vector<T>& a, const std::vector<uint32_t>& order,
                    std::vector<bool>& done) {
  const size_t n = order.size();
  std::fill(done.begin(), done.end(), false);
  for (size_t start = 0; start < n; ++start) {
    if (done[start] || order[start] == start) continue;
    T saved[W];
    for (int c = 0; c < W; ++c) saved[c] = a[W * start + c];
    size_t k = start;
    while (true) {
      done[k] = true;
      size_t from = order[k];
      if (from == start) {
        for (int c = 0; c < W; ++c) a[W * k + c] = saved[c];
        break;
      }
      for (int c = 0; c < W; ++c) a[W * k + c] = a[W * from + c];
      k = from;
    }
  }
}

}  // namespace

void Particles::permute(const std::vector<uint32_t>& order, int threads) {
  // the arrays are independent: permute them side by side, each with its own marks
  const int arrays = velHalf.empty() ? 6 : 7;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int a = 0; a < arrays; ++a) {
    std::vector<bool> done(order.size());
    switch (a) {
      case 0: permuteInPlace<double, 3>(pos, order, done); break;
      case 1: permuteInPlace<double, 3>(vel, order, done); break;
      case 2: permuteInPlace<double, 3>(force, order, done); break;
      case 3: permuteInPlace<int32_t, 3>(image, order, done); break;
      case 4: permuteInPlace<uint8_t, 1>(species, order, done); break;
      case 5: permuteInPlace<uint32_t, 1>(id, order, done); break;
      default: permuteInPlace<double, 3>(velHalf, order, done); break;
    }
  }
  reindex(threads);
}

void Particles::reindex(int threads) {
  uint32_t maxId = 0;
  for (uint32_t i : id) maxId = std::max(maxId, i);
  indexOfId.assign(id.empty() ? 0 : size_t(maxId) + 1, UINT32_MAX);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (size_t k = 0; k < id.size(); ++k) indexOfId[id[k]] = static_cast<uint32_t>(k);
}

}  // namespace hemo::system
