#pragma once
// The point-pair features of Rusu et al. (eq. 3): for points p1, p2 with normals n1, n2, the frame
// u = n1, v = (p2 - p1) x u / |...|, w = u x v gives
//   f1 = |p2 - p1|,  f2 = v . n2,  f3 = atan2(w . n2, u . n2),  f4 = u . (p2 - p1) / f1,
// invariant to the pair's position and orientation. As in PCL's computePairFeatures, the point
// whose normal makes the smaller angle with the line between them is taken as the source, so the
// features do not depend on the pair's order.
#include <array>
#include <optional>

#include <Eigen/Core>

namespace kitchenmap {

// std::nullopt when the points coincide or n1 lies along p2 - p1 (no frame).
std::optional<std::array<double, 4>> pairFeatures(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                                  const Eigen::Vector3d& p2, const Eigen::Vector3d& n2);

}  // namespace kitchenmap
