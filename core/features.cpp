#include "core/features.h"

#include <algorithm>
#include <cmath>

#include "core/knn.h"

namespace kitchenmap {
std::vector<bool> findBoundaryPoints(const Cloud& cloud, const BoundaryParams& params) {
  const KnnIndex index(cloud, params.threads);
  const std::size_t k = static_cast<std::size_t>(std::max(params.neighbours, 3));
  std::vector<char> boundary(cloud.size(), 0);
  forEachNeighbourhood(index, k, static_cast<float>(params.radius), params.threads, "boundary points",
                       [&](std::size_t i, const std::uint32_t* idx, const float*, std::size_t found) {
                         if (!std::isfinite(cloud[i].normal_x)) return;
                         thread_local std::vector<Eigen::Vector3d> offsets;
                         offsets.clear();
                         const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
                         for (std::size_t j = 0; j < found; ++j)
                           if (idx[j] != i) offsets.push_back(cloud[idx[j]].getVector3fMap().cast<double>() - p);
                         const Eigen::Vector3d n = cloud[i].getNormalVector3fMap().cast<double>();
                         boundary[i] = largestAngleGap(n, offsets) > params.angle_threshold;
                       });
  return std::vector<bool>(boundary.begin(), boundary.end());
}

EdgeResult findEdgePoints(const Cloud& cloud, const EdgeParams& params) {
  EdgeResult r;
  double sum = 0, sum_sq = 0;
  std::size_t count = 0;
  for (const Point& p : cloud) {
    if (!std::isfinite(p.curvature)) continue;
    sum += p.curvature;
    sum_sq += double(p.curvature) * p.curvature;
    ++count;
  }
  r.edge.assign(cloud.size(), false);
  if (count < 2) return r;
  r.mean_curvature = sum / double(count);
  r.stddev = std::sqrt(std::max(0.0, (sum_sq - sum * sum / double(count)) / double(count - 1)));
  r.threshold = r.mean_curvature + params.stddev_multiplier * r.stddev;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    r.edge[i] = std::isfinite(cloud[i].curvature) && cloud[i].curvature > r.threshold;
  return r;
}

std::size_t countSet(const std::vector<bool>& flags) { return std::count(flags.begin(), flags.end(), true); }

double largestAngleGap(const Eigen::Vector3d& normal, const std::vector<Eigen::Vector3d>& offsets) {
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d v = normal.cross(u);
  thread_local std::vector<double> angles;
  angles.clear();
  for (const Eigen::Vector3d& d : offsets) {
    const double du = d.dot(u), dv = d.dot(v);
    if (du != 0 || dv != 0) angles.push_back(std::atan2(dv, du));
  }
  if (angles.size() < 2) return 2 * M_PI;
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * M_PI - angles.back();
  for (std::size_t j = 1; j < angles.size(); ++j) gap = std::max(gap, angles[j] - angles[j - 1]);
  return gap;
}

}  // namespace kitchenmap
