#include "classification/pair_features.h"

#include <cmath>

#include <Eigen/Geometry>

namespace kitchenmap {

std::optional<std::array<double, 4>> pairFeatures(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                                  const Eigen::Vector3d& p2, const Eigen::Vector3d& n2) {
  Eigen::Vector3d d = p2 - p1;
  const double distance = d.norm();
  if (!(distance > 0)) return std::nullopt;
  Eigen::Vector3d u = n1, target = n2;
  double f4 = n1.dot(d) / distance;
  const double other = n2.dot(d) / distance;
  if (std::acos(std::min(1.0, std::abs(f4))) > std::acos(std::min(1.0, std::abs(other)))) {
    // The second point's normal lies closer to the line: it is the source.
    u = n2, target = n1, d = -d, f4 = -other;
  }
  Eigen::Vector3d v = d.cross(u);
  const double v_norm = v.norm();
  if (!(v_norm > 0)) return std::nullopt;
  v /= v_norm;
  const Eigen::Vector3d w = u.cross(v);
  return std::array<double, 4>{distance, v.dot(target), std::atan2(w.dot(target), u.dot(target)), f4};
}

}  // namespace kitchenmap
