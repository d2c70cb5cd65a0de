#pragma once
// Order statistics used by the robust estimators.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace kitchenmap {

// The value at `fraction` (0..1) of the sorted values, by selection; the upper median at 0.5.
// Takes the values by copy because selection reorders them. Undefined for no values.
template <typename T>
T quantile(std::vector<T> values, double fraction) {
  // The small epsilon keeps fractions like 0.95, inexact in binary, at the index n * 95 / 100.
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(fraction * double(values.size()) + 1e-9));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

template <typename T>
T median(std::vector<T> values) {
  return quantile(std::move(values), 0.5);
}

}  // namespace kitchenmap
