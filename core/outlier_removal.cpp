#include "core/outlier_removal.h"

#include <cmath>

#include "core/knn.h"

namespace kitchenmap {
std::vector<float> meanNeighbourDistances(const KnnIndex& index, std::size_t k, int threads, const char* stage) {
  std::vector<float> mean(index.size(), 0.0f);
  forEachNeighbourhood(index, k + 1, 0.0f, threads, stage,
                       [&mean](std::size_t i, const std::uint32_t*, const float* sq, std::size_t found) {
                         // The point itself adds its distance 0 (exactly, so the sum is PCL's).
                         double sum = 0.0;
                         for (std::size_t j = 0; j < found; ++j) sum += std::sqrt(sq[j]);
                         mean[i] = found > 1 ? static_cast<float>(sum / double(found - 1)) : 0.0f;
                       });
  return mean;
}

OutlierRemovalResult findStatisticalOutliers(const Cloud& cloud, const OutlierRemovalParams& params) {
  OutlierRemovalResult result;
  result.inlier.assign(cloud.size(), true);
  result.kept = cloud.size();
  if (cloud.size() < 3 || params.neighbours < 1) return result;
  const std::size_t k = std::min<std::size_t>(params.neighbours, cloud.size() - 1);
  const KnnIndex index(cloud, params.threads);
  const std::vector<float> mean = meanNeighbourDistances(index, k, params.threads, "outlier removal");
  // Sums in double over the float means, the sample (n - 1) variance: PCL's exact arithmetic,
  // so that the same cloud keeps exactly the same points.
  double sum = 0.0, sum_sq = 0.0;
  for (float d : mean) {
    sum += d;
    sum_sq += d * d;
  }
  const double count = static_cast<double>(mean.size());
  result.mean_distance = sum / count;
  result.stddev = std::sqrt((sum_sq - sum * sum / count) / (count - 1.0));
  result.threshold = result.mean_distance + params.stddev_multiplier * result.stddev;
  result.kept = 0;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    result.inlier[i] = mean[i] <= result.threshold;
    result.kept += result.inlier[i];
  }
  return result;
}

}  // namespace kitchenmap
