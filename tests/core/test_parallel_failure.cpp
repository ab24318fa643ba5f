// ParallelFailure: an exception thrown inside an OpenMP region is carried out of it (one that
// left the region would end the process) and raised after, with its type; the other threads
// finish their share.
#include <doctest/doctest.h>
#include <omp.h>

#include <atomic>
#include <new>
#include <stdexcept>

#include "core/base/error.hpp"
#include "core/base/parallel_failure.hpp"

using hemo::ParallelFailure;

TEST_CASE("an exception inside a parallel loop is raised after it, the other iterations done") {
  ParallelFailure failure;
  std::atomic<int> done{0};
#pragma omp parallel for schedule(static) num_threads(2)
  for (int k = 0; k < 1000; ++k)
    failure.run([&] {
      if (k == 637) hemo::fail("iteration ", k, " failed");
      ++done;
    });
  CHECK(done == 999);
  CHECK(failure.failed());
  CHECK_THROWS_WITH_AS(failure.rethrow(), "iteration 637 failed", hemo::Error);
  // raised once: the guard is clear again
  CHECK_FALSE(failure.failed());
  CHECK_NOTHROW(failure.rethrow());
}

TEST_CASE("the exception keeps its type; without one, nothing is raised") {
  ParallelFailure failure;
#pragma omp parallel num_threads(2)
  failure.run([&] { throw std::bad_alloc(); });
  CHECK_THROWS_AS(failure.rethrow(), std::bad_alloc);
  ParallelFailure quiet;
#pragma omp parallel num_threads(2)
  quiet.run([] {});
  CHECK_FALSE(quiet.failed());
  CHECK_NOTHROW(quiet.rethrow());
}
