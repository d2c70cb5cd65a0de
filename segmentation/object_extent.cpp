#include "segmentation/object_extent.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace kitchenmap {

ObjectExtent objectExtent(const Cloud& cloud, const std::vector<std::uint32_t>& points, const Eigen::Vector4d& plane,
                          const ExtentParams& params, KnownShape shape) {
  const Eigen::Vector3d up = plane.head<3>();
  const Eigen::Vector3d u = up.unitOrthogonal(), v = up.cross(u), origin = -plane[3] * up;
  const double sin_side = std::sin(params.round.side_angle * M_PI / 180);
  const auto at = [&](const Eigen::Vector2d& q, double h) -> Eigen::Vector3d { return origin + q.x() * u + q.y() * v + h * up; };
  ObjectExtent e;
  Eigen::AlignedBox2d footprint;
  std::vector<SidePoint> side;
  double top = 0;
  for (std::uint32_t i : points) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    const Eigen::Vector2d q(u.dot(p - origin), v.dot(p - origin));
    const double h = up.dot(p - origin);
    footprint.extend(q);
    top = std::max(top, h);
    e.bbox.extend(p).extend(at(q, 0));
    const Eigen::Vector3d n = cloud[i].getNormalVector3fMap().cast<double>();
    if (std::abs(up.dot(n)) < sin_side) side.push_back({q, Eigen::Vector2d(u.dot(n), v.dot(n)), h});
  }
  Eigen::Vector2d middle = footprint.center();
  std::optional<RoundAxis> axis = roundOutline(side, params.round);
  if (!axis && shape == KnownShape::Round) axis = roundAxisSeenFromOneSide(side, params.round);
  if (axis) {
    middle = axis->centre;
    e.radius = axis->radius;
    for (int k = 0; k < 16; ++k) {
      const Eigen::Vector2d rim = middle + e.radius * Eigen::Vector2d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8));
      e.bbox.extend(at(rim, 0)).extend(at(rim, top));
    }
  }
  e.centre = at(middle, top / 2);
  return e;
}

}  // namespace kitchenmap
