#include "segmentation/clusters.h"

#include "core/knn.h"

namespace kitchenmap {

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

}  // namespace kitchenmap
