#pragma once
#include <omp.h>

namespace af {

// Sets the OpenMP thread count for every parallel loop of the run. Loops use static schedules
// and each iteration writes only its own element, so the result never depends on this number.
inline void set_threads(int n) {
  if (n > 0) omp_set_num_threads(n);
}
inline int max_threads() {
  return omp_get_max_threads();
}

}  // namespace af
