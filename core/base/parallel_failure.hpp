#pragma once
// An exception may not leave an OpenMP parallel region: one that does ends the process (the
// REPL with it). A region's work runs inside `failure.run([&] { ... })`, which keeps the first
// exception any thread throws and lets the others finish their share; after the region,
// `failure.rethrow()` passes it on, so that an error (out of memory, a broken set-up) reaches
// the script as any other does.
//
//   ParallelFailure failure;
//   #pragma omp parallel for
//   for (size_t k = 0; k < n; ++k) failure.run([&] { work(k); });
//   failure.rethrow();
#include <exception>
#include <utility>

namespace hemo {

class ParallelFailure {
 public:
  template <typename Work>
  void run(Work&& work) noexcept {
    try {
      work();
    } catch (...) {
#pragma omp critical(hemo_parallel_failure)
      if (!first_) first_ = std::current_exception();
    }
  }
  bool failed() const {
    return static_cast<bool>(first_);
  }
  void rethrow() {
    if (first_) std::rethrow_exception(std::exchange(first_, nullptr));
  }

 private:
  std::exception_ptr first_;
};

}  // namespace hemo
