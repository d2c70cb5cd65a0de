#pragma once
// The geometry of a map's fronts and obstacles as the exports need it (internal to semantic_map/).
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/pose_json.h"

namespace kitchenmap::detail {

// URDF's fixed-axis roll-pitch-yaw of a rotation.
inline Eigen::Vector3d urdfRpy(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d ypr = r.eulerAngles(2, 1, 0);
  return {ypr[2], ypr[1], ypr[0]};
}

// A front's frame from its section-2 JSON: corners, centre, width and height directions, outward
// normal.
struct FrontGeometry {
  Eigen::Vector3d corners[4], centre, x, z, n;
  double width = 0, height = 0;
  explicit FrontGeometry(const nlohmann::json& f) {
    for (int k = 0; k < 4; ++k) corners[k] = vectorFromJson(f.at("front").at("corners").at(k));
    centre = (corners[0] + corners[2]) / 2;
    width = (corners[1] - corners[0]).norm(), height = (corners[3] - corners[0]).norm();
    x = (corners[1] - corners[0]).normalized(), z = (corners[3] - corners[0]).normalized();
    n = vectorFromJson(f.at("front").at("normal"));
  }
  // Roll-pitch-yaw of the frame whose axes are x, -n, z.
  Eigen::Vector3d rpy() const {
    Eigen::Matrix3d r;
    r.col(0) = x, r.col(1) = -n, r.col(2) = z;
    return urdfRpy(r);
  }
};

// An obstacle's box from its section-2 JSON: body pose and extents along the body's x, y, z
// (formats.md's `dimensions` hold them as x, z, y).
struct ObstacleBox {
  Eigen::Isometry3d pose;
  Eigen::Vector3d size;
  explicit ObstacleBox(const nlohmann::json& f) : pose(poseFromJson(f.at("pose"), "obstacle pose")) {
    const Eigen::Vector3d d = vectorFromJson(f.at("dimensions"));
    size = {d[0], d[2], d[1]};
  }
  // The footprint's corners at the box's bottom, counter-clockwise seen from above.
  std::vector<Eigen::Vector3d> footprint() const {
    std::vector<Eigen::Vector3d> corners;
    for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
      corners.push_back(pose * Eigen::Vector3d(sx * size.x() / 2, sy * size.y() / 2, -size.z() / 2));
    return corners;
  }
};

}  // namespace kitchenmap::detail
