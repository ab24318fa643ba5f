#pragma once
// Items 0..n-1 of the given work in contiguous runs of about equal work, one run per thread:
// thread t takes items first[t] to last[t] - 1 (an empty run has first = last). An item goes to
// the thread whose share of the total holds the middle of the item's work. The neighbour list's
// build and the pair loops split their slabs so, which keeps a thread on the same particles from
// one loop to the next.
#include <algorithm>
#include <vector>

namespace hemo::system {

inline void contiguousRuns(const std::vector<double>& work, int threads, std::vector<int>& first,
                           std::vector<int>& last) {
  const int count = static_cast<int>(work.size());
  double total = 0;
  for (double w : work) total += w;
  first.assign(threads, count);
  last.assign(threads, count);
  double before = 0;
  int previous = -1;
  for (int k = 0; k < count; ++k) {
    const double middle = before + 0.5 * work[k];
    const int owner =
        total > 0 ? std::min(threads - 1, static_cast<int>(middle / total * threads)) : 0;
    if (owner != previous) {
      if (previous >= 0) last[previous] = k;
      first[owner] = k;
      previous = owner;
    }
    before += work[k];
  }
}

}  // namespace hemo::system
