#include "segmentation/walls.h"

#include <algorithm>
#include <cmath>
#include <iterator>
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
  double band;      // the widest band of its pieces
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
    if (!group) group = &groups.emplace_back(PlaneGroup{piece.plane, from, to, piece.band, {}});
    group->from = std::min(group->from, from), group->to = std::max(group->to, to);
    group->band = std::max(group->band, piece.band);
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

// Whether the plane (normal into the room) bounds the model: almost none of the model's points lie
// behind it, and most of its own points were seen from the room (their normals, turned towards
// the sensors, face into it). The face of a box on a table, seen from a sensor between the table
// and the room's edge, has little behind it but was seen from behind.
bool bounds(const Cloud& cloud, const std::vector<std::uint32_t>& points, const Eigen::Vector4d& inward,
            const WallParams& params) {
  std::size_t facing_in = 0;
  for (std::uint32_t i : points) facing_in += inward.head<3>().dot(cloud[i].getNormalVector3fMap().cast<double>()) > 0;
  if (2 * facing_in < points.size()) return false;
  std::size_t behind = 0;
  for (const Point& q : cloud) behind += inward.head<3>().dot(q.getVector3fMap().cast<double>()) + inward[3] < -params.behind_depth;
  return double(behind) <= params.max_behind_share * double(cloud.size());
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
    const bool tall = top - bottom >= params.min_height && g.to - g.from >= params.min_width;
    if (!tall && top - bottom < params.min_bounding_height) continue;
    w.bounding = bounds(cloud, g.points, w.plane, params);  // a pass over the whole model: only for groups high enough to be walls
    if (!tall && !w.bounding) continue;
    std::sort(g.points.begin(), g.points.end());
    g.points.erase(std::unique(g.points.begin(), g.points.end()), g.points.end());
    w.points = std::move(g.points);
    w.band = std::max(params.band, 2 * g.band);
    // Along the pieces' outlines (false fronts on the wall included); `along` turns with the normal.
    const bool turned = w.plane.head<3>().dot(g.plane.head<3>()) < 0;
    w.from = turned ? -g.to : g.from, w.to = turned ? -g.from : g.to;
    walls.push_back(std::move(w));
  }
  return walls;
}

void dropFrontsOnWalls(std::vector<DetectedFront>& fronts, std::vector<Wall>& walls, const Eigen::Vector3d& up,
                       const WallParams& params) {
  const auto wallUnder = [&](const DetectedFront& f) -> Wall* {
    const Eigen::Vector3d centre = (f.corners[0] + f.corners[2]) / 2;
    for (Wall& w : walls) {
      // The centre alone: a front across the wall's plane would stand in the wall.
      const double along = alongWall(w, up).dot(centre);
      if (std::abs(w.plane.head<3>().dot(centre) + w.plane[3]) <= w.band && along >= w.from && along <= w.to) return &w;
    }
    return nullptr;
  };
  std::vector<DetectedFront> kept;
  for (DetectedFront& f : fronts) {
    Wall* wall = wallUnder(f);
    if (!wall) {
      kept.push_back(std::move(f));
      continue;
    }
    std::vector<std::uint32_t> joined;
    std::set_union(wall->points.begin(), wall->points.end(), f.points.begin(), f.points.end(), std::back_inserter(joined));
    wall->points = std::move(joined);
  }
  fronts = std::move(kept);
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
      // A room's wall goes on where the scans saw too little of it for a piece (its foot
      // between objects on a counter); a partition ends where its pieces do.
      const bool along_it = w.bounding || (a >= w.from - w.band && a <= w.to + w.band);
      if (d <= w.band && d >= -params.behind_depth && along_it) at[i] = 1;
    }
    for (std::uint32_t i : w.points) at[i] = 1;
  }
  return at;
}

}  // namespace kitchenmap
