#pragma once
// Weighted RANSAC (WRANSAC) plane fitting, the robust estimator that RMLS and environment
// modelling share. Each point carries a weight (e.g. Gaussian in its distance to a query, or its
// planarity); samples are drawn in proportion to the weights, and a hypothesis scores the
// weighted closeness of the points near it, sum of w * (1 - (d / t)^2) over d < t, so that
// near, heavy points count most. The number of iterations follows from the inlier share found so
// far and the wanted confidence. Tolerates about half the weight being outliers.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"

namespace kitchenmap {

struct WeightedRansacParams {
  double inlier_distance = 0.01;  // t: largest point-to-plane distance of an inlier (caller's unit)
  double confidence = 0.99;       // wanted probability of drawing one all-inlier sample
  int min_iterations = 10;
  int max_iterations = 200;
  // > 0: after the search, the inlier band adapts to the noise, `band_sigmas` times the robust
  // spread (1.4826 x median absolute distance) of the inliers, within [band_min, band_max]
  // times inlier_distance, re-estimated `band_rounds` times.
  double band_sigmas = 0.0;
  double band_min = 0.5;
  double band_max = 2.0;
  int band_rounds = 3;
};

struct WeightedPlaneFit {
  bool ok = false;                        // false: fewer than 3 usable points, or all collinear
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // weighted centroid of the inliers
  double curvature = 0;                   // lambda_min / sum of the inliers' weighted covariance
  std::vector<std::uint32_t> inliers;     // positions in the input arrays
  double band = 0;                        // the inlier band used at the end
  double inlier_weight_share = 0;         // inlier weight / total weight
  int iterations = 0;
};

struct PcaPlane {
  bool ok = false;  // false: fewer than 3 members, no weight, or all collinear
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(), centroid = Eigen::Vector3d::Zero();
  double curvature = 0;  // lambda_min / sum of the weighted covariance
};

// The plane through the weighted mean of points[members] along their least weighted spread
// (PCA); weights null: all alike.
PcaPlane planeByPca(const Eigen::Vector3d* points, const double* weights, const std::vector<std::uint32_t>& members);

// Fits a plane to points[0..n) with weights[0..n) (non-negative). The best hypothesis is refined
// by weighted PCA of its inliers, whose set is then taken again against the refined plane.
WeightedPlaneFit fitPlaneWeightedRansac(const Eigen::Vector3d* points, const double* weights, std::size_t n,
                                        const WeightedRansacParams& params, Random& random);

struct WeightedLineFit {
  bool ok = false;                        // false: fewer than 2 distinct points
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // the inliers' weighted centroid
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit
  std::vector<std::uint32_t> inliers;     // positions in the input arrays
  int iterations = 0;
};

// The same search for a 3D line (two-point samples, distance to the line), the best hypothesis
// refined by weighted PCA of its inliers (main axis through their centroid).
WeightedLineFit fitLineWeightedRansac(const Eigen::Vector3d* points, const double* weights, std::size_t n,
                                      const WeightedRansacParams& params, Random& random);

}  // namespace kitchenmap
