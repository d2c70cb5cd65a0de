#include "segmentation/articulation.h"

#include <cmath>
#include <functional>

#include <Eigen/Geometry>

#include "core/knn.h"

namespace kitchenmap {
namespace {

// A front's own frame: origin at its bottom-left corner, x along its width, z up its height,
// n its outward normal.
struct FrontFrame {
  Eigen::Vector3d origin, x, z, n;
  double width = 0, height = 0;
  explicit FrontFrame(const DetectedFront& f)
      : origin(f.corners[0]), x((f.corners[1] - f.corners[0]).normalized()), z((f.corners[3] - f.corners[0]).normalized()),
        n(f.normal.normalized()), width(f.width()), height(f.height()) {}
};

using Placement = std::function<Eigen::Vector3d(double u, double v)>;

// The share of the rectangle's samples, placed in the world by `place`, that the indexed cloud
// has a point close to.
double coverOf(const FrontFrame& f, const Placement& place, const KnnIndex& index, const ArticulationParams& p) {
  const double max_sq = p.match_distance * p.match_distance;
  int covered = 0, total = 0;
  std::uint32_t nearest = 0;
  float sq = 0;
  for (double v = p.sample_step / 2; v < f.height; v += p.sample_step)
    for (double u = p.sample_step / 2; u < f.width; u += p.sample_step) {
      ++total;
      const Eigen::Vector3f q = place(u, v).cast<float>();
      covered += index.nearest(q, 1, &nearest, &sq) == 1 && sq <= max_sq;
    }
  return total ? double(covered) / total : 0;
}

Placement closedPose(const FrontFrame& f) {
  return [&f](double u, double v) { return Eigen::Vector3d(f.origin + u * f.x + v * f.z); };
}

Placement pulledOut(const FrontFrame& f, double d) {
  return [&f, d](double u, double v) { return Eigen::Vector3d(f.origin + u * f.x + v * f.z + d * f.n); };
}

// Swung by `angle` about its left (or right) edge, the free edge moving out along n.
Placement swung(const FrontFrame& f, bool hinge_left, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return [&f, hinge_left, c, s](double u, double v) {
    if (hinge_left) return Eigen::Vector3d(f.origin + u * (c * f.x + s * f.n) + v * f.z);
    const Eigen::Vector3d hinge = f.origin + f.width * f.x;
    return Eigen::Vector3d(hinge + (f.width - u) * (-c * f.x + s * f.n) + v * f.z);
  };
}

Articulation revolute(const FrontFrame& f, bool hinge_left, const ArticulationParams& p) {
  Articulation a;
  a.type = "revolute";
  // A positive angle about x cross n turns x towards n: the left hinge's axis; the right one's
  // is the opposite.
  a.axis = (hinge_left ? f.x.cross(f.n) : f.n.cross(f.x)).normalized();
  a.origin = f.origin + (hinge_left ? 0.0 : f.width) * f.x + f.height / 2 * f.z;
  a.limits = {0, p.door_limit_rad};
  return a;
}

Articulation prismatic(const FrontFrame& f, const ArticulationParams& p) {
  Articulation a;
  a.type = "prismatic";
  a.axis = f.n;
  a.origin = f.origin + f.width / 2 * f.x + f.height / 2 * f.z;
  a.limits = {0, p.drawer_limit};
  return a;
}

// The opened pose the open-state points cover best, when it is covered well enough.
std::optional<Articulation> bestOpening(const FrontFrame& f, const KnnIndex& open, const ArticulationParams& p) {
  std::optional<Articulation> best;
  double best_cover = p.min_cover;
  for (double d = 2 * p.match_distance; d <= p.max_pull; d += p.pull_step) {
    const double cover = coverOf(f, pulledOut(f, d), open, p);
    if (cover <= best_cover) continue;
    best_cover = cover;
    best = prismatic(f, p);
    best->opening = d;
  }
  for (const bool hinge_left : {true, false})
    for (double deg = 10; deg <= p.max_angle_deg; deg += p.angle_step_deg) {
      const double angle = deg * M_PI / 180;
      const double cover = coverOf(f, swung(f, hinge_left, angle), open, p);
      if (cover <= best_cover) continue;
      best_cover = cover;
      best = revolute(f, hinge_left, p);
      best->opening = angle;
    }
  if (best) {
    best->observed = true;
    best->cover = best_cover;
    best->limits[1] = std::max(best->limits[1], best->opening);  // it opened at least this far
  }
  return best;
}

}  // namespace

Articulation impliedArticulation(const DetectedFront& front, const ArticulationParams& params) {
  const FrontFrame f(front);
  if (front.cls == "drawer") return prismatic(f, params);
  // The hinge is on the side away from the handle.
  bool hinge_left = true;
  if (front.handle) hinge_left = f.x.dot(front.handle->position - f.origin) > f.width / 2;
  return revolute(f, hinge_left, params);
}

std::vector<std::optional<Articulation>> observeArticulations(const std::vector<DetectedFront>& fronts, const Cloud& closed,
                                                              const Cloud& open, const ArticulationParams& params) {
  std::vector<std::optional<Articulation>> out(fronts.size());
  if (open.empty() || closed.empty()) return out;
  const KnnIndex closed_index(closed), open_index(open);
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    const FrontFrame f(fronts[k]);
    const double was = coverOf(f, closedPose(f), closed_index, params);
    const double now = coverOf(f, closedPose(f), open_index, params);
    if (now > params.moved_share * was) continue;  // still there: it did not move
    out[k] = bestOpening(f, open_index, params);
  }
  return out;
}

}  // namespace kitchenmap
