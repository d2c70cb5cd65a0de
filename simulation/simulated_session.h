#pragma once
// A simulated recorded session exactly as a user would bring one (formats.md section 1), plus
// its ground truth: SESSION/session.json, scan_NNN.pcd (sensor frame), scan_NNN.labels (the Part
// id each point hit, one per line, -1 for outliers), and ground_truth.json (docs/ground_truth.md).
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "simulation/kitchen.h"
#include "simulation/sensor.h"

namespace kitchenmap::sim {

struct SimulationParams {
  KitchenParams kitchen;
  SensorParams sensor;
  int views = 4;              // poses on the path (3-32), consecutive views overlapping >= 50%
  bool hide_poses = false;    // write "sensor_pose": null
  // With kitchen.open_fronts set, the path is walked twice: closed, then with those fronts open
  // (scans of state "open").
  std::uint64_t seed = 1;
};

// The sensor poses of the path (sensor frame -> world), 1.2-1.6 m high, facing the cabinets,
// at most 0.6 m apart along the row.
std::vector<Eigen::Isometry3d> sensorPath(const Kitchen& kitchen, int views, std::uint64_t seed);

// The ground truth document of a kitchen and its scans.
nlohmann::json groundTruthJson(const Kitchen& kitchen, const std::vector<std::string>& files,
                               const std::vector<Eigen::Isometry3d>& poses, const std::vector<std::string>& states);

struct SimulationSummary {
  std::size_t views = 0, points = 0;
  double seconds_per_view = 0, seconds = 0;
};

// Writes the session into `out_dir` (created when missing), every file atomically.
SimulationSummary simulateSession(const SimulationParams& params, const std::string& out_dir);

}  // namespace kitchenmap::sim
