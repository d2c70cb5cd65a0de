#include "core/weighted_ransac.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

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
  const PcaPlane plane = planeByPca(points, weights, fit.inliers);
  if (!plane.ok) return false;
  fit.normal = plane.normal;
  fit.centroid = plane.centroid;
  fit.curvature = plane.curvature;
  return true;
}

// The band that `band_sigmas` robust standard deviations of the current inliers' distances span.
double adaptedBand(const Eigen::Vector3d* points, const WeightedPlaneFit& fit, const WeightedRansacParams& p) {
  std::vector<double> d;
  for (std::uint32_t i : fit.inliers) d.push_back(std::abs(fit.normal.dot(points[i] - fit.centroid)));
  if (d.empty()) return fit.band;
  const double sigma = robustSigma(std::move(d));
  return std::clamp(p.band_sigmas * sigma, p.band_min * p.inlier_distance, p.band_max * p.inlier_distance);
}

}  // namespace

namespace {

// The weighted RANSAC search shared by the models: `hypothesis(samples)` proposes a model from
// `Model::kSampleSize` weighted draws (false: degenerate), `Model::distance` measures a point;
// the best-scoring model is returned (std::nullopt when no sample gave one), `iterations` counts
// the samples drawn.
template <typename Model, typename Propose>
std::optional<Model> searchWeighted(const Eigen::Vector3d* points, const double* weights, std::size_t n,
                                    const WeightedRansacParams& params, Random& random, Propose propose,
                                    int& iterations) {
  std::vector<double> cumulative(n);
  double running = 0;
  for (std::size_t i = 0; i < n; ++i) cumulative[i] = running += std::max(0.0, weights[i]);
  if (!(running > 0)) return std::nullopt;
  const double t = params.inlier_distance;
  double best_score = -1, needed = params.max_iterations;
  std::optional<Model> best;
  for (int it = 0; it < params.max_iterations && (it < params.min_iterations || it < needed); ++it) {
    ++iterations;
    std::array<Eigen::Vector3d, Model::kSampleSize> sample;
    for (auto& q : sample) q = points[drawWeighted(cumulative, random)];
    Model model;
    if (!propose(sample, model)) continue;
    HypothesisScore scored;
    for (std::size_t i = 0; i < n; ++i) {
      const double distance = model.distance(points[i]);
      if (!(distance < t)) continue;
      const double d = distance / t;
      scored.score += weights[i] * (1 - d * d);
      scored.inlier_weight += weights[i];
    }
    if (scored.score <= best_score) continue;
    best_score = scored.score;
    best = model;
    // Iterations needed for `confidence`, from the inlier weight share of the best so far.
    const double share = std::clamp(scored.inlier_weight / running, 1e-6, 1.0 - 1e-12);
    needed = std::log(1 - params.confidence) / std::log(1 - std::pow(share, double(Model::kSampleSize)));
  }
  return best;
}

struct PlaneModel {
  static constexpr std::size_t kSampleSize = 3;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  double distance(const Eigen::Vector3d& p) const { return std::abs(normal.dot(p) + offset); }
};

struct LineModel {
  static constexpr std::size_t kSampleSize = 2;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitX();
  double distance(const Eigen::Vector3d& p) const { return direction.cross(p - point).norm(); }
};

template <typename Model>
std::vector<std::uint32_t> inliersOf(const Eigen::Vector3d* points, std::size_t n, const Model& model, double t) {
  std::vector<std::uint32_t> inliers;
  for (std::size_t i = 0; i < n; ++i)
    if (model.distance(points[i]) < t) inliers.push_back(static_cast<std::uint32_t>(i));
  return inliers;
}

}  // namespace

PcaPlane planeByPca(const Eigen::Vector3d* points, const double* weights, const std::vector<std::uint32_t>& members) {
  PcaPlane plane;
  const auto weight = [weights](std::uint32_t i) { return weights ? weights[i] : 1.0; };
  double total = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::uint32_t i : members) {
    total += weight(i);
    centroid += weight(i) * points[i];
  }
  if (members.size() < 3 || !(total > 0)) return plane;
  centroid /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : members) {
    const Eigen::Vector3d d = points[i] - centroid;
    cov.noalias() += weight(i) * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov / total);
  const Eigen::Vector3d eig = solver.eigenvalues();
  if (!(eig[1] > 1e-12 * std::max(1e-300, eig[2]))) return plane;
  plane.normal = solver.eigenvectors().col(0).normalized();
  plane.centroid = centroid;
  plane.curvature = eig.sum() > 0 ? std::max(0.0, eig[0]) / eig.sum() : 0;
  plane.ok = true;
  return plane;
}

WeightedPlaneFit fitPlaneWeightedRansac(const Eigen::Vector3d* points, const double* weights, std::size_t n,
                                        const WeightedRansacParams& params, Random& random) {
  WeightedPlaneFit fit;
  if (n < 3) return fit;
  const auto best = searchWeighted<PlaneModel>(points, weights, n, params, random, [](const auto& s, PlaneModel& m) {
    const Eigen::Vector3d cross = (s[1] - s[0]).cross(s[2] - s[0]);
    if (cross.squaredNorm() < 1e-24 * std::max(1e-300, (s[1] - s[0]).squaredNorm() * (s[2] - s[0]).squaredNorm()))
      return false;
    m.normal = cross.normalized();
    m.offset = -m.normal.dot(s[0]);
    return true;
  }, fit.iterations);
  if (!best) return fit;
  const double t = params.inlier_distance;
  collectInliers(points, weights, n, best->normal, best->offset, t, fit);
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

WeightedLineFit fitLineWeightedRansac(const Eigen::Vector3d* points, const double* weights, std::size_t n,
                                      const WeightedRansacParams& params, Random& random) {
  WeightedLineFit fit;
  if (n < 2) return fit;
  const auto best = searchWeighted<LineModel>(points, weights, n, params, random, [](const auto& s, LineModel& m) {
    const Eigen::Vector3d d = s[1] - s[0];
    if (d.squaredNorm() < 1e-24) return false;
    m.point = s[0];
    m.direction = d.normalized();
    return true;
  }, fit.iterations);
  if (!best) return fit;
  // Refined by weighted PCA of the inliers: the line through their centroid along the main axis.
  LineModel line = *best;
  for (int round = 0; round < 2; ++round) {
    fit.inliers = inliersOf(points, n, line, params.inlier_distance);
    double total = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::uint32_t i : fit.inliers) total += weights[i], centroid += weights[i] * points[i];
    if (fit.inliers.size() < 2 || !(total > 0)) return fit;
    centroid /= total;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::uint32_t i : fit.inliers) cov.noalias() += weights[i] * (points[i] - centroid) * (points[i] - centroid).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(cov / total);
    line.point = centroid;
    line.direction = solver.eigenvectors().col(2).normalized();
  }
  fit.inliers = inliersOf(points, n, line, params.inlier_distance);
  fit.point = line.point;
  fit.direction = line.direction;
  fit.ok = fit.inliers.size() >= 2;
  return fit;
}

}  // namespace kitchenmap
