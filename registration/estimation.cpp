#include "registration/estimation.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace kitchenmap {
namespace {

constexpr std::size_t kMinimumMatches = 3;

bool hasNormal(const Point& p) { return std::isfinite(p.normal_x) && std::isfinite(p.normal_y) && std::isfinite(p.normal_z); }

class SvdEstimator : public TransformEstimator {
 public:
  std::optional<Eigen::Isometry3d> estimate(const Cloud& source, const Cloud& model,
                                            const Correspondences& matches) const override {
    if (matches.size() < kMinimumMatches) return std::nullopt;
    Eigen::Vector3d cs = Eigen::Vector3d::Zero(), cm = Eigen::Vector3d::Zero();
    for (const Correspondence& m : matches) {
      cs += source[m.source].getVector3fMap().cast<double>();
      cm += model[m.target].getVector3fMap().cast<double>();
    }
    cs /= double(matches.size());
    cm /= double(matches.size());
    Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();
    for (const Correspondence& m : matches)
      cross.noalias() += (model[m.target].getVector3fMap().cast<double>() - cm) *
                         (source[m.source].getVector3fMap().cast<double>() - cs).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d sv = svd.singularValues();
    if (!(sv(1) > 1e-12 * std::max(1.0, sv(0)))) return std::nullopt;  // collinear matches
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;  // no reflection
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = svd.matrixU() * d * svd.matrixV().transpose();
    t.translation() = cm - t.linear() * cs;
    return t;
  }
};

class PointToPlaneEstimator : public TransformEstimator {
 public:
  std::optional<Eigen::Isometry3d> estimate(const Cloud& source, const Cloud& model,
                                            const Correspondences& matches) const override {
    // Residual (p - q).n + w.(p x n) + t.n for a small rotation w: normal equations in (w, t).
    // Coordinates relative to the matched source centroid keep them well conditioned.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Correspondence& m : matches) centre += source[m.source].getVector3fMap().cast<double>();
    if (matches.size() < 6) return std::nullopt;
    centre /= double(matches.size());
    Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
    std::size_t used = 0;
    for (const Correspondence& m : matches) {
      const Point& q = model[m.target];
      if (!hasNormal(q)) continue;
      const Eigen::Vector3d p = source[m.source].getVector3fMap().cast<double>() - centre;
      const Eigen::Vector3d n = q.getNormalVector3fMap().cast<double>();
      const double b = (q.getVector3fMap().cast<double>() - centre - p).dot(n);
      Eigen::Matrix<double, 6, 1> a;
      a << p.cross(n), n;
      ata.noalias() += a * a.transpose();
      atb.noalias() += a * b;
      ++used;
    }
    if (used < 6) return std::nullopt;
    // A truncated pseudo-inverse: directions the planes do not constrain (in-plane motion on a
    // flat wall) are left unchanged instead of failing the whole step.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(ata);
    const double largest = eigen.eigenvalues().maxCoeff();
    if (!(largest > 0)) return std::nullopt;
    Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 0; k < 6; ++k)
      if (eigen.eigenvalues()(k) > 1e-6 * largest)
        x += eigen.eigenvectors().col(k) * (eigen.eigenvectors().col(k).dot(atb) / eigen.eigenvalues()(k));
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    const double angle = x.head<3>().norm();
    if (angle > 0) t.linear() = Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix();
    // The motion was solved about `centre`: p' = R (p - c) + c + t.
    t.translation() = centre + x.tail<3>() - t.linear() * centre;
    return t;
  }
};

}  // namespace

std::unique_ptr<TransformEstimator> makeSvdEstimator() { return std::make_unique<SvdEstimator>(); }
std::unique_ptr<TransformEstimator> makePointToPlaneEstimator() { return std::make_unique<PointToPlaneEstimator>(); }

}  // namespace kitchenmap
