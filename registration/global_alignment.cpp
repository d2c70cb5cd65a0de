#include "registration/global_alignment.h"

#include <algorithm>
#include <cmath>

#include <flann/flann.hpp>
#include <pcl/features/fpfh_omp.h>

#include "core/parallel.h"
#include "core/pca_alignment.h"
#include "core/random.h"
#include "registration/estimation.h"

namespace kitchenmap {
namespace {

using Descriptors = pcl::PointCloud<pcl::FPFHSignature33>;
constexpr int kDescriptorSize = 33;

Descriptors describe(const Cloud& cloud, double radius, int threads) {
  pcl::FPFHEstimationOMP<Point, Point, pcl::FPFHSignature33> fpfh;
  const Cloud::ConstPtr shared(&cloud, [](const Cloud*) {});  // adaptor, no copy
  fpfh.setInputCloud(shared);
  fpfh.setInputNormals(shared);
  fpfh.setRadiusSearch(radius);
  fpfh.setNumberOfThreads(static_cast<unsigned>(threads));
  Descriptors out;
  fpfh.compute(out);
  return out;
}

// For each descriptor of `from`, the index of the nearest descriptor of `to` (exact).
std::vector<std::size_t> nearestDescriptors(const Descriptors& from, const Descriptors& to, int threads) {
  auto flat = [](const Descriptors& d) {
    std::vector<float> f(d.size() * kDescriptorSize);
    for (std::size_t i = 0; i < d.size(); ++i)
      for (int k = 0; k < kDescriptorSize; ++k) f[i * kDescriptorSize + k] = std::isfinite(d[i].histogram[k]) ? d[i].histogram[k] : 0.f;
    return f;
  };
  std::vector<float> data = flat(to), queries = flat(from);
  flann::Index<flann::L2_Simple<float>> index(flann::Matrix<float>(data.data(), to.size(), kDescriptorSize),
                                              flann::KDTreeSingleIndexParams(15));
  index.buildIndex();
  std::vector<std::size_t> nearest(from.size());
  std::vector<float> distances(from.size());
  flann::Matrix<std::size_t> indices(nearest.data(), from.size(), 1);
  flann::Matrix<float> dists(distances.data(), from.size(), 1);
  flann::SearchParams search(flann::FLANN_CHECKS_UNLIMITED);
  search.cores = threads;
  index.knnSearch(flann::Matrix<float>(queries.data(), from.size(), kDescriptorSize), indices, dists, 1, search);
  return nearest;
}

// Mutual nearest descriptors, or all one-way matches when too few are mutual.
Correspondences matchDescriptors(const Descriptors& source, const Descriptors& target, int threads) {
  const std::vector<std::size_t> forward = nearestDescriptors(source, target, threads);
  const std::vector<std::size_t> backward = nearestDescriptors(target, source, threads);
  Correspondences mutual, all;
  for (std::size_t i = 0; i < forward.size(); ++i) {
    if (forward[i] >= target.size()) continue;
    const Correspondence m{std::uint32_t(i), std::uint32_t(forward[i]), 0.f};
    all.push_back(m);
    if (backward[forward[i]] == i) mutual.push_back(m);
  }
  return mutual.size() >= 30 ? mutual : all;
}

struct Hypothesis {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  std::size_t inliers = 0;
  std::size_t iteration = 0;
};

bool consistentTriple(const Cloud& source, const Cloud& target, const Correspondence* triple, double similarity,
                      double min_edge) {
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const float ds = (source[triple[a].source].getVector3fMap() - source[triple[b].source].getVector3fMap()).norm();
    const float dt = (target[triple[a].target].getVector3fMap() - target[triple[b].target].getVector3fMap()).norm();
    if (std::min(ds, dt) < min_edge || std::min(ds, dt) < similarity * std::max(ds, dt)) return false;
  }
  return true;
}

std::vector<std::uint32_t> inliersOf(const Cloud& source, const Cloud& target, const Correspondences& matches,
                                     const Eigen::Isometry3d& t, double distance) {
  std::vector<std::uint32_t> in;
  const Eigen::Matrix3f r = t.linear().cast<float>();
  const Eigen::Vector3f tr = t.translation().cast<float>();
  const float limit = float(distance * distance);
  for (std::size_t i = 0; i < matches.size(); ++i)
    if ((r * source[matches[i].source].getVector3fMap() + tr - target[matches[i].target].getVector3fMap()).squaredNorm() <= limit)
      in.push_back(std::uint32_t(i));
  return in;
}

Hypothesis bestTriple(const Cloud& source, const Cloud& target, const Correspondences& matches,
                      const GlobalAlignmentParams& params, double spacing, int threads) {
  const auto svd = makeSvdEstimator();
  const double inlier_distance = params.inlier_distance_in_spacing * spacing;
  Hypothesis best;
#pragma omp parallel num_threads(threads)
  {
    Hypothesis local;
#pragma omp for schedule(static)
    for (std::ptrdiff_t it = 0; it < std::ptrdiff_t(params.iterations); ++it) {
      Random random(params.seed, std::uint64_t(it));
      Correspondences triple(3);
      for (auto& m : triple) m = matches[std::size_t(random.uniform() * double(matches.size()))];
      if (!consistentTriple(source, target, triple.data(), params.edge_similarity, 4 * inlier_distance)) continue;
      const std::optional<Eigen::Isometry3d> t = svd->estimate(source, target, triple);
      if (!t) continue;
      const std::size_t in = inliersOf(source, target, matches, *t, inlier_distance).size();
      if (in > local.inliers || (in == local.inliers && in > 0 && std::size_t(it) < local.iteration))
        local = {*t, in, std::size_t(it)};
    }
#pragma omp critical
    if (local.inliers > best.inliers || (local.inliers == best.inliers && local.inliers > 0 && local.iteration < best.iteration))
      best = local;
  }
  return best;
}

}  // namespace

GlobalAlignmentResult alignByFeatures(const Cloud& source, const Cloud& target, const GlobalAlignmentParams& params) {
  GlobalAlignmentResult result;
  if (source.size() < 3 || target.size() < 3) return result;
  const int threads = threadCount(params.threads);
  const double spacing = params.spacing > 0 ? params.spacing : std::max(medianPointSpacing(target), medianPointSpacing(source));
  const double radius = params.feature_radius_in_spacing * spacing;
  const Correspondences matches = matchDescriptors(describe(source, radius, threads), describe(target, radius, threads), threads);
  result.matches = matches.size();
  if (matches.size() < 3) return result;
  const Hypothesis best = bestTriple(source, target, matches, params, spacing, threads);
  if (best.inliers < 3) return result;
  // Refit on all the matches the best triple explains.
  const double inlier_distance = params.inlier_distance_in_spacing * spacing;
  const std::vector<std::uint32_t> in = inliersOf(source, target, matches, best.transform, inlier_distance);
  Correspondences agreeing;
  for (std::uint32_t i : in) agreeing.push_back(matches[i]);
  const std::optional<Eigen::Isometry3d> refined = makeSvdEstimator()->estimate(source, target, agreeing);
  const Eigen::Isometry3d t = refined ? *refined : best.transform;
  result.transform = t.matrix();
  result.inliers = inliersOf(source, target, matches, t, inlier_distance).size();
  result.found = true;
  return result;
}

}  // namespace kitchenmap
