#pragma once
// A map front's geometry as the exports need it (internal to semantic_map/).
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/pose_json.h"

namespace kitchenmap::detail {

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
  // Roll-pitch-yaw of the frame whose axes are x, -n, z (URDF's fixed-axis rpy).
  Eigen::Vector3d rpy() const {
    Eigen::Matrix3d r;
    r.col(0) = x, r.col(1) = -n, r.col(2) = z;
    const Eigen::Vector3d ypr = r.eulerAngles(2, 1, 0);
    return {ypr[2], ypr[1], ypr[0]};
  }
};

}  // namespace kitchenmap::detail
