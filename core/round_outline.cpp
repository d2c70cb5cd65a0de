#include "core/round_outline.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Dense>

#include "core/statistics.h"

namespace kitchenmap {
namespace {

// Each point's height slice, numbered from 0 in order of height; `count` is set to their number.
std::vector<int> sliceOf(const std::vector<SidePoint>& side, double slice_height, int& count) {
  std::map<long, int> index;
  for (const SidePoint& p : side) index.emplace(std::lround(std::floor(p.height / slice_height)), 0);
  count = 0;
  for (auto& [slice, k] : index) k = count++;
  std::vector<int> out;
  for (const SidePoint& p : side) out.push_back(index[std::lround(std::floor(p.height / slice_height))]);
  return out;
}

struct SlicedCircles {
  Eigen::Vector2d centre;
  Eigen::VectorXd radius;  // per slice
};

// The algebraic (Kasa) fit, one constant per slice, as a start; then Gauss-Newton on the
// geometric distances: the algebraic fit shrinks the circle of a short noisy arc.
std::optional<SlicedCircles> fitSlicedCircles(const std::vector<SidePoint>& side, const std::vector<int>& slice, int count) {
  const Eigen::Index n = Eigen::Index(side.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, 2 + count);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    a(i, 0) = side[i].position.x(), a(i, 1) = side[i].position.y(), a(i, 2 + slice[i]) = 1;
    b[i] = -side[i].position.squaredNorm();
  }
  const Eigen::VectorXd s = a.colPivHouseholderQr().solve(b);
  SlicedCircles c{-s.head<2>() / 2, Eigen::VectorXd(count)};
  for (int k = 0; k < count; ++k) {
    const double r2 = c.centre.squaredNorm() - s[2 + k];
    if (!(r2 > 0)) return std::nullopt;
    c.radius[k] = std::sqrt(r2);
  }
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, 2 + count);
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector2d d = side[i].position - c.centre;
      const double norm = std::max(d.norm(), 1e-12);
      j(i, 0) = -d.x() / norm, j(i, 1) = -d.y() / norm, j(i, 2 + slice[i]) = -1;
      r[i] = norm - c.radius[slice[i]];
    }
    const Eigen::VectorXd step = j.colPivHouseholderQr().solve(-r);
    c.centre += step.head<2>();
    c.radius += step.tail(count);
    if (step.norm() < 1e-7) break;
  }
  if (!(c.radius.minCoeff() > 0) || !c.centre.allFinite()) return std::nullopt;
  return c;
}

// Degrees round the centre that the points span: 360 less the widest gap between them.
double arcSpan(const std::vector<SidePoint>& side, const Eigen::Vector2d& centre) {
  std::vector<double> angle;
  for (const SidePoint& p : side) angle.push_back(std::atan2(p.position.y() - centre.y(), p.position.x() - centre.x()));
  std::sort(angle.begin(), angle.end());
  double gap = angle.front() + 2 * M_PI - angle.back();
  for (std::size_t i = 1; i < angle.size(); ++i) gap = std::max(gap, angle[i] - angle[i - 1]);
  return 360 - gap * 180 / M_PI;
}

// The median angle, in degrees, between the points' normals and the radii through them.
double medianNormalDeviation(const std::vector<SidePoint>& side, const Eigen::Vector2d& centre) {
  std::vector<double> deviation;
  for (const SidePoint& p : side) {
    const Eigen::Vector2d radius = (p.position - centre).normalized();
    const double sine = std::abs(radius.x() * p.normal.y() - radius.y() * p.normal.x()) / std::max(p.normal.norm(), 1e-12);
    deviation.push_back(std::asin(std::min(sine, 1.0)) * 180 / M_PI);
  }
  return median(std::move(deviation));
}

}  // namespace

std::optional<RoundAxis> roundOutline(const std::vector<SidePoint>& side, const RoundOutlineParams& params) {
  if (side.size() < params.min_side_points) return std::nullopt;
  int count = 0;
  const std::vector<int> slice = sliceOf(side, params.slice_height, count);
  const auto c = fitSlicedCircles(side, slice, count);
  if (!c || c->radius.maxCoeff() > params.max_radius) return std::nullopt;
  double squared = 0, radii = 0;
  for (std::size_t i = 0; i < side.size(); ++i) {
    squared += std::pow((side[i].position - c->centre).norm() - c->radius[slice[i]], 2);
    radii += c->radius[slice[i]];
  }
  if (std::sqrt(squared * double(side.size())) > params.max_residual_share * radii) return std::nullopt;
  if (arcSpan(side, c->centre) < params.min_arc) return std::nullopt;
  if (medianNormalDeviation(side, c->centre) > params.max_normal_deviation) return std::nullopt;
  return RoundAxis{c->centre, c->radius.maxCoeff()};
}

std::optional<RoundAxis> roundAxisSeenFromOneSide(const std::vector<SidePoint>& side, const RoundOutlineParams& params) {
  if (side.size() < params.min_side_points) return std::nullopt;
  Eigen::Vector2d facing = Eigen::Vector2d::Zero();
  for (const SidePoint& p : side) facing += p.normal.normalized() / double(side.size());
  if (!(facing.norm() >= params.min_one_side_facing)) return std::nullopt;
  const Eigen::Vector2d towards = facing.normalized(), across(-towards.y(), towards.x());
  std::vector<double> lateral;
  for (const SidePoint& p : side) lateral.push_back(across.dot(p.position));
  const double middle = (quantile(lateral, 0.02) + quantile(lateral, 0.98)) / 2;
  int count = 0;
  const std::vector<int> slice = sliceOf(side, params.slice_height, count);
  std::vector<std::vector<double>> offsets(count);
  for (std::size_t i = 0; i < side.size(); ++i) offsets[slice[i]].push_back(std::abs(lateral[i] - middle));
  std::vector<double> radius(count, 0), depth;
  for (int k = 0; k < count; ++k)
    if (offsets[k].size() >= 5) radius[k] = quantile(offsets[k], 0.98);
  for (std::size_t i = 0; i < side.size(); ++i) {
    const double r = radius[slice[i]], x = lateral[i] - middle;
    if (r > 0) depth.push_back(-towards.dot(side[i].position) + std::sqrt(std::max(0.0, r * r - x * x)));
  }
  const double widest = *std::max_element(radius.begin(), radius.end());
  if (depth.empty() || !(widest > 0) || widest > params.max_radius) return std::nullopt;
  return RoundAxis{middle * across - median(std::move(depth)) * towards, widest};
}

}  // namespace kitchenmap
