// The Ceres estimator lives in its own file: Ceres headers are heavy to compile.
#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "registration/estimation.h"

namespace kitchenmap {
namespace {

// Signed distance of the moved source point to the model point's tangent plane; the motion is
// an angle-axis rotation about the matched source centroid followed by a translation.
struct PointToPlaneResidual {
  PointToPlaneResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& n) : p(p), q(q), n(n) {}

  template <typename T>
  bool operator()(const T* rotation, const T* translation, T* residual) const {
    const T point[3] = {T(p.x()), T(p.y()), T(p.z())};
    T moved[3];
    ceres::AngleAxisRotatePoint(rotation, point, moved);
    residual[0] = (moved[0] + translation[0] - q.x()) * n.x() + (moved[1] + translation[1] - q.y()) * n.y() +
                  (moved[2] + translation[2] - q.z()) * n.z();
    return true;
  }

  Eigen::Vector3d p, q, n;
};

class RobustPointToPlaneEstimator : public TransformEstimator {
 public:
  RobustPointToPlaneEstimator(RobustLoss loss, double scale) : loss_(loss), scale_(scale) {}

  std::optional<Eigen::Isometry3d> estimate(const Cloud& source, const Cloud& model,
                                            const Correspondences& matches) const override {
    if (matches.size() < 6) return std::nullopt;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Correspondence& m : matches) centre += source[m.source].getVector3fMap().cast<double>();
    centre /= double(matches.size());
    double rotation[3] = {0, 0, 0}, translation[3] = {0, 0, 0};
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::unique_ptr<ceres::LossFunction> loss;
    if (loss_ == RobustLoss::Huber) loss = std::make_unique<ceres::HuberLoss>(scale_);
    else loss = std::make_unique<ceres::CauchyLoss>(scale_);
    std::size_t used = 0;
    for (const Correspondence& m : matches) {
      const Point& q = model[m.target];
      if (!std::isfinite(q.normal_x)) continue;
      auto* cost = new ceres::AutoDiffCostFunction<PointToPlaneResidual, 1, 3, 3>(new PointToPlaneResidual(
          source[m.source].getVector3fMap().cast<double>() - centre, q.getVector3fMap().cast<double>() - centre,
          q.getNormalVector3fMap().cast<double>()));
      problem.AddResidualBlock(cost, loss.get(), rotation, translation);
      ++used;
    }
    if (used < 6) return std::nullopt;
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 10;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!summary.IsSolutionUsable()) return std::nullopt;
    const Eigen::Vector3d w(rotation[0], rotation[1], rotation[2]);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (w.norm() > 0) t.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    t.translation() = centre + Eigen::Vector3d(translation[0], translation[1], translation[2]) - t.linear() * centre;
    return t;
  }

 private:
  RobustLoss loss_;
  double scale_;
};

}  // namespace

std::unique_ptr<TransformEstimator> makeRobustPointToPlaneEstimator(RobustLoss loss, double loss_scale) {
  return std::make_unique<RobustPointToPlaneEstimator>(loss, loss_scale);
}

}  // namespace kitchenmap
