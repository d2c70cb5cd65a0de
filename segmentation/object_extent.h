#pragma once
// Where an object on a support surface stands and how far it reaches, from the part of it that a
// sensor saw. The centroid of the points seen lies towards the sensor (a can seen from one side:
// by about half its radius), so a planner reaching for it would miss its axis. Most objects of
// daily use are round: where the points that face sideways lie on one circle about an upright
// axis, the centre is the circle's and the object reaches round it. Other objects keep the middle
// of their points' extent. Upright, an object reaches from the surface to its highest point.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"

namespace kitchenmap {

struct ExtentParams {
  double side_angle = 30;          // degrees off horizontal: a point's normal facing sideways
  std::size_t min_side_points = 20;
  double max_residual_share = 0.15;  // of the radius: RMS distance of the side points to the circle
  double min_arc = 60;             // degrees of the circle the side points must span
  double max_radius = 0.25;        // metres: no object of daily use is wider
};

struct ObjectExtent {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the middle of the whole, halfway up
  Eigen::AlignedBox3d bbox;  // the points seen, their feet on the surface and, round, the circle
  double radius = 0;         // of a round object, else 0
};

// `plane`: the surface's, unit normal up (n.p + d = 0). Needs normals; `points` not empty.
ObjectExtent objectExtent(const Cloud& cloud, const std::vector<std::uint32_t>& points, const Eigen::Vector4d& plane,
                          const ExtentParams& params = {});

}  // namespace kitchenmap
