#pragma once
// Walls: the vertical planes that bound the room. The vertical plane pieces (findVerticalPieces)
// that fronts have not taken are grouped by their plane, where they lie side by side or one
// above the other. A group is a wall when it bounds the model - almost nothing lies behind it -
// and its free points rise over `min_bounding_height` (a wall the sensor saw only the foot of
// too), or when they rise over `min_height` along at least `min_width` (a wall with the next room
// seen behind it). A front row, a cabinet's or shelf unit's side, a chair's back are neither.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"
#include "segmentation/fronts.h"
#include "segmentation/plane_pieces.h"

namespace kitchenmap {

struct WallParams {
  double min_bounding_height = 0.3;   // metres the free points of a plane that bounds the model span along up:
  double max_behind_share = 0.01;     // at most this share of the model's points lie ...
  double behind_depth = 0.15;         // ... farther behind it than this (metres; nearer ones are its noise)
  double min_height = 1.2;            // metres of span, and ...
  double min_width = 1.0;             // ... metres along it, of a wall that does not bound the model (a partition)
  double same_plane_distance = 0.05;  // metres between the offsets of two pieces of one wall
  double same_plane_angle_deg = 10;   // degrees between their normals ...
  double max_gap = 0.5;               // ... and metres between their outlines along the wall
  double band = 0.04;                 // metres in front of a wall that are still it (noise, skirting), at least;
                                      // twice its plane's noise band where that is wider
};

struct Wall {
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // unit normal into the room (towards the model's centre)
  std::vector<std::uint32_t> points;  // model points on the wall's pieces and not on fronts, ascending
  double from = 0, to = 0;            // metres: its pieces' extent along up x normal
  double band = 0;                    // metres in front of it that are still it
  bool bounding = false;              // it bounds the model, so it runs on along its plane beyond its pieces
};

std::vector<Wall> findWalls(const Cloud& cloud, const std::vector<PlanePiece>& vertical,
                            const std::vector<DetectedFront>& fronts, const Eigen::Vector3d& up, const WallParams& params);

// Fronts found on a wall's plane are none (no cabinet stands behind them; what looked like a
// handle was a socket or a switch): they leave `fronts`, and their points join the wall.
void dropFrontsOnWalls(std::vector<DetectedFront>& fronts, std::vector<Wall>& walls, const Eigen::Vector3d& up,
                       const WallParams& params);

// One flag per point: on a wall (within its band in front of it or `behind_depth` behind it) along
// its extent, or anywhere along its plane when it bounds the model.
std::vector<char> pointsAtWalls(const Cloud& cloud, const std::vector<Wall>& walls, const Eigen::Vector3d& up,
                                const WallParams& params);

}  // namespace kitchenmap
