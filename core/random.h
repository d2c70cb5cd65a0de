#pragma once
// Deterministic randomness: a small fast generator (SplitMix64) whose streams are derived from
// one seed and an item number, so that parallel work gives the same results for the same seed
// whatever the thread count.
#include <cmath>
#include <cstdint>

namespace kitchenmap {

class Random {
 public:
  // The stream for item `item` of a computation seeded with `seed`.
  Random(std::uint64_t seed, std::uint64_t item) : state_(seed * 0x9E3779B97F4A7C15ull + item * 0xD1B54A32D192ED03ull + 1) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller), from two uniform draws taken in a fixed order.
  double gaussian() {
    const double u1 = 1.0 - uniform(), u2 = uniform();  // u1 in (0, 1]
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace kitchenmap
