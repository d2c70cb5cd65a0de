#pragma once
// Sensor models over the ray caster: an RGB-D/stereo camera (a pinhole grid of rays) and a
// tilting laser (a grid in azimuth and elevation), with range noise growing with range, mixed
// pixels at depth discontinuities, sparse outliers and small outlier clusters, dropout on dark
// or grazing surfaces, and a maximum range. Points come in the sensor frame (x right, y down,
// z forward), each labelled with the part it hit.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "simulation/kitchen.h"
#include "simulation/raycaster.h"

namespace kitchenmap::sim {

enum class SensorKind { Camera, Laser };

struct SensorParams {
  SensorKind kind = SensorKind::Camera;
  int columns = 640, rows = 480;         // pixels (camera) or beams per line x lines (laser)
  double horizontal_fov_deg = 58, vertical_fov_deg = 45;
  double max_range = 4.0;                // metres
  double noise_base = 0.0015;            // metres: range noise sigma = base + quadratic * r^2
  double noise_quadratic = 0.0025;       // metres per square metre (structured light grows so)
  double mixed_pixel_probability = 0.3;  // of a ray at a depth discontinuity
  double discontinuity = 0.05;           // metres of range jump between neighbouring rays
  double sparse_outliers = 0.002;        // share of rays returning a random range
  int outlier_clusters = 3;              // small dense clusters floating off surfaces
  int cluster_points = 40;
  double cluster_radius = 0.01, cluster_offset = 0.03;  // metres
  double dark_dropout = 0.6;             // chance of no return from a black surface
  double grazing_cos = 0.08;             // |cos incidence| below this returns nothing
  bool color = true;                     // false: a colourless laser scan
};

// The laser defaults: wider field, less noise, longer range, no colour.
SensorParams laserSensor();

struct SimulatedView {
  Cloud cloud;                  // sensor frame
  std::vector<int> labels;      // per point: the Part id it hit, -1 for outliers
};

// Deterministic for (seed, view).
SimulatedView simulateView(const Raycaster& caster, const Kitchen& kitchen, const Eigen::Isometry3d& sensor_pose,
                           const SensorParams& params, std::uint64_t seed, std::uint64_t view);

}  // namespace kitchenmap::sim
