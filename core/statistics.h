#pragma once
// Order statistics used by the robust estimators.
#include <algorithm>
#include <cmath>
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

// The standard deviation of normal noise whose absolute deviations (from its centre) these are:
// 1.4826 times their median, unmoved by up to half of them being outliers. Undefined for none.
template <typename T>
double robustSigma(std::vector<T> absolute_deviations) {
  return 1.4826 * double(median(std::move(absolute_deviations)));
}

// The probability that `k` or more of `n` independent trials succeed, each with probability `p`.
inline double binomialTail(int k, int n, double p) {
  if (k <= 0) return 1;
  if (k > n || p <= 0) return 0;
  if (p >= 1) return 1;
  double tail = 0;
  for (int i = k; i <= n; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                     (n - i) * std::log1p(-p));
  return std::min(1.0, tail);
}

}  // namespace kitchenmap
