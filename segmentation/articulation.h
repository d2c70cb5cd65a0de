#pragma once
// How fronts open (Rusu et al., section IV-B): the same kitchen seen with fronts closed and with
// some opened, both registered in one frame. A front whose rectangle is no longer occupied in the
// open state has moved; its rectangle is then looked for at every pose of two motions - pulled
// out along its normal (a drawer) and swung about its left or right edge (a door) - and the pose
// that the open-state points cover best tells the motion, the hinge side and how far it opened.
// A front that did not move gets the motion its class implies, marked as not observed.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"
#include "segmentation/fronts.h"

namespace kitchenmap {

struct ArticulationParams {
  double sample_step = 0.02;       // metres between the samples of a front's rectangle
  double match_distance = 0.02;    // metres: a sample is covered by an open-state point this close
  double moved_share = 0.5;        // moved: in the open state at most this share of the closed pose is covered ...
  double min_cover = 0.35;         // ... and the best opened pose is covered at least this much
  double max_pull = 0.60;          // metres: drawer poses searched up to this far out
  double pull_step = 0.01;
  double max_angle_deg = 120;      // door poses searched up to this angle
  double angle_step_deg = 3;
  double door_limit_rad = 1.75;    // the limit given to a door whose full swing was not seen ...
  double drawer_limit = 0.45;      // ... and to a drawer (metres), when not observed
};

struct Articulation {
  std::string type;               // "revolute" or "prismatic"
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // hinge axis (a positive angle opens) or pull direction
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(); // a point on the hinge (revolute)
  std::array<double, 2> limits{0, 0};
  bool observed = false;          // true: measured by comparing the states
  double opening = 0;             // observed: the angle (rad) or pull (m) seen in the open state
  double cover = 0;               // observed: share of the opened pose's samples covered
};

// The motion a front's class and handle imply: a drawer pulls out along its normal; a door turns
// about the edge away from its handle (the left edge without one).
Articulation impliedArticulation(const DetectedFront& front, const ArticulationParams& params);

// Per front (found in `closed`): the observed motion when it moved between `closed` and `open`
// (both in one frame), else std::nullopt.
std::vector<std::optional<Articulation>> observeArticulations(const std::vector<DetectedFront>& fronts, const Cloud& closed,
                                                              const Cloud& open, const ArticulationParams& params);

}  // namespace kitchenmap
