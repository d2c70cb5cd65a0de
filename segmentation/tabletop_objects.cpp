#include "segmentation/tabletop_objects.h"

#include <algorithm>

#include "core/knn.h"

namespace kitchenmap {
namespace {

// Euclidean clusters of `cloud` (breadth-first over neighbours within `distance`).
std::vector<std::vector<std::uint32_t>> euclideanClusters(const Cloud& cloud, double distance, int threads) {
  const KnnIndex index(cloud, threads);
  std::vector<char> seen(cloud.size(), 0);
  std::vector<std::vector<std::uint32_t>> clusters;
  std::vector<std::uint32_t> neighbours;
  std::vector<float> squared;
  for (std::uint32_t seed = 0; seed < cloud.size(); ++seed) {
    if (seen[seed]) continue;
    std::vector<std::uint32_t> cluster = {seed};
    seen[seed] = 1;
    for (std::size_t k = 0; k < cluster.size(); ++k) {
      index.withinRadius(cloud[cluster[k]].getVector3fMap(), float(distance), neighbours, squared, false);
      for (std::uint32_t n : neighbours)
        if (!seen[n]) seen[n] = 1, cluster.push_back(n);
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace

std::vector<ObjectCandidate> findObjectsOn(const Cloud& cloud, const std::vector<SupportSurface>& surfaces,
                                           const ObjectParams& params, int threads) {
  std::vector<ObjectCandidate> objects;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    const Eigen::Vector3d up = surfaces[s].plane.head<3>();
    Cloud above;
    std::vector<std::uint32_t> origin;
    std::vector<double> height;
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
      const double h = up.dot(p) + surfaces[s].plane[3];
      if (h <= params.min_height || h > params.max_height || !insideOutline(surfaces[s].polygon, up, p)) continue;
      above.push_back(cloud[i]);
      origin.push_back(i);
      height.push_back(h);
    }
    for (const auto& cluster : euclideanClusters(above, params.cluster_distance, threads)) {
      if (cluster.size() < params.min_points) continue;
      double lowest = 1e300;
      for (std::uint32_t k : cluster) lowest = std::min(lowest, height[k]);
      if (lowest > params.contact_distance) continue;  // floating: not standing on the surface
      ObjectCandidate o;
      o.surface = s;
      for (std::uint32_t k : cluster) {
        o.points.push_back(origin[k]);
        const Eigen::Vector3d p = above[k].getVector3fMap().cast<double>();
        o.centroid += p;
        o.bbox.extend(p);
      }
      o.centroid /= double(cluster.size());
      std::sort(o.points.begin(), o.points.end());
      objects.push_back(std::move(o));
    }
  }
  return objects;
}

}  // namespace kitchenmap
