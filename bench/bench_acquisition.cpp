// Acquisition stage against PCL, side by side in one run: statistical outlier removal and normal
// estimation on the same cloud with the same parameters. Prints time ratios and agreement.
//
// Usage: kUsage below, which --help prints.
#include <algorithm>
#include <chrono>
#include <utility>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <pcl/features/boundary.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/statistical_outlier_removal.h>

#include "bench/timing.h"
#include "bench/usage.h"
#include "core/cloud_io.h"
#include "core/features.h"
#include "core/normals.h"
#include "core/outlier_removal.h"

namespace {
constexpr const char* kUsage =
    "build/bench/bench_acquisition [CLOUD] [--repeats N] [--threads N]\n";

using namespace kitchenmap;
using bench::fastestAlternating;

void compareOutlierRemoval(const Cloud& cloud, int repeats, int threads) {
  OutlierRemovalResult ours;
  pcl::Indices kept;
  const Cloud::Ptr shared = cloud.makeShared();
  const auto [t_ours, t_pcl] = fastestAlternating(
      repeats, [&] { ours = findStatisticalOutliers(cloud, {50, 1.0, threads}); },
      [&] {
        pcl::StatisticalOutlierRemoval<Point> sor;
        sor.setInputCloud(shared);
        sor.setMeanK(50);
        sor.setStddevMulThresh(1.0);
        sor.filter(kept);
      });
  std::vector<bool> pcl_inlier(cloud.size(), false);
  for (int i : kept) pcl_inlier[i] = true;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) differing += pcl_inlier[i] != ours.inlier[i];
  std::printf("outlier removal (k=50, d=1.0, %d threads; PCL's is serial)\n  ours %7.3f s  PCL StatisticalOutlierRemoval %7.3f s  ratio %.3f  "
              "kept ours %zu PCL %zu  points differing %zu\n",
              threads, t_ours, t_pcl, t_ours / t_pcl, ours.kept, kept.size(), differing);
}

void compareNormals(const Cloud& cloud, int repeats, int threads) {
  Cloud ours = cloud;
  NormalParams params;
  params.neighbours = 20;
  params.threads = threads;
  pcl::PointCloud<pcl::Normal> theirs;
  const Cloud::Ptr shared = cloud.makeShared();
  const auto [t_ours, t_pcl] = fastestAlternating(
      repeats, [&] { estimateNormals(ours, params); },
      [&] {
        pcl::NormalEstimationOMP<Point, pcl::Normal> ne(threads);
        ne.setInputCloud(shared);
        ne.setKSearch(20);
        ne.compute(theirs);
      });
  double angle_sum = 0, curvature_sum = 0;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!std::isfinite(theirs[i].normal_x) || !std::isfinite(ours[i].normal_x)) continue;
    const float dot = std::abs(ours[i].getNormalVector3fMap().dot(theirs[i].getNormalVector3fMap()));
    angle_sum += std::acos(std::min(1.0f, dot)) * 180.0 / M_PI;
    curvature_sum += std::abs(ours[i].curvature - theirs[i].curvature);
    ++compared;
  }
  std::printf("normals (k=20, %d threads each)\n  ours %7.3f s  PCL NormalEstimationOMP       %7.3f s  ratio %.3f  "
              "mean angle difference %.4f deg  mean curvature difference %.2e\n",
              threads, t_ours, t_pcl, t_ours / t_pcl, angle_sum / double(compared), curvature_sum / double(compared));
}

// Boundary flags on the same cloud with the same normals and neighbourhoods (k = 20, angle
// threshold pi/2), against PCL's BoundaryEstimation.
void compareBoundaries(const Cloud& cloud, int repeats, int threads) {
  Cloud with_normals = cloud;
  NormalParams normal_params;
  normal_params.threads = threads;
  estimateNormals(with_normals, normal_params);
  BoundaryParams params;
  params.threads = threads;
  std::vector<bool> ours;
  pcl::PointCloud<pcl::Boundary> theirs;
  const Cloud::Ptr shared = with_normals.makeShared();
  const auto [t_ours, t_pcl] = fastestAlternating(
      repeats, [&] { ours = findBoundaryPoints(with_normals, params); },
      [&] {
        pcl::BoundaryEstimation<Point, Point, pcl::Boundary> be;
        be.setInputCloud(shared);
        be.setInputNormals(shared);
        be.setKSearch(20);
        be.setAngleThreshold(static_cast<float>(params.angle_threshold));
        be.compute(theirs);
      });
  std::size_t ours_count = 0, pcl_count = 0, same = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const bool p = theirs[i].boundary_point != 0;
    ours_count += ours[i];
    pcl_count += p;
    same += ours[i] == p;
  }
  std::printf("boundary points (k=20, pi/2; ours %d threads, PCL's BoundaryEstimation serial)\n  ours %7.3f s  PCL %7.3f s  "
              "ratio %.3f  flagged ours %zu PCL %zu  agreement %.4f\n",
              threads, t_ours, t_pcl, t_ours / t_pcl, ours_count, pcl_count, double(same) / double(cloud.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (kitchenmap::bench::printedUsage(argc, argv, kUsage)) return 0;
  std::string path = std::string(KITCHENMAP_SHARED_DATA) + "/real/table_scene_lms400.pcd";
  int repeats = 9;
  int threads = 2;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::max(1, std::atoi(argv[++i]));
    else path = argv[i];
  }
  try {
    const CloudData data = readCloud(path);
    std::printf("cloud %s: %zu points; fastest of %d alternating runs each\n", path.c_str(), data.size(), repeats);
    compareOutlierRemoval(data.cloud, repeats, threads);
    compareNormals(data.cloud, repeats, threads);
    compareBoundaries(data.cloud, std::max(1, repeats / 3), threads);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_acquisition: %s\n", e.what());
    return 2;
  }
  return 0;
}
