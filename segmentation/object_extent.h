#pragma once
// Where an object on a support surface stands and how far it reaches, from the part of it that a
// sensor saw. The centroid of the points seen lies towards the sensor (a can seen from one side:
// by about half its radius), so a planner reaching for it would miss its axis. Most objects of
// daily use are round: where the points that face sideways lie round one upright axis
// (core/round_outline.h), the centre is on the axis and the object reaches round it. An object
// known to be round (by its class) whose points are too noisy for that fit takes its axis from
// the part seen from one side. Other objects keep the middle of their points' extent. Upright,
// an object reaches from the surface to its highest point.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "core/round_outline.h"

namespace kitchenmap {

struct ExtentParams {
  RoundOutlineParams round;  // its side_angle tells the points on the object's sides
};

struct ObjectExtent {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the middle of the whole, halfway up
  Eigen::AlignedBox3d bbox;  // the points seen, their feet on the surface and, round, the circle
  double radius = 0;         // of a round object, else 0
};

enum class KnownShape { Unknown, Round };

// `plane`: the surface's, unit normal up (n.p + d = 0). Needs normals; `points` not empty.
ObjectExtent objectExtent(const Cloud& cloud, const std::vector<std::uint32_t>& points, const Eigen::Vector4d& plane,
                          const ExtentParams& params = {}, KnownShape shape = KnownShape::Unknown);

}  // namespace kitchenmap
