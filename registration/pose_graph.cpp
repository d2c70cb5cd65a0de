#include "registration/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>

namespace kitchenmap {
namespace {

struct PoseBlock {
  double q[4];  // x y z w, Eigen's storage order
  double t[3];
};

// The 6-vector of a relative pose error: translation scaled to radians, and twice the
// quaternion's vector part (the small rotation angle times its axis).
template <typename T>
void poseError(const Eigen::Quaternion<T>& q, const Eigen::Matrix<T, 3, 1>& t, double metres_per_radian, T* residual) {
  for (int k = 0; k < 3; ++k) residual[k] = t[k] / T(metres_per_radian);
  const T sign = q.w() < T(0) ? T(-1) : T(1);
  for (int k = 0; k < 3; ++k) residual[3 + k] = T(2) * sign * q.vec()[k];
}

// The square root of an edge's information in residual coordinates (translation / scale first,
// then rotation), so that |sqrt_information * residual|^2 is the edge's cost.
Information residualSqrtInformation(const Information& information, double scale) {
  Information permuted;  // (w, v) -> (v, w), with v measured in units of `scale`
  permuted << information.bottomRightCorner<3, 3>() * scale * scale, information.bottomLeftCorner<3, 3>() * scale,
      information.topRightCorner<3, 3>() * scale, information.topLeftCorner<3, 3>();
  const double regularisation = 1e-9 * std::max(1e-12, permuted.trace());
  const Eigen::LLT<Information> llt(permuted + regularisation * Information::Identity());
  return llt.matrixU();
}

struct EdgeResidual {
  EdgeResidual(const Eigen::Isometry3d& relative, const Information& information, double scale)
      : q_measured(relative.linear()), t_measured(relative.translation()),
        sqrt_information(residualSqrtInformation(information, scale)), scale(scale) {}

  template <typename T>
  bool operator()(const T* q_from, const T* t_from, const T* q_to, const T* t_to, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qf(q_from), qt(q_to);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> tf(t_from), tt(t_to);
    // Estimated relative (from -> to) = pose_to^-1 * pose_from; error = measured^-1 * estimated.
    const Eigen::Quaternion<T> q_est = qt.conjugate() * qf;
    const Eigen::Matrix<T, 3, 1> t_est = qt.conjugate() * (tf - tt);
    const Eigen::Quaternion<T> q_inv = q_measured.conjugate().cast<T>();
    const Eigen::Quaternion<T> q_err = q_inv * q_est;
    const Eigen::Matrix<T, 3, 1> t_err = q_inv * (t_est - t_measured.cast<T>());
    T raw[6];
    poseError(q_err, t_err, scale, raw);
    for (int r = 0; r < 6; ++r) {
      residual[r] = T(0);
      for (int c = r; c < 6; ++c) residual[r] += T(sqrt_information(r, c)) * raw[c];
    }
    return true;
  }

  Eigen::Quaterniond q_measured;
  Eigen::Vector3d t_measured;
  Information sqrt_information;
  double scale;
};

struct PriorResidual {
  PriorResidual(const Eigen::Isometry3d& pose, double weight, double scale)
      : q_prior(pose.linear()), t_prior(pose.translation()), sqrt_weight(std::sqrt(weight)), scale(scale) {}

  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qe(q);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> te(t);
    const Eigen::Quaternion<T> q_inv = q_prior.conjugate().cast<T>();
    poseError(Eigen::Quaternion<T>(q_inv * qe), Eigen::Matrix<T, 3, 1>(q_inv * (te - t_prior.cast<T>())), scale, residual);
    for (int k = 0; k < 6; ++k) residual[k] *= T(sqrt_weight);
    return true;
  }

  Eigen::Quaterniond q_prior;
  Eigen::Vector3d t_prior;
  double sqrt_weight, scale;
};

// An edge's cost (chi-square) at the poses, as the solver sees it.
double edgeChiSquare(const PoseGraphEdge& e, const std::vector<Eigen::Isometry3d>& poses, double scale) {
  const auto block = [](const Eigen::Isometry3d& pose) {
    const Eigen::Quaterniond q(pose.linear());
    return PoseBlock{{q.x(), q.y(), q.z(), q.w()}, {pose.translation().x(), pose.translation().y(), pose.translation().z()}};
  };
  const PoseBlock from = block(poses[e.from]), to = block(poses[e.to]);
  double residual[6];
  EdgeResidual(e.relative, e.information, scale)(from.q, from.t, to.q, to.t, residual);
  double sum = 0;
  for (double r : residual) sum += r * r;
  return sum;
}

// The direction of translation an edge fixes best: the strongest eigenvector of its translation
// information with the rotation marginalised out.
Eigen::Vector3d bestFixedDirection(const Information& information) {
  const Eigen::Matrix3d rr = information.topLeftCorner<3, 3>(), rt = information.topRightCorner<3, 3>();
  const Eigen::Matrix3d marginal = information.bottomRightCorner<3, 3>() - rt.transpose() * rr.ldlt().solve(rt);
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(marginal).eigenvectors().col(2);
}

// The priors' sigma: along an edge's best-fixed direction the edge is far more accurate than
// the priors, so the difference there between the priors' relative pose and the edge's is the
// error of two priors. The median over edges, as the standard deviation of one prior (the
// median of a chi-square of one degree of freedom is 0.455). Nothing with fewer than 3 edges.
std::optional<double> priorSigmaFromEdges(const std::vector<PoseGraphEdge>& edges, const std::vector<PosePrior>& priors) {
  std::vector<const PosePrior*> of_scan;
  for (const PosePrior& p : priors) {
    if (of_scan.size() <= p.scan) of_scan.resize(p.scan + 1, nullptr);
    of_scan[p.scan] = &p;
  }
  std::vector<double> squares;
  for (const PoseGraphEdge& e : edges) {
    const PosePrior* from = e.from < of_scan.size() ? of_scan[e.from] : nullptr;
    const PosePrior* to = e.to < of_scan.size() ? of_scan[e.to] : nullptr;
    if (!from || !to) continue;
    const Eigen::Vector3d difference = (e.relative.inverse() * (to->pose.inverse() * from->pose)).translation();
    squares.push_back(std::pow(difference.dot(bestFixedDirection(e.information)), 2));
  }
  if (squares.size() < 3) return std::nullopt;
  std::nth_element(squares.begin(), squares.begin() + long(squares.size() / 2), squares.end());
  return std::sqrt(squares[squares.size() / 2] / (2 * 0.455));
}

}  // namespace

std::vector<Eigen::Isometry3d> optimisePoseGraph(const std::vector<Eigen::Isometry3d>& initial,
                                                 const std::vector<PoseGraphEdge>& edges,
                                                 const std::vector<PosePrior>& priors, const PoseGraphParams& params,
                                                 const std::vector<bool>& held) {
  if (initial.empty() || (edges.empty() && priors.empty())) return initial;
  std::vector<PoseBlock> blocks(initial.size());
  for (std::size_t i = 0; i < initial.size(); ++i) {
    const Eigen::Quaterniond q(initial[i].linear());
    blocks[i] = {{q.x(), q.y(), q.z(), q.w()}, {initial[i].translation().x(), initial[i].translation().y(), initial[i].translation().z()}};
  }
  ceres::Problem problem;
  for (const PoseGraphEdge& e : edges) {
    auto* cost = new ceres::AutoDiffCostFunction<EdgeResidual, 6, 4, 3, 4, 3>(
        new EdgeResidual(e.relative, e.information, params.metres_per_radian));
    ceres::LossFunction* loss = params.edge_loss_chi_square > 0 ? new ceres::CauchyLoss(std::sqrt(params.edge_loss_chi_square)) : nullptr;
    problem.AddResidualBlock(cost, loss, blocks[e.from].q, blocks[e.from].t, blocks[e.to].q, blocks[e.to].t);
  }
  for (const PosePrior& p : priors) {
    auto* cost = new ceres::AutoDiffCostFunction<PriorResidual, 6, 4, 3>(new PriorResidual(p.pose, p.weight, params.metres_per_radian));
    problem.AddResidualBlock(cost, nullptr, blocks[p.scan].q, blocks[p.scan].t);
  }
  for (PoseBlock& b : blocks)
    if (problem.HasParameterBlock(b.q)) problem.SetManifold(b.q, new ceres::EigenQuaternionManifold);
  const auto hold = [&](PoseBlock& b) {
    if (!problem.HasParameterBlock(b.q)) return;
    problem.SetParameterBlockConstant(b.q);
    problem.SetParameterBlockConstant(b.t);
  };
  const bool any_held = std::find(held.begin(), held.end(), true) != held.end();
  for (std::size_t i = 0; i < held.size() && i < blocks.size(); ++i)
    if (held[i]) hold(blocks[i]);
  if (priors.empty() && !any_held) hold(blocks[0]);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params.max_iterations;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  std::vector<Eigen::Isometry3d> poses = initial;
  if (!summary.IsSolutionUsable()) return poses;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    poses[i] = Eigen::Isometry3d::Identity();
    poses[i].linear() = Eigen::Quaterniond(blocks[i].q[3], blocks[i].q[0], blocks[i].q[1], blocks[i].q[2]).normalized().toRotationMatrix();
    poses[i].translation() = Eigen::Vector3d(blocks[i].t[0], blocks[i].t[1], blocks[i].t[2]);
  }
  return poses;
}

std::vector<Eigen::Isometry3d> optimiseWeighedPoseGraph(const std::vector<Eigen::Isometry3d>& initial,
                                                        std::vector<PoseGraphEdge> edges, std::vector<PosePrior> priors,
                                                        const PoseGraphParams& params, PoseGraphWeights* weights,
                                                        const std::vector<bool>& held) {
  constexpr std::size_t kMinEdges = 3;
  const std::optional<double> prior_sigma = priorSigmaFromEdges(edges, priors);
  // Without priors, the edges (at least kMinEdges of them) are still weighed against each other.
  if (!prior_sigma && (!priors.empty() || edges.size() < kMinEdges)) return optimisePoseGraph(initial, edges, priors, params, held);
  double sigma = 0;  // without priors nothing to weigh them by (PoseGraphWeights: their own weights kept)
  if (prior_sigma) {
    sigma = std::max(params.min_prior_sigma, *prior_sigma);
    for (PosePrior& p : priors) p.weight = 1 / (sigma * sigma);
  }
  const std::vector<Eigen::Isometry3d> poses = optimisePoseGraph(initial, edges, priors, params, held);
  double chi_square = 0;
  for (const PoseGraphEdge& e : edges) chi_square += edgeChiSquare(e, poses, params.metres_per_radian);
  constexpr double kEdgeFreedom = 6;  // degrees of freedom of an edge's chi-square
  const double factor = std::max(1.0, chi_square / (kEdgeFreedom * double(edges.size())));
  for (PoseGraphEdge& e : edges) e.information /= factor;
  if (weights) *weights = {factor, sigma};
  // Now that an edge's chi-square is about its degrees of freedom on average, one that slid
  // along the row (a registration across a small overlap, centimetres off where the others agree
  // within millimetres) weighs less the farther it disagrees: half at the average, a tenth at ten
  // times it.
  PoseGraphParams robust = params;
  robust.edge_loss_chi_square = kEdgeFreedom;
  return optimisePoseGraph(poses, edges, priors, robust, held);
}

}  // namespace kitchenmap
