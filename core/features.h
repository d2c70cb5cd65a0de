#pragma once
// Per-point feature flags of the acquisition stage: boundary points (a large gap in the angles of
// the neighbours around the normal) and edge points (curvature above mu + d_F * sigma).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

struct BoundaryParams {
  int neighbours = 20;                  // k nearest neighbours looked at
  double radius = 0.0;                  // metres; > 0 uses a radius instead of k
  double angle_threshold = 1.5707963;   // radians; a larger gap makes a boundary point (pi/2)
  int threads = 0;
};

struct EdgeParams {
  double stddev_multiplier = 1.0;  // d_F: curvature above mean + d_F * stddev is an edge
};

// Needs normals. A point without a finite normal is never a boundary point.
std::vector<bool> findBoundaryPoints(const Cloud& cloud, const BoundaryParams& params);

struct EdgeResult {
  std::vector<bool> edge;
  double mean_curvature = 0;
  double stddev = 0;
  double threshold = 0;
};
// Needs curvature. Non-finite curvature is ignored in the statistics and never an edge.
EdgeResult findEdgePoints(const Cloud& cloud, const EdgeParams& params);

std::size_t countSet(const std::vector<bool>& flags);

// The largest angle (radians) between consecutive directions of `offsets` (from a point to its
// neighbours) projected on the plane with unit `normal`; 2 pi when fewer than two neighbours lie
// off the normal's line. Small: the point is surrounded; large: it lies on a border.
double largestAngleGap(const Eigen::Vector3d& normal, const std::vector<Eigen::Vector3d>& offsets);

}  // namespace kitchenmap
