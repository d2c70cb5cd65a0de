#pragma once
// Line segments among edge points in a plane (Rusu et al., section IV-B): the edge points are
// clustered, each cluster yields WRANSAC line segments, the segments are clustered in direction
// space, and within a direction the collinear segments are joined into lines that remember
// where along their length they have support, so that a line grows beyond one cluster's border
// wherever another cluster continues it.
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace kitchenmap {

struct LineParams {
  double distance = 0.006;        // metres: WRANSAC band around a line
  double cluster_distance = 0.12; // metres: edge points this close belong to one cluster
  double min_length = 0.06;       // metres: shorter segments are dropped
  double max_gap = 0.12;          // metres: a segment's inliers break where they are further apart
  int min_points = 6;             // inliers of a segment at least
  int max_lines_per_cluster = 30;
  double direction_tolerance_deg = 6;  // segments this close in direction form one family
  double merge_distance = 0.012;  // metres: collinear segments this close across join into one line
  std::uint64_t seed = 1;
};

struct Segment2 {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  double weight = 0;  // the inliers' total weight
};

// A line of a direction family: the points x with normal . x = offset, where normal is the
// family's direction turned by +90 degrees, supported along direction . x on `support`
// (disjoint intervals, ascending).
struct Line2 {
  double offset = 0;
  std::vector<std::pair<double, double>> support;
  double weight = 0;
  // The share of [from, to] (along the direction) that is supported.
  double coverage(double from, double to) const;
};

struct LineFamily {
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit, the weighted mean of its segments
  std::vector<Line2> lines;                               // by rising offset
};

// `points` with `weights` (non-negative): the segments of every cluster.
std::vector<Segment2> fitSegments(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& weights,
                                  const LineParams& params);

// The segments clustered by direction (the family of the longest segment first) and joined into
// lines.
std::vector<LineFamily> groupIntoLines(const std::vector<Segment2>& segments, const LineParams& params);

}  // namespace kitchenmap
