#include "core/polygon.h"

#include <cmath>

namespace kitchenmap {

double doubleSignedArea(const std::vector<Eigen::Vector2d>& polygon) {
  double a = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& p = polygon[k];
    const Eigen::Vector2d& q = polygon[(k + 1) % polygon.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

Eigen::Vector2d areaCentroid(const std::vector<Eigen::Vector2d>& polygon) {
  const double a2 = doubleSignedArea(polygon);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  if (std::abs(a2) < 1e-18) {
    for (const auto& p : polygon) c += p;
    return polygon.empty() ? c : Eigen::Vector2d(c / double(polygon.size()));
  }
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& p = polygon[k];
    const Eigen::Vector2d& q = polygon[(k + 1) % polygon.size()];
    c += (p + q) * (p.x() * q.y() - q.x() * p.y());
  }
  return c / (3 * a2);
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t k = 0, j = polygon.size() - 1; k < polygon.size(); j = k++) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) inside = !inside;
  }
  return inside;
}

}  // namespace kitchenmap
