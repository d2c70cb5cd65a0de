#pragma once
// Random vectors for the simulators, drawn in a fixed order (z, y, x: the order the shipped and
// benchmark data were generated with). The order in which constructor or function arguments are
// evaluated is unspecified in C++, so it must not decide what a seed produces.
#include <Eigen/Core>

#include "core/random.h"

namespace kitchenmap::detail {

// A number drawn uniformly from [lo, hi).
inline double between(Random& r, double lo, double hi) { return lo + (hi - lo) * r.uniform(); }

inline Eigen::Vector3d uniformVector(Random& r) {
  Eigen::Vector3d v;
  for (int axis = 2; axis >= 0; --axis) v[axis] = r.uniform();
  return v;
}

inline Eigen::Vector3d gaussianVector(Random& r) {
  Eigen::Vector3d v;
  for (int axis = 2; axis >= 0; --axis) v[axis] = r.gaussian();
  return v;
}

}  // namespace kitchenmap::detail
