#pragma once
// Wall-clock timing for the benchmark programs.
#include <algorithm>
#include <chrono>
#include <functional>
#include <utility>

namespace kitchenmap::bench {

inline double secondsOf(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Runs ours and theirs alternately `repeats` times and keeps each one's fastest run: on a shared
// machine, the minimum is the time least disturbed by other work, and alternating exposes both
// to the same disturbances.
inline std::pair<double, double> fastestAlternating(int repeats, const std::function<void()>& ours,
                                                    const std::function<void()>& theirs) {
  double best_ours = 1e300, best_theirs = 1e300;
  for (int i = 0; i < repeats; ++i) {
    best_ours = std::min(best_ours, secondsOf(ours));
    best_theirs = std::min(best_theirs, secondsOf(theirs));
  }
  return {best_ours, best_theirs};
}

}  // namespace kitchenmap::bench
