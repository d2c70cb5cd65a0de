#pragma once
// Poses as the interchange formats write them: {"translation": [x, y, z],
// "quaternion_xyzw": [x, y, z, w]}, mapping child-frame points into the parent frame; vectors
// and boxes likewise.
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

namespace kitchenmap {

// InputError (naming `where`, e.g. "session.json: scans[0].sensor_pose") when malformed.
Eigen::Isometry3d poseFromJson(const nlohmann::json& j, const std::string& where);
nlohmann::json poseToJson(const Eigen::Isometry3d& pose);

// [x, y, z].
nlohmann::json vectorToJson(const Eigen::Vector3d& v);
// [x, y, z] -> vector; InputError (naming `where`) unless three finite numbers.
Eigen::Vector3d vectorFromJson(const nlohmann::json& j, const std::string& where = "vector");

// {"min": [x, y, z], "max": [x, y, z]}.
nlohmann::json boxToJson(const Eigen::AlignedBox3d& box);

}  // namespace kitchenmap
