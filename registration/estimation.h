#pragma once
// Transform estimation, the third policy of an ICP iteration: the rigid motion that best brings
// the matched source points onto their model points.
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "registration/correspondence.h"

namespace kitchenmap {

class TransformEstimator {
 public:
  virtual ~TransformEstimator() = default;
  // The motion of the (already moved) source; empty when the matches cannot determine it
  // (too few, or all on a line).
  virtual std::optional<Eigen::Isometry3d> estimate(const Cloud& source, const Cloud& model,
                                                    const Correspondences& matches) const = 0;
};

// Point-to-point least squares, closed form by SVD of the cross-covariance (Arun / Umeyama).
std::unique_ptr<TransformEstimator> makeSvdEstimator();

// Point-to-plane least squares, linearised in the rotation (Low 2004); needs model normals.
std::unique_ptr<TransformEstimator> makePointToPlaneEstimator();

enum class RobustLoss { Huber, Cauchy };
// Point-to-plane with a robust loss of scale `loss_scale` metres, solved by Ceres; needs model
// normals. Matches beyond a few scales barely pull.
std::unique_ptr<TransformEstimator> makeRobustPointToPlaneEstimator(RobustLoss loss, double loss_scale);

}  // namespace kitchenmap
