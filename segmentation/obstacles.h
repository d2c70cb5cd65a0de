#pragma once
// Obstacles: everything else that stands on the ground (chairs, table legs, bins, appliances).
// Once the furniture is known, the model points that no part of it explains - not on the ground,
// a wall, a table, a shelf, a front or an object, and outside the bodies behind them (a front's
// cabinet down to its plinth, a shelf unit's frame, a table top's edge) - are clustered by
// Euclidean distance; a cluster that reaches down near the ground is an obstacle, with an
// oriented box around it from the ground up.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "segmentation/fronts.h"
#include "segmentation/support_surfaces.h"
#include "segmentation/tabletop_objects.h"

namespace kitchenmap {

struct ObstacleParams {
  double min_height = 0.05;        // metres above the ground: lower points are the floor
  double min_top = 0.10;           // metres: an obstacle rises at least this high (lower clusters are floor noise)
  double max_ground_gap = 0.50;    // metres: an obstacle's lowest point is at most this high (it stands on the
                                   // ground; its lower part may be hidden, a chair's legs under its seat)
  double cluster_distance = 0.05;  // metres: points closer than this belong to one obstacle
  std::size_t min_points = 300;    // fewer points are noise (at 5 mm voxels, one face of 8 x 10 cm)
  double margin = 0.05;            // metres around a piece of furniture's body that still belong to it
  double default_depth = 0.60;     // metres behind a front whose wall was not seen (a base cabinet's depth)
  double low_front = 0.30;         // metres: a front whose bottom is this close to the ground has a plinth under it
  double table_edge = 0.06;        // metres under a table top that are still its edge
  double shelf_headroom = 0.45;    // metres above a shelf unit's top board that are still its frame
};

// What the obstacles are found around (references into the environment model).
struct KnownFurniture {
  const std::vector<SupportSurface>& tables;
  const std::vector<SupportSurface>& shelves;
  const std::vector<DetectedFront>& fronts;
  const std::vector<ObjectCandidate>& objects;
  const std::vector<char>& at_walls;  // one flag per point (pointsAtWalls)
};

struct Obstacle {
  std::vector<std::uint32_t> points;  // indices into the cloud, ascending
  // The box stands on the ground (a chair's hidden legs included).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // box centre; z up, x along the footprint's longer axis
  Eigen::Vector3d dimensions = Eigen::Vector3d::Zero();    // formats.md order: extents along x, z, y
  Eigen::AlignedBox3d bbox;           // axis-aligned, in the cloud's frame
};

// `ground`: unit normal up, n.p + d = 0.
std::vector<Obstacle> findObstacles(const Cloud& cloud, const Eigen::Vector4d& ground, const KnownFurniture& known,
                                    const ObstacleParams& params, int threads = 0);

}  // namespace kitchenmap
