#pragma once
// Joint refinement of scan poses (multi-view registration): a pose graph whose edges are the
// pairwise registrations between overlapping scans, solved with Ceres, so that the small error
// of each pair does not accumulate along the sequence.
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

namespace kitchenmap {

using Information = Eigen::Matrix<double, 6, 6>;

struct PoseGraphEdge {
  std::size_t from = 0, to = 0;  // scan indices
  Eigen::Isometry3d relative = Eigen::Isometry3d::Identity();  // scan `from` frame -> scan `to` frame
  // How well the registration fixed each direction of the relative pose, for a small motion
  // (rotation w, translation v) in the `from` frame: the cost of (w, v) is (w, v)' I (w, v).
  // A point-to-plane Hessian: a wall of fronts fixes nothing along itself, and so the graph
  // leaves those directions to the other edges and the priors.
  Information information = Information::Identity();
};

struct PosePrior {
  std::size_t scan = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // scan frame -> world, e.g. a sensor pose
  double weight = 1;
};

struct PoseGraphParams {
  double metres_per_radian = 1.0;  // weighs translation against rotation error (the scene's scale)
  int max_iterations = 50;
  double min_prior_sigma = 0.001;  // metres: optimiseWeighedPoseGraph never trusts a prior more
  // > 0: each edge's cost s (its chi-square) enters as c log(1 + s / c) with c this (Cauchy), so
  // that an edge far off the others weighs little; 0: as s.
  double edge_loss_chi_square = 0;
};

// The poses (scan frame -> world) that best agree with the edges and the priors, from `initial`.
// Poses marked in `held` stay as they are; without priors or held poses the first pose stays
// (the gauge). Poses no edge or prior touches stay.
std::vector<Eigen::Isometry3d> optimisePoseGraph(const std::vector<Eigen::Isometry3d>& initial,
                                                 const std::vector<PoseGraphEdge>& edges,
                                                 const std::vector<PosePrior>& priors, const PoseGraphParams& params,
                                                 const std::vector<bool>& held = {});

// How much the edges and the priors were trusted in the end.
struct PoseGraphWeights {
  double edge_variance_factor = 1;  // the edges' information was divided by this (>= 1)
  double prior_sigma = 0;           // metres: the priors' estimated accuracy; 0: their own weights kept
};

// Solves the graph twice, weighing edges against priors by how well each agrees with the rest
// (variance component estimation). A registration's Hessian claims far more than it knows: along
// a row of plain fronts it fixes the motion to a millimetre where the result is centimetres off,
// and so the priors, however good, would never count; and a sensor pose's accuracy is rarely
// known. First the priors' sigma is estimated from how far the priors' relative poses are from the
// edges' along each edge's best-fixed direction of translation (the median over edges; at least
// `min_prior_sigma`). After a solve with it, the edges' information is divided by their
// chi-square per degree of freedom, and it is solved again, the edges under a Cauchy loss at their
// 6 degrees of freedom, so that a registration that slid along the row gives way to the rest.
// Good sensor poses are then kept along the row, and poor ones corrected where the scans can
// tell. Without priors the edges are weighed against each other alone (the same two solves), so
// that one that slid still gives way to the rest; with fewer than 3 edges, or with priors but
// fewer than 3 edges between poses with priors, this is optimisePoseGraph. Poses marked in
// `held` stay as they are.
std::vector<Eigen::Isometry3d> optimiseWeighedPoseGraph(const std::vector<Eigen::Isometry3d>& initial,
                                                        std::vector<PoseGraphEdge> edges, std::vector<PosePrior> priors,
                                                        const PoseGraphParams& params, PoseGraphWeights* weights = nullptr,
                                                        const std::vector<bool>& held = {});

}  // namespace kitchenmap
