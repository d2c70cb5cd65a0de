#include "core/plane_projection.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/knn.h"
#include "core/parallel.h"

namespace kitchenmap {
namespace {

// Every point's k nearest neighbours, in index order (the search hands them over in an order that
// depends on the threads' shares, and the sums over them must not). The neighbourhoods are found
// once: a pass moves points by a fraction of their spacing, which changes them little.
std::vector<std::vector<std::uint32_t>> neighbourhoods(const Cloud& cloud, const PlaneProjectionParams& params) {
  const KnnIndex index(cloud, params.threads);
  std::vector<std::vector<std::uint32_t>> result(cloud.size());
  forEachNeighbourhood(index, std::size_t(std::max(params.neighbours, 3)), 0.0f, params.threads, "plane projection",
                       [&](std::size_t i, const std::uint32_t* idx, const float*, std::size_t found) {
                         result[i].assign(idx, idx + found);
                         std::sort(result[i].begin(), result[i].end());
                       });
  return result;
}

// One pass: reads `from`, writes the projected positions into `to` (a copy of it).
void projectOnce(const Cloud& from, Cloud& to, const std::vector<std::vector<std::uint32_t>>& neighbours, int threads) {
#pragma omp parallel for num_threads(threadCount(threads)) schedule(static)
  for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(from.size()); ++k) {
    const std::size_t i = std::size_t(k);
    // estimateNormals leaves a whole normal NaN where it has none.
    if (!std::isfinite(from[i].normal_x) || neighbours[i].empty()) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::uint32_t j : neighbours[i]) centroid += from[j].getVector3fMap().cast<double>();
    centroid /= double(neighbours[i].size());
    const Eigen::Vector3f n = from[i].getNormalVector3fMap();
    const float height = (from[i].getVector3fMap() - centroid.cast<float>()).dot(n);
    to[i].getVector3fMap() = from[i].getVector3fMap() - height * n;
  }
}

}  // namespace

void projectOntoLocalPlanes(Cloud& cloud, const PlaneProjectionParams& params) {
  if (params.passes <= 0) return;
  const std::vector<std::vector<std::uint32_t>> neighbours = neighbourhoods(cloud, params);
  for (int pass = 0; pass < params.passes; ++pass) {
    Cloud projected = cloud;
    projectOnce(cloud, projected, neighbours, params.threads);
    cloud.swap(projected);
  }
}

}  // namespace kitchenmap
