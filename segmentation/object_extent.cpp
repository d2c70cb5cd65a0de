#include "segmentation/object_extent.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Dense>

namespace kitchenmap {
namespace {

struct Circle {
  Eigen::Vector2d centre;
  double radius = 0;
};

// The algebraic (Kasa) fit as a start, then Gauss-Newton on the geometric distances: the
// algebraic fit shrinks the circle of a short noisy arc.
std::optional<Circle> fitCircle(const std::vector<Eigen::Vector2d>& q) {
  Eigen::MatrixXd a(q.size(), 3);
  Eigen::VectorXd b(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    a.row(i) << q[i].x(), q[i].y(), 1;
    b[i] = -q[i].squaredNorm();
  }
  const Eigen::Vector3d s = a.colPivHouseholderQr().solve(b);
  Circle c{-s.head<2>() / 2, 0};
  const double r2 = c.centre.squaredNorm() - s[2];
  if (!(r2 > 0)) return std::nullopt;
  c.radius = std::sqrt(r2);
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::MatrixXd j(q.size(), 3);
    Eigen::VectorXd r(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
      const Eigen::Vector2d d = q[i] - c.centre;
      const double n = std::max(d.norm(), 1e-12);
      j.row(i) << -d.x() / n, -d.y() / n, -1;
      r[i] = n - c.radius;
    }
    const Eigen::Vector3d step = j.colPivHouseholderQr().solve(-r);
    c.centre += step.head<2>();
    c.radius += step[2];
    if (step.norm() < 1e-7) break;
  }
  if (!(c.radius > 0) || !c.centre.allFinite()) return std::nullopt;
  return c;
}

// Degrees of the circle that the points span: 360 less the widest gap between them round it.
double arcSpan(const std::vector<Eigen::Vector2d>& q, const Circle& c) {
  std::vector<double> angle;
  for (const Eigen::Vector2d& p : q) angle.push_back(std::atan2(p.y() - c.centre.y(), p.x() - c.centre.x()));
  std::sort(angle.begin(), angle.end());
  double gap = angle.front() + 2 * M_PI - angle.back();
  for (std::size_t i = 1; i < angle.size(); ++i) gap = std::max(gap, angle[i] - angle[i - 1]);
  return 360 - gap * 180 / M_PI;
}

// The circle the sideways-facing points lie on, when they do.
std::optional<Circle> roundOutline(const std::vector<Eigen::Vector2d>& side, const ExtentParams& params) {
  if (side.size() < params.min_side_points) return std::nullopt;
  const auto c = fitCircle(side);
  if (!c || c->radius > params.max_radius) return std::nullopt;
  double squared = 0;
  for (const Eigen::Vector2d& p : side) squared += std::pow((p - c->centre).norm() - c->radius, 2);
  if (std::sqrt(squared / double(side.size())) > params.max_residual_share * c->radius) return std::nullopt;
  if (arcSpan(side, *c) < params.min_arc) return std::nullopt;
  return c;
}

}  // namespace

ObjectExtent objectExtent(const Cloud& cloud, const std::vector<std::uint32_t>& points, const Eigen::Vector4d& plane,
                          const ExtentParams& params) {
  const Eigen::Vector3d up = plane.head<3>();
  const Eigen::Vector3d u = up.unitOrthogonal(), v = up.cross(u), origin = -plane[3] * up;
  const double sin_side = std::sin(params.side_angle * M_PI / 180);
  const auto at = [&](const Eigen::Vector2d& q, double h) -> Eigen::Vector3d { return origin + q.x() * u + q.y() * v + h * up; };
  ObjectExtent e;
  Eigen::AlignedBox2d footprint;
  std::vector<Eigen::Vector2d> side;
  double top = 0;
  for (std::uint32_t i : points) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    const Eigen::Vector2d q(u.dot(p - origin), v.dot(p - origin));
    footprint.extend(q);
    top = std::max(top, up.dot(p - origin));
    e.bbox.extend(p).extend(at(q, 0));
    if (std::abs(up.dot(cloud[i].getNormalVector3fMap().cast<double>())) < sin_side) side.push_back(q);
  }
  Eigen::Vector2d middle = footprint.center();
  if (const auto circle = roundOutline(side, params)) {
    middle = circle->centre;
    e.radius = circle->radius;
    for (int k = 0; k < 16; ++k) {
      const Eigen::Vector2d rim = middle + e.radius * Eigen::Vector2d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8));
      e.bbox.extend(at(rim, 0)).extend(at(rim, top));
    }
  }
  e.centre = at(middle, top / 2);
  return e;
}

}  // namespace kitchenmap
