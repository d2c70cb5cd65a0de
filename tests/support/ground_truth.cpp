#include "tests/support/ground_truth.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/errors.h"

namespace kitchenmap::truth {

std::map<std::string, Eigen::Isometry3d> readStanfordConf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  std::map<std::string, Eigen::Isometry3d> poses;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword, file;
    double tx, ty, tz, qx, qy, qz, qw;
    if (!(words >> keyword) || keyword != "bmesh") continue;
    if (!(words >> file >> tx >> ty >> tz >> qx >> qy >> qz >> qw)) throw InputError(path, "malformed bmesh line");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(-qw, qx, qy, qz).normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(tx, ty, tz);
    poses[file] = pose;
  }
  return poses;
}

double rotationErrorDegrees(const Eigen::Matrix4d& estimate, const Eigen::Matrix4d& truth) {
  const Eigen::Matrix3d d = estimate.topLeftCorner<3, 3>() * truth.topLeftCorner<3, 3>().transpose();
  return Eigen::AngleAxisd(d).angle() * 180.0 / M_PI;
}

double translationError(const Eigen::Matrix4d& estimate, const Eigen::Matrix4d& truth) {
  return (estimate.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm();
}

namespace {
Eigen::Vector3d randomDirection(Random& random) {
  const double z = 2 * random.uniform() - 1, phi = 2 * M_PI * random.uniform();
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}
}  // namespace

Eigen::Matrix4d randomMotion(Random& random, double max_degrees, double max_offset) {
  const double angle = random.uniform() * max_degrees * M_PI / 180.0;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle, randomDirection(random)).toRotationMatrix();
  t.topRightCorner<3, 1>() = randomDirection(random) * (random.uniform() * max_offset);
  return t;
}

Cloud cropAlong(const Cloud& cloud, int axis, double from, double to) {
  float lo = INFINITY, hi = -INFINITY;
  for (const Point& p : cloud) {
    lo = std::min(lo, p.data[axis]);
    hi = std::max(hi, p.data[axis]);
  }
  Cloud out;
  for (const Point& p : cloud) {
    const double f = (p.data[axis] - lo) / std::max(1e-9f, hi - lo);
    if (f >= from && f <= to) out.push_back(p);
  }
  return out;
}

Cloud transformed(const Cloud& cloud, const Eigen::Matrix4d& t) {
  Cloud out = cloud;
  const Eigen::Matrix3f r = t.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f tr = t.topRightCorner<3, 1>().cast<float>();
  for (Point& p : out) {
    p.getVector3fMap() = r * p.getVector3fMap() + tr;
    p.getNormalVector3fMap() = r * p.getNormalVector3fMap();
  }
  return out;
}

}  // namespace kitchenmap::truth
