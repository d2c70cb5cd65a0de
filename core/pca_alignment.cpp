#include "core/pca_alignment.h"

#include <algorithm>

#include <Eigen/Eigenvalues>

#include "core/knn.h"
#include "core/statistics.h"

namespace kitchenmap {
namespace {

struct PrincipalFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns by falling variance, right-handed
};

PrincipalFrame principalFrame(const Cloud& cloud) {
  PrincipalFrame f;
  for (const Point& p : cloud) f.centroid += p.getVector3fMap().cast<double>();
  f.centroid /= double(cloud.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point& p : cloud) {
    const Eigen::Vector3d d = p.getVector3fMap().cast<double>() - f.centroid;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  f.axes = solver.eigenvectors().rowwise().reverse();
  if (f.axes.determinant() < 0) f.axes.col(2) = -f.axes.col(2);
  return f;
}

}  // namespace

double overlapShare(const Cloud& source, const Eigen::Matrix4d& t, const KnnIndex& target, double distance,
                    std::size_t samples) {
  const std::size_t stride = std::max<std::size_t>(1, source.size() / std::max<std::size_t>(1, samples));
  const Eigen::Matrix3f r = t.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f tr = t.topRightCorner<3, 1>().cast<float>();
  const float limit = static_cast<float>(distance * distance);
  std::size_t tried = 0, hits = 0;
  for (std::size_t i = 0; i < source.size(); i += stride) {
    std::uint32_t idx;
    float sq;
    ++tried;
    if (target.nearest(r * source[i].getVector3fMap() + tr, 1, &idx, &sq) == 1 && sq <= limit) ++hits;
  }
  return tried ? double(hits) / double(tried) : 0.0;
}

double medianPointSpacing(const Cloud& cloud, std::size_t samples) {
  if (cloud.size() < 2) return 0.0;
  return medianPointSpacing(KnnIndex(cloud), samples);
}

double medianPointSpacing(const KnnIndex& index, std::size_t samples) {
  const Cloud& cloud = index.cloud();
  if (cloud.size() < 2) return 0.0;
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / std::max<std::size_t>(1, samples));
  std::vector<float> spacing;
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    std::uint32_t idx[2];
    float sq[2];
    if (index.nearest(cloud[i].getVector3fMap(), 2, idx, sq) == 2) spacing.push_back(std::sqrt(sq[1]));
  }
  return median(std::move(spacing));
}

PcaAlignmentResult alignByPca(const Cloud& source, const Cloud& target, const PcaAlignmentParams& params) {
  PcaAlignmentResult result;
  if (source.empty() || target.empty()) return result;
  const PrincipalFrame s = principalFrame(source), t = principalFrame(target);
  const KnnIndex target_index(target);
  result.overlap_distance = params.overlap_distance > 0 ? params.overlap_distance : 3.0 * medianPointSpacing(target_index);
  result.overlap = -1;
  // Flipping two axes at a time keeps the rotation proper: four hypotheses.
  for (int flips = 0; flips < 4; ++flips) {
    const double s1 = (flips & 1) ? -1 : 1, s2 = (flips & 2) ? -1 : 1;
    const Eigen::Matrix3d d = Eigen::Vector3d(s1, s2, s1 * s2).asDiagonal();
    Eigen::Matrix4d candidate = Eigen::Matrix4d::Identity();
    candidate.topLeftCorner<3, 3>() = t.axes * d * s.axes.transpose();
    candidate.topRightCorner<3, 1>() = t.centroid - candidate.topLeftCorner<3, 3>() * s.centroid;
    const double share = overlapShare(source, candidate, target_index, result.overlap_distance, params.score_points);
    result.hypothesis_overlaps.push_back(share);
    if (share > result.overlap) {
      result.overlap = share;
      result.transform = candidate;
    }
  }
  return result;
}

}  // namespace kitchenmap
