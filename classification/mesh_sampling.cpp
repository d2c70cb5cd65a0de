#include "classification/mesh_sampling.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "simulation/raycaster.h"

namespace kitchenmap {

Cloud sampleSurface(const sim::TriangleMesh& mesh, double step, double noise, Random& random) {
  Cloud out;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const auto [a, b, c, cross] = sim::faceOf(mesh, f);
    const double area = cross.norm() / 2;
    if (!(area > 0)) continue;
    const Eigen::Vector3d normal = cross.normalized();
    const double expected = area / (step * step);
    const int count = int(expected) + (random.uniform() < expected - std::floor(expected));
    for (int k = 0; k < count; ++k) {
      double u = random.uniform(), v = random.uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const double offset = noise * random.gaussian();
      Point p;
      p.getVector3fMap() = (a + u * (b - a) + v * (c - a) + offset * normal).cast<float>();
      out.push_back(p);
    }
  }
  return out;
}

double keptShareBetween(double min_share, double max_share, Random& random) {
  return min_share < max_share ? min_share + (max_share - min_share) * random.uniform() : max_share;
}

Cloud partialView(const sim::TriangleMesh& mesh, const ViewParams& p, Random& random) {
  const Eigen::AlignedBox3d box = sim::bounds(mesh);
  const Eigen::Vector3d centre = box.center();
  const double radius = box.sizes().norm() / 2;
  const double azimuth = 2 * M_PI * random.uniform();
  const double elevation = (p.min_elevation_deg + (p.max_elevation_deg - p.min_elevation_deg) * random.uniform()) * M_PI / 180;
  const Eigen::Vector3d eye = centre + p.distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                     std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  // A square grid of rays covering the object's bounding sphere.
  const Eigen::Vector3d forward = (centre - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized(), down = forward.cross(right);
  const int half = int(std::ceil(radius / p.step));
  const sim::Raycaster caster(mesh);
  Cloud hits;
  std::vector<int> row;  // of each hit
  for (int j = -half; j <= half; ++j)
    for (int i = -half; i <= half; ++i) {
      const Eigen::Vector3d direction = (forward * p.distance + right * (i * p.step) + down * (j * p.step)).normalized();
      const auto hit = caster.cast(eye, direction, p.distance + 2 * radius);
      if (!hit) continue;
      const double range = hit->range + p.noise * random.gaussian();
      Point q;
      q.getVector3fMap() = (eye + range * direction).cast<float>();
      hits.push_back(q);
      row.push_back(j);
    }
  if (hits.empty() || p.kept_share >= 1) return hits;
  // Rows count downwards: the upper edge keeps the lowest `kept_share` of the rows the object fills.
  const auto [top, bottom] = std::minmax_element(row.begin(), row.end());
  const double edge = *bottom - p.kept_share * (*bottom - *top);
  Cloud out;
  for (std::size_t k = 0; k < hits.size(); ++k)
    if (row[k] >= edge) out.push_back(hits[k]);
  return out;
}

}  // namespace kitchenmap
