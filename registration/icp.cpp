#include "registration/icp.h"

#include <cmath>
#include <deque>

namespace kitchenmap {

RnDIcp::RnDIcp(IcpComponents components, const IcpParams& params) : components_(std::move(components)), params_(params) {}

void RnDIcp::setModel(const Cloud& model) {
  model_ = &model;
  components_.search->setModel(model);
}

void RnDIcp::setData(const Cloud& data) {
  data_ = data;
  moveData();
}

void RnDIcp::setTransform(const Eigen::Isometry3d& data_to_model) {
  state_ = IcpState();
  state_.transform = data_to_model;
  recent_.clear();
  components_.rejector->reset();
  moveData();
}

void RnDIcp::moveData() {
  moved_ = data_;
  const Eigen::Matrix3f r = state_.transform.linear().cast<float>();
  const Eigen::Vector3f t = state_.transform.translation().cast<float>();
  for (Point& p : moved_) {
    p.getVector3fMap() = r * p.getVector3fMap() + t;
    p.getNormalVector3fMap() = r * p.getNormalVector3fMap();
  }
}

bool RnDIcp::done() const {
  return state_.converged || state_.failed || state_.iterations >= params_.max_iterations;
}

bool RnDIcp::performNextIteration() {
  if (done() || model_ == nullptr) return false;
  components_.search->find(moved_, matches_);
  components_.rejector->reject(matches_);
  ++state_.iterations;
  state_.matches = matches_.size();
  double sum_sq = 0;
  for (const Correspondence& m : matches_) sum_sq += double(m.distance) * m.distance;
  state_.rmse = matches_.empty() ? 0 : std::sqrt(sum_sq / double(matches_.size()));
  const std::optional<Eigen::Isometry3d> step = components_.estimator->estimate(moved_, *model_, matches_);
  if (!step) {
    state_.failed = true;
    return false;
  }
  recent_.push_front(state_.transform);
  if (recent_.size() > kProgressWindow) recent_.pop_back();
  state_.transform = *step * state_.transform;
  state_.last_rotation = Eigen::AngleAxisd(step->linear()).angle();
  state_.last_translation = step->translation().norm();
  moveData();
  state_.converged = isSmall(*step) || madeNoNetProgress() ||
                     (params_.error_threshold > 0 && state_.rmse < params_.error_threshold);
  return true;
}

bool RnDIcp::isSmall(const Eigen::Isometry3d& motion, double steps) const {
  return Eigen::AngleAxisd(motion.linear()).angle() < steps * params_.rotation_epsilon &&
         motion.translation().norm() < steps * params_.translation_epsilon;
}

// Matches that flip between a few sets make the iteration cycle through the same transforms, or
// creep along a weakly constrained direction (a wall of fronts), for ever. When the net motion
// over the last k steps (recent_[k - 1] is the transform k steps ago) is below k single-step
// epsilons, more iterations change nothing that matters.
bool RnDIcp::madeNoNetProgress() const {
  for (std::size_t k = 2; k <= recent_.size(); ++k)
    if (isSmall(recent_[k - 1].inverse() * state_.transform, double(k))) return true;
  return false;
}

IcpState match(const Cloud& model, const Cloud& data, IcpComponents components, const IcpParams& params,
               const Eigen::Isometry3d& initial) {
  RnDIcp icp(std::move(components), params);
  icp.setModel(model);
  icp.setData(data);
  icp.setTransform(initial);
  while (icp.performNextIteration()) {
  }
  return icp.state();
}

}  // namespace kitchenmap
