#include "simulation/sensor.h"

#include <cmath>
#include <optional>

#include "core/parallel.h"
#include "core/random.h"
#include "simulation/detail/draws.h"

namespace kitchenmap::sim {
namespace {

// The ray of grid cell (column, row) in the sensor frame, unit length.
Eigen::Vector3d rayDirection(const SensorParams& p, int column, int row) {
  const double h = p.horizontal_fov_deg * M_PI / 180, v = p.vertical_fov_deg * M_PI / 180;
  const double s = (column + 0.5) / p.columns - 0.5, t = (row + 0.5) / p.rows - 0.5;
  if (p.kind == SensorKind::Camera)
    return Eigen::Vector3d(2 * s * std::tan(h / 2), 2 * t * std::tan(v / 2), 1).normalized();
  const double azimuth = s * h, elevation = -t * v;
  return {std::sin(azimuth) * std::cos(elevation), -std::sin(elevation), std::cos(azimuth) * std::cos(elevation)};
}

struct RayReturn {
  std::optional<Hit> hit;
  Eigen::Vector3d direction;  // sensor frame
};

Point makePoint(const Eigen::Vector3d& p, const std::array<std::uint8_t, 3>& colour, bool with_colour) {
  Point q;
  q.getVector3fMap() = p.cast<float>();
  q.r = with_colour ? colour[0] : 0;
  q.g = with_colour ? colour[1] : 0;
  q.b = with_colour ? colour[2] : 0;
  q.a = 255;
  q.normal_x = q.normal_y = q.normal_z = q.curvature = std::numeric_limits<float>::quiet_NaN();
  return q;
}

}  // namespace

SensorParams laserSensor() {
  SensorParams p;
  p.kind = SensorKind::Laser;
  p.columns = 500;
  // The tilt sweeps 120 degrees in lines 0.2 degrees apart: from the path's poses (1.2-1.6 m
  // high, looking 25-35 degrees down, 2.0-2.2 m before the base row) it reaches from the floor
  // in front of the row up past the wall cabinets' tops at 2.15 m. A 60 degree sweep ended at
  // 1.90-2.05 m there, so no scan saw those fronts whole.
  p.rows = 600;
  p.horizontal_fov_deg = 100;
  p.vertical_fov_deg = 120;
  p.max_range = 8.0;
  p.noise_base = 0.002;
  p.noise_quadratic = 0.0003;
  p.mixed_pixel_probability = 0.5;
  p.color = false;
  return p;
}

SimulatedView simulateView(const Raycaster& caster, const Kitchen& kitchen, const Eigen::Isometry3d& pose,
                           const SensorParams& p, std::uint64_t seed, std::uint64_t view) {
  const int n = p.columns * p.rows;
  std::vector<RayReturn> returns(static_cast<std::size_t>(n));
  const Eigen::Vector3d origin = pose.translation();
#pragma omp parallel for schedule(dynamic, 4) num_threads(threadCount(0))
  for (int row = 0; row < p.rows; ++row)
    for (int col = 0; col < p.columns; ++col) {
      RayReturn& r = returns[std::size_t(row * p.columns + col)];
      r.direction = rayDirection(p, col, row);
      r.hit = caster.cast(origin, pose.linear() * r.direction, p.max_range);
    }
  SimulatedView out;
  auto part_of = [&](const Hit& h) { return kitchen.mesh.face_part[h.face]; };
  for (int i = 0; i < n; ++i) {
    const RayReturn& r = returns[std::size_t(i)];
    if (!r.hit) continue;
    Random random(seed, view * 10000019ull + std::uint64_t(i));
    const int part = part_of(*r.hit);
    const auto& colour = kitchen.parts[std::size_t(part)].color;
    const double cos_incidence = std::abs((pose.linear() * r.direction).dot(r.hit->normal));
    const double darkness = 1.0 - (0.299 * colour[0] + 0.587 * colour[1] + 0.114 * colour[2]) / 255.0;
    if (cos_incidence < p.grazing_cos || random.uniform() < p.dark_dropout * darkness * darkness) continue;
    double range = r.hit->range;
    int label = part;
    // A mixed pixel: the return blends this surface with the one next to it across a jump.
    const int col = i % p.columns;
    const int neighbour = col + 1 < p.columns ? i + 1 : i - 1;
    const auto& other = returns[std::size_t(neighbour)].hit;
    const double other_range = other ? other->range : p.max_range;
    if (std::abs(other_range - range) > p.discontinuity && random.uniform() < p.mixed_pixel_probability) {
      range += random.uniform() * (other_range - range);
      label = -1;
    }
    if (random.uniform() < p.sparse_outliers) {
      range = 0.3 + random.uniform() * (p.max_range - 0.3);
      label = -1;
    }
    range += (p.noise_base + p.noise_quadratic * range * range) * random.gaussian();
    out.cloud.push_back(makePoint(r.direction * range, colour, p.color));
    out.labels.push_back(label);
  }
  // Small dense clusters floating a few centimetres in front of surfaces seen (dust, reflections).
  Random clusters(seed, view * 10000019ull + std::uint64_t(n) + 1);
  const std::size_t surface_points = out.cloud.size();
  for (int c = 0; c < p.outlier_clusters && surface_points > 0; ++c) {
    const Eigen::Vector3d anchor = out.cloud[std::size_t(clusters.uniform() * double(surface_points))].getVector3fMap().cast<double>();
    const Eigen::Vector3d centre = anchor - anchor.normalized() * p.cluster_offset;
    for (int k = 0; k < p.cluster_points; ++k) {
      const Eigen::Vector3d offset = kitchenmap::detail::gaussianVector(clusters);
      out.cloud.push_back(makePoint(centre + offset * (p.cluster_radius / 2), {128, 128, 128}, p.color));
      out.labels.push_back(-1);
    }
  }
  out.cloud.width = std::uint32_t(out.cloud.size());
  out.cloud.height = 1;
  return out;
}

}  // namespace kitchenmap::sim
