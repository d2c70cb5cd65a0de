#include "segmentation/tabletop_objects.h"

#include <algorithm>
#include <cmath>

#include "core/statistics.h"
#include "segmentation/clusters.h"
#include "segmentation/concave_split.h"

namespace kitchenmap {
namespace {

ObjectCandidate candidateOf(const Cloud& above, const std::vector<std::uint32_t>& part, const std::vector<std::uint32_t>& origin,
                            std::size_t surface) {
  ObjectCandidate o;
  o.surface = surface;
  for (std::uint32_t k : part) {
    o.points.push_back(origin[k]);
    const Eigen::Vector3d p = above[k].getVector3fMap().cast<double>();
    o.centroid += p;
    o.bbox.extend(p);
  }
  o.centroid /= double(part.size());
  std::sort(o.points.begin(), o.points.end());
  return o;
}

// Where a surface ends and what stands on it begins: `surface_sigmas` times the robust spread of
// the surface's points about its plane, within [lowest_min_height, min_height]. A fixed 3 cm
// loses every plate and the bottom of every object; a band as thin as the noise allows keeps them.
double lowestObjectHeight(const Cloud& cloud, const SupportSurface& surface, const ObjectParams& params) {
  if (surface.points.empty()) return params.min_height;
  std::vector<double> distance;
  for (std::uint32_t i : surface.points)
    distance.push_back(std::abs(surface.plane.head<3>().dot(cloud[i].getVector3fMap().cast<double>()) + surface.plane[3]));
  const double spread = 1.4826 * median(std::move(distance));
  return std::clamp(params.surface_sigmas * spread, params.lowest_min_height, params.min_height);
}

}  // namespace

std::vector<ObjectCandidate> findObjectsOn(const Cloud& cloud, const std::vector<SupportSurface>& surfaces,
                                           const ObjectParams& params, int threads, const std::vector<char>& taken) {
  std::vector<ObjectCandidate> objects;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    const Eigen::Vector3d up = surfaces[s].plane.head<3>();
    const double min_height = lowestObjectHeight(cloud, surfaces[s], params);
    Cloud above;
    std::vector<std::uint32_t> origin;
    std::vector<double> height;
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
      if (!taken.empty() && taken[i]) continue;
      const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
      const double h = up.dot(p) + surfaces[s].plane[3];
      if (h <= min_height || h > params.max_height || !insideOutline(surfaces[s].polygon, up, p)) continue;
      above.push_back(cloud[i]);
      origin.push_back(i);
      height.push_back(h);
    }
    for (const auto& cluster : euclideanClusters(above, params.cluster_distance, threads)) {
      if (cluster.size() < params.min_points) continue;
      double lowest = 1e300;
      for (std::uint32_t k : cluster) lowest = std::min(lowest, height[k]);
      if (lowest > params.contact_distance) continue;  // floating: not standing on the surface
      for (const auto& part : splitAtConcaveFolds(above, cluster, params.split))
        if (part.size() >= params.min_points) objects.push_back(candidateOf(above, part, origin, s));
    }
  }
  return objects;
}

}  // namespace kitchenmap

