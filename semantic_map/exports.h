#pragma once
// The exports planners read beside semantic_map.json: the obstacle OctoMap and the URDF of the
// furniture that moves (the plan for people is in plan.h).
#include <string>

#include <nlohmann/json.hpp>

#include "core/cloud.h"

namespace kitchenmap {

// The occupied space of `points` (all but `skip[i]`) as an OctoMap binary tree (.bt), atomically.
void writeObstacleOctomap(const std::string& path, const Cloud& points, const std::vector<bool>& skip, double resolution);

// A URDF robot "kitchen": a fixed base, each table/counter a fixed box link, each door a link on a
// revolute joint about its hinge and each drawer one on a prismatic joint, with their limits.
std::string kitchenUrdf(const nlohmann::json& map);


}  // namespace kitchenmap
