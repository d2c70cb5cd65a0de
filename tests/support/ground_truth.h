#pragma once
// Registration ground truth shared by the tests and the benchmarks: the Stanford scanner's pose
// files, error measures, random starts, and overlapping crops of one cloud.
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "core/random.h"

namespace kitchenmap::truth {

// A Stanford `.conf` file: each "bmesh FILE tx ty tz qx qy qz qw" line gives the pose that maps
// the scan into the common frame, p_world = R(qx, qy, qz, -qw) p + t (the rotation as written is
// the transpose; see ../shared/data/README.md).
std::map<std::string, Eigen::Isometry3d> readStanfordConf(const std::string& path);

double rotationErrorDegrees(const Eigen::Matrix4d& estimate, const Eigen::Matrix4d& truth);
double translationError(const Eigen::Matrix4d& estimate, const Eigen::Matrix4d& truth);

// A rotation about a random axis by a uniform angle up to `max_degrees`, and a translation in a
// random direction of uniform length up to `max_offset` metres.
Eigen::Matrix4d randomMotion(Random& random, double max_degrees, double max_offset);

// The points whose coordinate along `axis` (0 x, 1 y, 2 z) lies within the `from`..`to`
// fractions of the cloud's extent along it: two crops with overlapping ranges overlap.
Cloud cropAlong(const Cloud& cloud, int axis, double from, double to);

Cloud transformed(const Cloud& cloud, const Eigen::Matrix4d& t);

}  // namespace kitchenmap::truth
