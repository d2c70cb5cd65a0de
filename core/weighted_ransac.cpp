#include "core/weighted_ransac.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/statistics.h"

namespace kitchenmap {
namespace {

// Draws a position with probability proportional to its weight (cumulative sums given).
std::size_t drawWeighted(const std::vector<double>& cumulative, Random& random) {
  const double target = random.uniform() * cumulative.back();
  return static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin());
}

struct HypothesisScore {
  double score = 0;          // sum of w * (1 - (d / t)^2) over d < t
  double inlier_weight = 0;  // sum of w over d < t
};

HypothesisScore scoreHypothesis(const Eigen::Vector3d* points, const double* weights, std::size_t n,
                                const Eigen::Vector3d& normal, double offset, double t) {
  HypothesisScore s;
  for (std::size_t i = 0; i < n; ++i) {
    const double distance = std::abs(normal.dot(points[i]) + offset);
    if (!(distance < t)) continue;
    const double d = distance / t;
    s.score += weights[i] * (1 - d * d);
    s.inlier_weight += weights[i];
  }
  return s;
}

void collectInliers(const Eigen::Vector3d* points, const double* weights, std::size_t n, const Eigen::Vector3d& normal,
                    double offset, double t, WeightedPlaneFit& fit) {
  fit.inliers.clear();
  double inlier_weight = 0, total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    total += weights[i];
    if (std::abs(normal.dot(points[i]) + offset) < t) {
      fit.inliers.push_back(static_cast<std::uint32_t>(i));
      inlier_weight += weights[i];
    }
  }
  fit.inlier_weight_share = total > 0 ? inlier_weight / total : 0;
}

// Weighted PCA of the inliers; false when they do not span a plane.
bool refineByPca(const Eigen::Vector3d* points, const double* weights, WeightedPlaneFit& fit) {
  double total = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::uint32_t i : fit.inliers) {
    total += weights[i];
    centroid += weights[i] * points[i];
  }
  if (fit.inliers.size() < 3 || !(total > 0)) return false;
  centroid /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : fit.inliers) {
    const Eigen::Vector3d d = points[i] - centroid;
    cov.noalias() += weights[i] * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov / total);
  const Eigen::Vector3d eig = solver.eigenvalues();
  if (!(eig[1] > 1e-12 * std::max(1e-300, eig[2]))) return false;
  fit.normal = solver.eigenvectors().col(0).normalized();
  fit.centroid = centroid;
  fit.curvature = eig.sum() > 0 ? std::max(0.0, eig[0]) / eig.sum() : 0;
  return true;
}

// The band that `band_sigmas` robust standard deviations of the current inliers' distances span.
double adaptedBand(const Eigen::Vector3d* points, const WeightedPlaneFit& fit, const WeightedRansacParams& p) {
  std::vector<double> d;
  for (std::uint32_t i : fit.inliers) d.push_back(std::abs(fit.normal.dot(points[i] - fit.centroid)));
  if (d.empty()) return fit.band;
  const double sigma = 1.4826 * median(std::move(d));
  return std::clamp(p.band_sigmas * sigma, p.band_min * p.inlier_distance, p.band_max * p.inlier_distance);
}

}  // namespace

WeightedPlaneFit fitPlaneWeightedRansac(const Eigen::Vector3d* points, const double* weights, std::size_t n,
                                        const WeightedRansacParams& params, Random& random) {
  WeightedPlaneFit fit;
  if (n < 3) return fit;
  std::vector<double> cumulative(n);
  double running = 0;
  for (std::size_t i = 0; i < n; ++i) cumulative[i] = running += std::max(0.0, weights[i]);
  if (!(running > 0)) return fit;
  const double t = params.inlier_distance;
  double best_score = -1, needed = params.max_iterations;
  Eigen::Vector3d best_normal = Eigen::Vector3d::UnitZ();
  double best_offset = 0;
  for (int it = 0; it < params.max_iterations && (it < params.min_iterations || it < needed); ++it) {
    ++fit.iterations;
    const Eigen::Vector3d& a = points[drawWeighted(cumulative, random)];
    const Eigen::Vector3d& b = points[drawWeighted(cumulative, random)];
    const Eigen::Vector3d& c = points[drawWeighted(cumulative, random)];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.squaredNorm() < 1e-24 * std::max(1e-300, (b - a).squaredNorm() * (c - a).squaredNorm())) continue;
    const Eigen::Vector3d normal = cross.normalized();
    const double offset = -normal.dot(a);
    const HypothesisScore scored = scoreHypothesis(points, weights, n, normal, offset, t);
    if (scored.score <= best_score) continue;
    best_score = scored.score;
    best_normal = normal;
    best_offset = offset;
    // Iterations needed for `confidence`, from the inlier weight share of the best so far.
    const double share = std::clamp(scored.inlier_weight / running, 1e-6, 1.0 - 1e-12);
    needed = std::log(1 - params.confidence) / std::log(1 - share * share * share);
  }
  if (best_score < 0) return fit;
  collectInliers(points, weights, n, best_normal, best_offset, t, fit);
  if (!refineByPca(points, weights, fit)) return fit;
  fit.band = t;
  const int rounds = params.band_sigmas > 0 ? params.band_rounds : 0;
  for (int round = 0; round < rounds; ++round) {
    fit.band = adaptedBand(points, fit, params);
    collectInliers(points, weights, n, fit.normal, -fit.normal.dot(fit.centroid), fit.band, fit);
    if (!refineByPca(points, weights, fit)) return fit;
  }
  collectInliers(points, weights, n, fit.normal, -fit.normal.dot(fit.centroid), fit.band, fit);
  fit.ok = refineByPca(points, weights, fit);
  return fit;
}

}  // namespace kitchenmap
