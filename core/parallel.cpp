#include "core/parallel.h"

#include <omp.h>

namespace kitchenmap {
int threadCount(int requested) { return requested > 0 ? requested : omp_get_max_threads(); }
}  // namespace kitchenmap
