#pragma once
// Environment modelling on one registered cloud, the stages of section IV in order: up, ground
// and tables (or, for a table-top view, the dominant plane under the objects), cupboard and
// drawer fronts with how they open (compared with the same place with fronts opened, when given),
// the walls, the objects standing on the tables, and the obstacles: everything else that stands
// on the ground.
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "segmentation/articulation.h"
#include "segmentation/fronts.h"
#include "segmentation/obstacles.h"
#include "segmentation/support_surfaces.h"
#include "segmentation/tabletop_objects.h"
#include "segmentation/walls.h"

namespace kitchenmap {

struct EnvironmentParams {
  bool tabletop = false;      // a single table-top view: up is the dominant plane's normal, which is the table
  SupportParams support;      // support.up: the up direction otherwise
  std::optional<Eigen::Vector4d> ground;  // a known ground plane (unit normal up); else the lowest large horizontal piece
  // The sensors of the scans fused into the model, where known (with the model's `views`): what
  // they could not have seen below an object tells that it stands (tabletop_objects.h).
  std::vector<Viewpoint> viewpoints;
  FrontParams fronts;
  ArticulationParams articulation;
  ObjectParams objects;
  WallParams walls;
  ObstacleParams obstacles;
  std::uint64_t seed = 1;     // of every random choice (passed to the stages)
  int threads = 0;
};

struct EnvironmentModel {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::optional<Eigen::Vector4d> ground;
  std::vector<SupportSurface> tables;       // and counters (kind)
  std::vector<SupportSurface> shelves;
  std::vector<DetectedFront> fronts;
  std::vector<Articulation> articulations;  // one per front: observed, or implied by its class
  std::vector<ObjectCandidate> objects;
  std::vector<Wall> walls;
  std::vector<Obstacle> obstacles;          // found only where the ground is known
  Eigen::AlignedBox3d bounds;
};

// Needs normals. `model.views`, where known, tells the handles on fronts from what only some of
// the scans saw there. `open`: the same place with some fronts opened, in the same frame.
EnvironmentModel modelEnvironment(const CloudData& model, const EnvironmentParams& params, const CloudData* open = nullptr);

}  // namespace kitchenmap
