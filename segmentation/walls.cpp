#include "segmentation/walls.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/statistics.h"

namespace kitchenmap {
namespace {

Eigen::Vector3d position(const Cloud& cloud, std::uint32_t i) { return cloud[i].getVector3fMap().cast<double>(); }

// Pieces whose planes agree and whose outlines lie side by side or one above the other (within
// `max_gap` along the plane), each group with its points not taken by a front. A chair's back
// and a shelf unit's side may share a plane metres apart; they are no wall together.
struct PlaneGroup {
  Eigen::Vector4d plane;
  double from, to;  // along up x normal
  std::vector<std::uint32_t> points;
};

std::pair<double, double> outlineAlong(const PlanePiece& piece, const Eigen::Vector3d& along) {
  double from = std::numeric_limits<double>::infinity(), to = -from;
  for (const Eigen::Vector3d& v : piece.outline) from = std::min(from, along.dot(v)), to = std::max(to, along.dot(v));
  return {from, to};
}

std::vector<PlaneGroup> groupByPlane(const std::vector<PlanePiece>& vertical, const std::vector<char>& on_front,
                                     const Eigen::Vector3d& up, const WallParams& params) {
  std::vector<PlaneGroup> groups;
  const double cos_angle = std::cos(params.same_plane_angle_deg * M_PI / 180);
  for (const PlanePiece& piece : vertical) {
    PlaneGroup* group = nullptr;
    for (PlaneGroup& g : groups) {
      const double cos = g.plane.head<3>().dot(piece.plane.head<3>());
      const double offset = std::abs(cos > 0 ? g.plane[3] - piece.plane[3] : g.plane[3] + piece.plane[3]);
      const auto [from, to] = outlineAlong(piece, up.cross(g.plane.head<3>()).normalized());
      const bool beside = from <= g.to + params.max_gap && to >= g.from - params.max_gap;
      if (std::abs(cos) >= cos_angle && offset <= params.same_plane_distance && beside) group = &g;
    }
    const Eigen::Vector3d normal = (group ? group->plane : piece.plane).head<3>();
    const auto [from, to] = outlineAlong(piece, up.cross(normal).normalized());
    if (!group) group = &groups.emplace_back(PlaneGroup{piece.plane, from, to, {}});
    group->from = std::min(group->from, from), group->to = std::max(group->to, to);
    for (std::uint32_t i : piece.points)
      if (!on_front[i]) group->points.push_back(i);
  }
  return groups;
}

// The `share` to 1 - `share` quantiles of the points' coordinates along `direction`.
std::pair<double, double> extentAlong(const Cloud& cloud, const std::vector<std::uint32_t>& points, const Eigen::Vector3d& direction,
                                      double share) {
  std::vector<double> values;
  values.reserve(points.size());
  for (std::uint32_t i : points) values.push_back(direction.dot(position(cloud, i)));
  return {quantile(values, share), quantile(values, 1 - share)};
}

// The unit direction along the wall, horizontal.
Eigen::Vector3d alongWall(const Wall& wall, const Eigen::Vector3d& up) { return up.cross(wall.plane.head<3>()).normalized(); }

// Whether the group's plane, turned to face into the room as `inward`, bounds the model: almost
// none of the points along the group's extent lie behind it.
bool bounds(const Cloud& cloud, const Eigen::Vector4d& inward, const Eigen::Vector3d& up, const PlaneGroup& g,
            const WallParams& params) {
  const Eigen::Vector3d along = up.cross(g.plane.head<3>()).normalized();  // as the group's extent was measured
  std::size_t beside = 0, behind = 0;
  for (const Point& q : cloud) {
    const Eigen::Vector3d p = q.getVector3fMap().cast<double>();
    const double a = along.dot(p);
    if (a < g.from || a > g.to) continue;
    ++beside;
    behind += inward.head<3>().dot(p) + inward[3] < -params.behind_depth;
  }
  return beside > 0 && double(behind) <= params.max_behind_share * double(beside);
}

}  // namespace

std::vector<Wall> findWalls(const Cloud& cloud, const std::vector<PlanePiece>& vertical,
                            const std::vector<DetectedFront>& fronts, const Eigen::Vector3d& up, const WallParams& params) {
  std::vector<char> on_front(cloud.size(), 0);
  for (const DetectedFront& f : fronts)
    for (std::uint32_t i : f.points) on_front[i] = 1;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::uint32_t i = 0; i < cloud.size(); ++i) centre += position(cloud, i);
  if (!cloud.empty()) centre /= double(cloud.size());
  std::vector<Wall> walls;
  for (PlaneGroup& g : groupByPlane(vertical, on_front, up, params)) {
    if (g.points.size() < 3) continue;
    Wall w;
    w.plane = g.plane.head<3>().dot(centre) + g.plane[3] < 0 ? Eigen::Vector4d(-g.plane) : g.plane;
    const auto [bottom, top] = extentAlong(cloud, g.points, up, 0.02);  // a few stray points do not make a wall
    const bool tall = top - bottom >= params.min_height;
    if (!tall && !(top - bottom >= params.min_bounding_height && bounds(cloud, w.plane, up, g, params))) continue;
    std::sort(g.points.begin(), g.points.end());
    g.points.erase(std::unique(g.points.begin(), g.points.end()), g.points.end());
    w.points = std::move(g.points);
    std::tie(w.from, w.to) = extentAlong(cloud, w.points, alongWall(w, up), 0.0);
    walls.push_back(std::move(w));
  }
  return walls;
}

std::vector<char> pointsAtWalls(const Cloud& cloud, const std::vector<Wall>& walls, const Eigen::Vector3d& up,
                                const WallParams& params) {
  std::vector<char> at(cloud.size(), 0);
  for (const Wall& w : walls) {
    const Eigen::Vector3d along = alongWall(w, up);
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d p = position(cloud, i);
      const double a = along.dot(p);
      const double d = w.plane.head<3>().dot(p) + w.plane[3];
      if (d <= params.band && d >= -params.behind_depth && a >= w.from - params.band && a <= w.to + params.band) at[i] = 1;
    }
    for (std::uint32_t i : w.points) at[i] = 1;
  }
  return at;
}

}  // namespace kitchenmap
