#pragma once
#include <omp.h>

namespace af {

// The most OpenMP threads aerofrac takes (--threads, OMP_NUM_THREADS): each thread has its own
// buffers and stack, and 100,000 of them exhaust the machine before the first step.
inline constexpr int kMaxThreads = 1024;

// Sets the OpenMP thread count for every parallel loop of the run. Loops use static schedules
// and each iteration writes only its own element, so the result never depends on this number.
inline void set_threads(int n) {
  if (n > 0) omp_set_num_threads(n);
}
inline int max_threads() {
  return omp_get_max_threads();
}

}  // namespace af
