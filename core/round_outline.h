#pragma once
// Where the axis of an object's sides lies, seen from above, when it is round: a solid of
// revolution about an upright axis (a can, a bottle, a bowl, a mug), its radius free to change
// with height. Fitted to its sideways-facing points, one centre for all heights and one radius per
// height slice, and kept when they lie close to it, span enough of it and face away from it (two
// faces of a box meeting at a corner lie close to a wide circle too, but each face's normal is one
// direction, not the radius). The object stage finds an object's axis with it; training tells
// with it which classes are round.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace kitchenmap {

// A point on an object's side, in the plane of the surface it stands on, with the in-plane part
// of its normal and its height above the surface.
struct SidePoint {
  Eigen::Vector2d position, normal;
  double height = 0;
};

struct RoundAxis {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;  // the widest slice's
};

struct RoundOutlineParams {
  double side_angle = 30;             // degrees off horizontal: a point's normal facing sideways (a side point)
  double slice_height = 0.01;         // metres: one radius per slice this tall
  std::size_t min_side_points = 20;
  double max_residual_share = 0.15;   // RMS distance of the side points to their slice's circle, over its radius
  double min_arc = 60;                // degrees round the axis the side points must span
  double max_normal_deviation = 8;    // degrees: median angle between a side point's normal and its radius
  double max_radius = 0.25;           // metres: no object of daily use is wider
  // Seen from one side: the length of the mean of the side points' unit normals, at least (a half
  // cylinder seen from in front: about 0.8; seen all round: 0).
  double min_one_side_facing = 0.4;
};

// The axis the side points lie round, when they do as `params` ask.
std::optional<RoundAxis> roundOutline(const std::vector<SidePoint>& side, const RoundOutlineParams& params);

// The axis of an object known to be round, from points seen on one side of it through range noise
// (that a fit would take for a smaller circle nearer the sensor): across the direction its normals
// face on average, the axis lies midway between its outermost points, and their half-distance is
// the radius of each slice; along it, the axis lies a radius's chord behind each point, the median
// over the points. None when the normals face no one way (seen all round) or too few points.
std::optional<RoundAxis> roundAxisSeenFromOneSide(const std::vector<SidePoint>& side, const RoundOutlineParams& params);

}  // namespace kitchenmap
