#pragma once
// RnDICP's iteration (Rusu et al., section III-B step 6), assembled from three policies:
// correspondence search, rejection, estimation. Drive it step by step (setModel / setData /
// performNextIteration, to watch or benchmark iterations) or call match() once.
#include <deque>
#include <memory>

#include <Eigen/Geometry>

#include "registration/correspondence.h"
#include "registration/estimation.h"
#include "registration/rejection.h"

namespace kitchenmap {

struct IcpComponents {
  std::unique_ptr<CorrespondenceSearch> search;
  std::unique_ptr<CorrespondenceRejector> rejector;
  std::unique_ptr<TransformEstimator> estimator;
};

struct IcpParams {
  int max_iterations = 100;
  double rotation_epsilon = 1e-5;     // radians: converged once an iteration rotates less ...
  double translation_epsilon = 1e-6;  // ... and moves less than this many metres, or once the
                                      // net motion over the last k <= 10 steps is below k times
                                      // these (matches flipping between sets make ICP cycle or
                                      // creep without getting anywhere)
  double error_threshold = 0;         // metres: converged once the RMS match distance is below
};

struct IcpState {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // data -> model
  int iterations = 0;
  bool converged = false;
  bool failed = false;        // the matches stopped determining the motion
  std::size_t matches = 0;    // kept by the rejector in the last iteration
  double rmse = 0;            // metres, RMS distance of those matches
  double last_rotation = 0;   // radians and metres moved by the last iteration
  double last_translation = 0;
};

class RnDIcp {
 public:
  RnDIcp(IcpComponents components, const IcpParams& params);
  // `model` must outlive the registration and carry normals for point-to-plane estimators.
  void setModel(const Cloud& model);
  // Copied; its normals turn with the transform.
  void setData(const Cloud& data);
  // The start (data -> model); restarts the iteration count and the rejector.
  void setTransform(const Eigen::Isometry3d& data_to_model);
  // One iteration: match, reject, estimate, apply. False once converged, failed, or at the
  // iteration limit (then nothing changes).
  bool performNextIteration();
  const IcpState& state() const { return state_; }
  bool done() const;

 private:
  void moveData();
  bool isSmall(const Eigen::Isometry3d& motion, double steps = 1) const;
  bool madeNoNetProgress() const;

  static constexpr std::size_t kProgressWindow = 10;  // steps over which net progress is judged

  IcpComponents components_;
  IcpParams params_;
  const Cloud* model_ = nullptr;
  Cloud data_, moved_;
  Correspondences matches_;
  IcpState state_;
  std::deque<Eigen::Isometry3d> recent_;  // the transforms before the last few steps, newest first
};

// Stateless: registers `data` onto `model` from `initial` until done.
IcpState match(const Cloud& model, const Cloud& data, IcpComponents components, const IcpParams& params,
               const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity());

}  // namespace kitchenmap
