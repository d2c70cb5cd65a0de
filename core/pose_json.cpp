#include "core/pose_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace kitchenmap {
namespace {

std::vector<double> numbers(const nlohmann::json& j, std::size_t n, const std::string& where) {
  if (!j.is_array() || j.size() != n) throw InputError(where, "must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> v;
  for (const auto& e : j) {
    if (!e.is_number() || !std::isfinite(e.get<double>())) throw InputError(where, "must hold finite numbers only");
    v.push_back(e.get<double>());
  }
  return v;
}

}  // namespace

Eigen::Isometry3d poseFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("translation") || !j.contains("quaternion_xyzw"))
    throw InputError(where, "a pose needs 'translation' and 'quaternion_xyzw'");
  const std::vector<double> t = numbers(j["translation"], 3, where + ".translation");
  const std::vector<double> q = numbers(j["quaternion_xyzw"], 4, where + ".quaternion_xyzw");
  Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (quat.norm() < 1e-9) throw InputError(where + ".quaternion_xyzw", "is zero, not a rotation");
  quat.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quat.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return pose;
}

Eigen::Vector3d vectorFromJson(const nlohmann::json& j, const std::string& where) {
  const std::vector<double> v = numbers(j, 3, where);
  return {v[0], v[1], v[2]};
}

nlohmann::json poseToJson(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  return {{"translation", vectorToJson(pose.translation())}, {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

nlohmann::json vectorToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json boxToJson(const Eigen::AlignedBox3d& box) {
  return {{"min", vectorToJson(box.min())}, {"max", vectorToJson(box.max())}};
}

}  // namespace kitchenmap
