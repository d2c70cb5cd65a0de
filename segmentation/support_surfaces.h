#pragma once
// Horizontal support surfaces (Rusu et al., section IV): the ground plane and the tables, planes
// perpendicular to up found by WRANSAC (weighted by local planarity) among points whose normals
// point up, split into connected pieces, and kept as tables when their height above the ground
// lies in the table band and their area is large enough. Other horizontal pieces (shelves,
// seats) are reported too.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

struct SupportParams {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double min_table_height = 0.60, max_table_height = 1.00;  // metres above the ground
  double min_area = 0.06;         // square metres: the smallest table top (or piece) kept
  double max_tilt_deg = 10;       // a horizontal surface's normal lies within this of up
  double inlier_distance = 0.015; // metres: WRANSAC band around a plane
  double cell = 0.02;             // metres: grid for area, connectivity and the polygon
  int max_planes = 12;
  std::uint64_t seed = 1;
};

struct SupportSurface {
  Eigen::Vector4d plane = Eigen::Vector4d(0, 0, 1, 0);  // unit normal along up, n.p + d = 0
  double height = 0;                   // above the ground (or the plane's own offset when no ground)
  double area = 0;                     // square metres covered
  std::vector<std::uint32_t> points;   // indices into the cloud
  std::vector<Eigen::Vector3d> polygon;  // outline, counter-clockwise seen from above
};

struct SupportScene {
  std::optional<Eigen::Vector4d> ground;  // unit normal up
  std::vector<SupportSurface> tables;     // by falling area
  std::vector<SupportSurface> others;     // horizontal pieces outside the table band
};

// Needs normals. Every horizontal piece of at least min_area, by falling area (height: the
// plane's offset along up).
std::vector<SupportSurface> findHorizontalPieces(const Cloud& cloud, const SupportParams& params);

// Needs normals. `ground`: a known ground plane (else the lowest of the large pieces).
SupportScene findSupportSurfaces(const Cloud& cloud, const SupportParams& params,
                                 const std::optional<Eigen::Vector4d>& ground = std::nullopt);

// The convex outline of points projected on the plane with unit normal `up` through them,
// counter-clockwise seen from above, at the height `height` along up.
std::vector<Eigen::Vector3d> outlineOnPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up,
                                            double offset);

// The unit normal of the cloud's dominant plane (WRANSAC, 1 cm band, on up to 50,000 evenly
// spread points), turned towards the sensor at the origin: the up direction of a table-top view,
// or the floor's normal in a scan dominated by the floor.
Eigen::Vector3d dominantPlaneNormal(const Cloud& cloud, std::uint64_t seed);

// Whether `p` projected along `up` falls inside the outline.
bool insideOutline(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& up, const Eigen::Vector3d& p);

}  // namespace kitchenmap
