#include "core/line_of_sight.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kitchenmap {

LineOfSight::LineOfSight(const Cloud& cloud, const std::vector<std::uint64_t>& views, const std::vector<Viewpoint>& viewpoints,
                         double tolerance, double bin_degrees)
    : bin_(bin_degrees * M_PI / 180),
      columns_(int(std::ceil(2 * M_PI / bin_))),
      rows_(int(std::ceil(M_PI / bin_)) + 1),
      tolerance_(tolerance) {
  for (const Viewpoint& v : viewpoints)
    views_.push_back({v.origin, std::vector<float>(std::size_t(columns_) * rows_, std::numeric_limits<float>::infinity())});
  for (std::size_t i = 0; i < cloud.size() && i < views.size(); ++i)
    for (std::size_t k = 0; k < viewpoints.size(); ++k) {
      if (!(views[i] & viewpoints[k].view_bit)) continue;
      const Eigen::Vector3d offset = cloud[i].getVector3fMap().cast<double>() - views_[k].origin;
      const double range = offset.norm();
      if (!(range > 0)) continue;
      const Eigen::Vector2i b = binOf(offset / range);
      float& nearest = views_[k].nearest[std::size_t(b.y()) * columns_ + b.x()];
      nearest = std::min(nearest, float(range));
    }
}

Eigen::Vector2i LineOfSight::binOf(const Eigen::Vector3d& d) const {
  const int column = int(std::floor((std::atan2(d.y(), d.x()) + M_PI) / bin_)) % columns_;
  const int row = std::clamp(int(std::floor((std::asin(std::clamp(d.z(), -1.0, 1.0)) + M_PI / 2) / bin_)), 0, rows_ - 1);
  return {column, row};
}

float LineOfSight::nearestAround(const View& view, const Eigen::Vector2i& bin) const {
  float nearest = std::numeric_limits<float>::infinity();
  for (int dr = -1; dr <= 1; ++dr) {
    const int row = bin.y() + dr;
    if (row < 0 || row >= rows_) continue;
    for (int dc = -1; dc <= 1; ++dc) {
      const int column = (bin.x() + dc + columns_) % columns_;
      nearest = std::min(nearest, view.nearest[std::size_t(row) * columns_ + column]);
    }
  }
  return nearest;
}

LineOfSight::Sight LineOfSight::sightOf(const Eigen::Vector3d& p) const {
  Sight sight = Sight::OutOfView;
  for (const View& view : views_) {
    const Eigen::Vector3d offset = p - view.origin;
    const double range = offset.norm();
    if (!(range > 0)) continue;
    const float nearest = nearestAround(view, binOf(offset / range));
    if (std::isinf(nearest)) continue;
    if (nearest > range + tolerance_) return Sight::Empty;
    if (nearest >= range - tolerance_) sight = Sight::Seen;
    else if (sight == Sight::OutOfView) sight = Sight::Hidden;
  }
  return sight;
}

}  // namespace kitchenmap
