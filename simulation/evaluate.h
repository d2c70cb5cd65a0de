#pragma once
// Scores a semantic map (or a segments.json, formats.md section 2) against a simulator ground
// truth (docs/ground_truth.md): fronts matched at in-plane rectangle IoU >= 0.5 (recall over the
// fronts the scans saw at least half of), door/drawer and articulation accuracy (also over the
// fronts the session opened), corner error, tables, objects (centroid within 5 cm; recall over the
// objects the scans hit often enough), obstacles
// (box centre within the true box) and, where the map has scans, the registration error per
// scan. A map not in the world frame is aligned to it first from its fronts.
#include <nlohmann/json.hpp>

namespace kitchenmap::sim {

struct EvaluationParams {
  double min_front_iou = 0.5;
  double min_visible_share = 0.5;     // true fronts the scans saw less of do not count against recall
  double max_normal_angle_deg = 30;   // a map front must face the same way ...
  double max_plane_distance = 0.10;   // ... and lie this close to the true front's plane (m)
  double max_table_distance = 0.5;    // m between polygon centroids (horizontal)
  double max_shelf_distance = 0.3;    // m between polygon centroids (horizontal) of a shelf board
  double max_object_distance = 0.05;  // m between centroids
  double obstacle_margin = 0.10;      // m around a true obstacle's box that a map obstacle's centre may miss it by
  int min_obstacle_points = 200;      // true obstacles the closed-state scans hit less often do not count against recall
  int min_object_points = 100;        // likewise true objects (a mug behind a bottle in every view)
};

// Returns the scores as one JSON object (see docs/ground_truth.md for the keys).
// InputError (naming `map_name`) when the map lacks the section-2 structure.
nlohmann::json evaluateMap(const nlohmann::json& truth, const nlohmann::json& map, const std::string& map_name,
                           const EvaluationParams& params = {});

}  // namespace kitchenmap::sim
