#pragma once
// Horizontal support surfaces (Rusu et al., section IV): the ground plane and the tables, plane
// pieces perpendicular to up (segmentation/plane_pieces.h) kept as tables when their height above
// the ground lies in the table band and their area is large enough. Other horizontal pieces
// (shelves, seats) are reported too.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"
#include "segmentation/plane_pieces.h"

namespace kitchenmap {

struct SupportParams {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double min_table_height = 0.60, max_table_height = 1.00;  // metres above the ground
  double max_shelf_spacing = 0.45;  // metres: a piece with another over most of it this close above is a shelf
  double max_doubled_gap = 0.03;    // metres: a smaller piece this close in height under most of a larger one's
                                    // outline is the same surface seen doubled, and left out
  PlanePieceParams planes;        // the horizontal pieces (planes.direction is taken from up)
};

struct SupportSurface {
  Eigen::Vector4d plane = Eigen::Vector4d(0, 0, 1, 0);  // unit normal along up, n.p + d = 0
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // its points' mean, on its plane: where the height is read
  double height = 0;                   // of its centre above the ground (or along up when no ground)
  double area = 0;                     // square metres covered
  std::vector<std::uint32_t> points;   // indices into the cloud
  std::vector<Eigen::Vector3d> polygon;  // convex outline, counter-clockwise seen from above (what stands inside)
  std::vector<Eigen::Vector3d> boundary; // concave outline, counter-clockwise (the top's shape); may be empty
  std::string kind = "table";          // tables: "table" (free-standing) or "counter" (on cabinets)
};

struct SupportScene {
  std::optional<Eigen::Vector4d> ground;  // unit normal up
  std::vector<SupportSurface> tables;     // by falling area
  std::vector<SupportSurface> shelves;    // pieces with another piece close above (no room to work on them)
  std::vector<SupportSurface> others;     // other horizontal pieces outside the table band
};

// Signed height of `p` above the surface's plane.
inline double heightAbove(const SupportSurface& surface, const Eigen::Vector3d& p) {
  return surface.plane.head<3>().dot(p) + surface.plane[3];
}

// Needs normals. Every horizontal piece of at least min_area, by falling area (height: its
// centre's along up).
std::vector<SupportSurface> findHorizontalPieces(const Cloud& cloud, const SupportParams& params);

// Needs normals. The ground alone: the lowest of the large horizontal pieces (at least 30% of
// the largest one's area), as findSupportSurfaces takes it.
std::optional<Eigen::Vector4d> findGround(const Cloud& cloud, const SupportParams& params);

// Needs normals. `ground`: a known ground plane (else findGround's).
SupportScene findSupportSurfaces(const Cloud& cloud, const SupportParams& params,
                                 const std::optional<Eigen::Vector4d>& ground = std::nullopt);

// The unit normal of the cloud's dominant plane (WRANSAC, 1 cm band, on up to 50,000 evenly
// spread points), turned towards the sensor at the origin: the up direction of a table-top view,
// or the floor's normal in a scan dominated by the floor.
Eigen::Vector3d dominantPlaneNormal(const Cloud& cloud, std::uint64_t seed);

}  // namespace kitchenmap
