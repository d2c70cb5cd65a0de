#include "segmentation/tabletop_objects.h"

#include <algorithm>
#include <cmath>

#include "core/statistics.h"
#include "segmentation/clusters.h"
#include "segmentation/concave_split.h"
#include "segmentation/flat_objects.h"
#include "segmentation/object_extent.h"

namespace kitchenmap {
namespace {

std::vector<std::uint32_t> originOf(const std::vector<std::uint32_t>& part, const std::vector<std::uint32_t>& origin) {
  std::vector<std::uint32_t> points;
  for (std::uint32_t k : part) points.push_back(origin[k]);
  return points;
}

// The height below which a point may be the surface's own noise: `surface_sigmas` times the
// robust spread of its points about its plane.
double noiseHeight(const Cloud& cloud, const SupportSurface& surface, const ObjectParams& params) {
  if (surface.points.empty()) return params.min_height;
  std::vector<double> distance;
  for (std::uint32_t i : surface.points) distance.push_back(std::abs(heightAbove(surface, cloud[i].getVector3fMap().cast<double>())));
  return params.surface_sigmas * 1.4826 * median(std::move(distance));
}

}  // namespace

ObjectCandidate objectOf(const Cloud& cloud, std::vector<std::uint32_t> points, std::size_t surface) {
  ObjectCandidate o;
  o.surface = surface;
  std::sort(points.begin(), points.end());
  for (std::uint32_t i : points) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    o.centroid += p;
    o.bbox.extend(p);
  }
  if (!points.empty()) o.centroid /= double(points.size());
  o.points = std::move(points);
  return o;
}

std::vector<ObjectCandidate> findObjectsOn(const Cloud& cloud, const std::vector<SupportSurface>& surfaces,
                                           const ObjectParams& params, int threads, const std::vector<char>& taken) {
  std::vector<ObjectCandidate> objects;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    const Eigen::Vector3d up = surfaces[s].plane.head<3>();
    // Where the surface ends and what stands on it begins: its noise, within [lowest_min_height,
    // min_height]. A fixed 3 cm loses every plate and the bottom of every object; a band as thin
    // as the noise allows keeps them.
    const double noise_height = noiseHeight(cloud, surfaces[s], params);
    const double min_height = std::clamp(noise_height, params.lowest_min_height, params.min_height);
    Cloud above;
    std::vector<std::uint32_t> origin;
    std::vector<double> height;
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
      if (!taken.empty() && taken[i]) continue;
      const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
      const double h = heightAbove(surfaces[s], p);
      if (h <= min_height || h > params.max_height || !insideOutline(surfaces[s].polygon, up, p)) continue;
      above.push_back(cloud[i]);
      origin.push_back(i);
      height.push_back(h);
    }
    std::vector<ObjectCandidate> on_surface;
    for (const auto& cluster : euclideanClusters(above, params.cluster_distance, threads)) {
      if (cluster.size() < params.min_points) continue;
      double lowest = 1e300;
      for (std::uint32_t k : cluster) lowest = std::min(lowest, height[k]);
      if (lowest > params.contact_distance) continue;  // floating: not standing on the surface
      for (const auto& part : splitAtConcaveFolds(above, cluster, params.split))
        if (part.size() >= params.min_points) on_surface.push_back(objectOf(cloud, originOf(part, origin), s));
    }
    addFlatObjects(cloud, surfaces[s], s, FlatBand{noise_height, min_height}, params, threads, taken, on_surface);
    for (ObjectCandidate& o : on_surface) {
      const ObjectExtent extent = objectExtent(cloud, o.points, surfaces[s].plane, params.extent);
      o.centroid = extent.centre;
      o.bbox = extent.bbox;
    }
    objects.insert(objects.end(), on_surface.begin(), on_surface.end());
  }
  return objects;
}

}  // namespace kitchenmap

