#pragma once
// Statistical outlier removal (Rusu et al., eq. 1): a point is an outlier when the mean distance
// to its k nearest neighbours exceeds mu + d * sigma of those means over the whole cloud.
#include <cstddef>
#include <vector>

#include "core/cloud.h"

namespace kitchenmap {

struct OutlierRemovalParams {
  int neighbours = 50;             // k, not counting the point itself (as PCL's setMeanK)
  double stddev_multiplier = 1.0;  // d: how many standard deviations above the mean is too far
  int threads = 0;                 // 0: all hardware threads
};

struct OutlierRemovalResult {
  std::vector<bool> inlier;   // per input point
  std::size_t kept = 0;
  double mean_distance = 0;   // mu, metres
  double stddev = 0;          // sigma, metres
  double threshold = 0;       // mu + d * sigma, metres
};

OutlierRemovalResult findStatisticalOutliers(const Cloud& cloud, const OutlierRemovalParams& params);

class KnnIndex;
// The mean distance of every indexed point to its k nearest other points (the statistic of
// eq. 1), in index order; progress is shown under `stage`.
std::vector<float> meanNeighbourDistances(const KnnIndex& index, std::size_t k, int threads, const char* stage);

}  // namespace kitchenmap
