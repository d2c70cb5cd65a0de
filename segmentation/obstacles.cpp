#include "segmentation/obstacles.h"

#include <algorithm>
#include <limits>

#include <Eigen/Eigenvalues>

#include "segmentation/clusters.h"

namespace kitchenmap {
namespace {

Eigen::Vector3d position(const Point& p) { return p.getVector3fMap().cast<double>(); }

// How far `p` lies outside a convex outline, both projected along `up` (0 inside).
double distanceOutside(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& up, const Eigen::Vector3d& p) {
  if (outline.size() < 3) return std::numeric_limits<double>::infinity();
  if (insideOutline(outline, up, p)) return 0;
  const auto flat = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - up * up.dot(v); };
  const Eigen::Vector3d q = flat(p);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Eigen::Vector3d a = flat(outline[k]), b = flat(outline[(k + 1) % outline.size()]);
    const double t = std::clamp((q - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - q).norm());
  }
  return best;
}

// The bodies that the detected surfaces belong to, where the sensor also sees points of them
// that lie on none of those surfaces: a cabinet behind its front (and its plinth), a shelf
// unit's frame, a table top's edge.
class FurnitureBodies {
 public:
  FurnitureBodies(const KnownFurniture& known, const Eigen::Vector4d& ground, const ObstacleParams& params)
      : known_(known), up_(ground.head<3>()), ground_(ground), p_(params) {
    for (const SupportSurface& s : known.shelves) shelf_tops_.push_back(stackTop(s));
  }

  bool contain(const Eigen::Vector3d& p) const {
    for (const DetectedFront& f : known_.fronts)
      if (behindFront(f, p)) return true;
    for (std::size_t k = 0; k < known_.shelves.size(); ++k)
      if (heightOf(p) <= shelf_tops_[k] + p_.shelf_headroom && distanceOutside(known_.shelves[k].polygon, up_, p) <= p_.margin)
        return true;
    for (const SupportSurface& t : known_.tables) {
      const double above = t.plane.head<3>().dot(p) + t.plane[3];
      if (above >= -p_.table_edge && above <= p_.margin && distanceOutside(t.polygon, up_, p) <= p_.margin) return true;
    }
    return false;
  }

 private:
  double heightOf(const Eigen::Vector3d& p) const { return up_.dot(p) + ground_[3]; }

  // The highest board of the stack the shelf belongs to (the boards whose centres lie over it).
  double stackTop(const SupportSurface& shelf) const {
    double top = shelf.height;
    for (const SupportSurface& other : known_.shelves) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& v : other.polygon) centre += v / double(other.polygon.size());
      if (distanceOutside(shelf.polygon, up_, centre) <= p_.margin) top = std::max(top, other.height);
    }
    return top;
  }

  // In the front's cabinet: its rectangle swept back to its depth, grown by the margin, and down
  // to the ground when the front's bottom is low (the plinth).
  bool behindFront(const DetectedFront& f, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d x = (f.corners[1] - f.corners[0]).normalized(), z = (f.corners[3] - f.corners[0]).normalized();
    const Eigen::Vector3d d = p - f.corners[0];
    const double bottom = heightOf(f.corners[0]);
    const double lowest = bottom <= p_.low_front ? -bottom - p_.margin : -p_.margin;
    const double u = x.dot(d), v = z.dot(d), w = -f.normal.dot(d);
    return u >= -p_.margin && u <= f.width() + p_.margin && v >= lowest && v <= f.height() + p_.margin && w >= -p_.margin &&
           w <= f.depth.value_or(p_.default_depth) + p_.margin;
  }

  const KnownFurniture& known_;
  Eigen::Vector3d up_;
  Eigen::Vector4d ground_;
  const ObstacleParams& p_;
  std::vector<double> shelf_tops_;
};

std::vector<char> pointsOfFurniture(const KnownFurniture& known) {
  std::vector<char> taken = known.at_walls;
  const auto mark = [&](const std::vector<std::uint32_t>& points) {
    for (std::uint32_t i : points) taken[i] = 1;
  };
  for (const SupportSurface& s : known.tables) mark(s.points);
  for (const SupportSurface& s : known.shelves) mark(s.points);
  for (const DetectedFront& f : known.fronts) mark(f.points);
  for (const ObjectCandidate& o : known.objects) mark(o.points);
  return taken;
}

// The oriented box: x along the footprint's principal axis, z up, from the ground (what the
// obstacle stands on, seen or not) to its top.
void fitBox(Obstacle& o, const Cloud& cloud, const Eigen::Vector4d& ground) {
  const Eigen::Vector3d up = ground.head<3>();
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::uint32_t i : o.points) mean += Eigen::Vector2d(e1.dot(position(cloud[i])), e2.dot(position(cloud[i])));
  mean /= double(o.points.size());
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (std::uint32_t i : o.points) {
    const Eigen::Vector2d q = Eigen::Vector2d(e1.dot(position(cloud[i])), e2.dot(position(cloud[i]))) - mean;
    covariance += q * q.transpose();
  }
  const Eigen::Vector2d major = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance).eigenvectors().col(1);
  Eigen::Matrix3d axes;
  axes.col(0) = (major.x() * e1 + major.y() * e2).normalized();
  axes.col(2) = up;
  axes.col(1) = up.cross(axes.col(0));
  Eigen::AlignedBox3d local;
  for (std::uint32_t i : o.points) {
    const Eigen::Vector3d p = position(cloud[i]);
    local.extend(axes.transpose() * p);
    o.bbox.extend(p);
    o.bbox.extend(p - up * (up.dot(p) + ground[3]));  // its foot on the ground
  }
  local.min().z() = -ground[3];  // the ground's height along up
  o.pose.linear() = axes;
  o.pose.translation() = axes * local.center();
  o.dimensions = {local.sizes().x(), local.sizes().z(), local.sizes().y()};
}

}  // namespace

std::vector<Obstacle> findObstacles(const Cloud& cloud, const Eigen::Vector4d& ground, const KnownFurniture& known,
                                    const ObstacleParams& params, int threads) {
  const Eigen::Vector3d up = ground.head<3>();
  const std::vector<char> taken = pointsOfFurniture(known);
  const FurnitureBodies bodies(known, ground, params);
  Cloud free;
  std::vector<std::uint32_t> origin;
  std::vector<double> height;
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = position(cloud[i]);
    const double h = up.dot(p) + ground[3];
    if (taken[i] || h < params.min_height || bodies.contain(p)) continue;
    free.push_back(cloud[i]);
    origin.push_back(i);
    height.push_back(h);
  }
  std::vector<Obstacle> obstacles;
  for (const auto& cluster : euclideanClusters(free, params.cluster_distance, threads)) {
    if (cluster.size() < params.min_points) continue;
    const auto [low, high] = std::minmax_element(cluster.begin(), cluster.end(),
                                                 [&](std::uint32_t a, std::uint32_t b) { return height[a] < height[b]; });
    if (height[*low] > params.max_ground_gap || height[*high] < params.min_top) continue;
    Obstacle o;
    for (std::uint32_t k : cluster) o.points.push_back(origin[k]);
    std::sort(o.points.begin(), o.points.end());
    fitBox(o, cloud, ground);
    obstacles.push_back(std::move(o));
  }
  return obstacles;
}

}  // namespace kitchenmap
