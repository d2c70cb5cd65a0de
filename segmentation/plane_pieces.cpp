#include "segmentation/plane_pieces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/polygon.h"
#include "core/random.h"
#include "core/weighted_ransac.h"
#include "segmentation/concave_outline.h"

namespace kitchenmap {
namespace {

constexpr std::size_t kMinPlanePoints = 50;

struct PlaneBasis {
  Eigen::Vector3d u, v;
  explicit PlaneBasis(const Eigen::Vector3d& up) : u(up.unitOrthogonal()), v(up.cross(up.unitOrthogonal())) {}
  Eigen::Vector2d project(const Eigen::Vector3d& p) const { return {u.dot(p), v.dot(p)}; }
};

Eigen::Vector3d position(const Cloud& cloud, std::uint32_t i) { return cloud[i].getVector3fMap().cast<double>(); }

// The height (along up) around which most remaining candidates lie, and how many lie there.
std::pair<double, std::size_t> densestHeight(const std::vector<double>& heights, const std::vector<std::uint32_t>& remaining,
                                             double bin) {
  std::map<long, std::size_t> counts;
  for (std::uint32_t i : remaining) ++counts[long(std::floor(heights[i] / bin))];
  long best_bin = 0;
  std::size_t best = 0;
  for (const auto& [b, n] : counts) {
    const auto at = [&](long k) { const auto it = counts.find(k); return it == counts.end() ? std::size_t(0) : it->second; };
    const std::size_t around = n + at(b - 1) + at(b + 1);
    if (around > best) best = around, best_bin = b;
  }
  return {(double(best_bin) + 0.5) * bin, best};
}

// Pieces of a plane's points that touch on a grid of `cell` (8-connected occupied cells).
std::vector<std::vector<std::uint32_t>> connectedPieces(const Cloud& cloud, const std::vector<std::uint32_t>& points,
                                                       const PlaneBasis& basis, double cell, std::vector<std::size_t>& cells) {
  std::map<std::pair<long, long>, std::vector<std::uint32_t>> grid;
  for (std::uint32_t i : points) {
    const Eigen::Vector2d q = basis.project(position(cloud, i)) / cell;
    grid[{long(std::floor(q.x())), long(std::floor(q.y()))}].push_back(i);
  }
  std::map<std::pair<long, long>, bool> seen;
  std::vector<std::vector<std::uint32_t>> pieces;
  cells.clear();
  for (const auto& [key, members] : grid) {
    if (seen[key]) continue;
    std::vector<std::pair<long, long>> stack = {key};
    seen[key] = true;
    std::vector<std::uint32_t> piece;
    std::size_t count = 0;
    while (!stack.empty()) {
      const auto c = stack.back();
      stack.pop_back();
      const auto& here = grid.at(c);
      piece.insert(piece.end(), here.begin(), here.end());
      ++count;
      for (long dx = -1; dx <= 1; ++dx)
        for (long dy = -1; dy <= 1; ++dy) {
          const std::pair<long, long> n{c.first + dx, c.second + dy};
          if (grid.count(n) && !seen[n]) seen[n] = true, stack.push_back(n);
        }
    }
    std::sort(piece.begin(), piece.end());
    pieces.push_back(std::move(piece));
    cells.push_back(count);
  }
  return pieces;
}

// The connected part of `points` with the most of them.
std::vector<std::uint32_t> largestConnectedPart(const Cloud& cloud, const std::vector<std::uint32_t>& points,
                                                const PlaneBasis& basis, double cell) {
  std::vector<std::size_t> cells;
  std::vector<std::vector<std::uint32_t>> parts = connectedPieces(cloud, points, basis, cell, cells);
  if (parts.empty()) return {};
  return *std::max_element(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
}

struct PlaneFit {
  bool ok = false;
  Eigen::Vector4d plane;
  double band = 0;
};

PlaneFit fitPlaneAlong(const Cloud& cloud, const std::vector<std::uint32_t>& window, const PlanePieceParams& p,
                       std::uint64_t round) {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (std::uint32_t i : window) {
    points.push_back(position(cloud, i));
    const float c = cloud[i].curvature;
    weights.push_back(std::isfinite(c) ? std::clamp(1.0 - 3.0 * c, 0.05, 1.0) : 0.05);  // planar points weigh most
  }
  WeightedRansacParams w;
  w.inlier_distance = p.inlier_distance;
  w.max_iterations = 200;
  w.band_sigmas = p.band_sigmas;
  w.band_min = 1.0;  // never narrower than the band asked for
  w.band_max = p.max_band / p.inlier_distance;
  Random random(p.seed, round);
  const WeightedPlaneFit fit = fitPlaneWeightedRansac(points.data(), weights.data(), points.size(), w, random);
  PlaneFit out;
  if (!fit.ok) return out;
  Eigen::Vector3d n = fit.normal.dot(p.direction) < 0 ? -fit.normal : fit.normal;
  if (n.dot(p.direction) < std::cos(p.max_tilt_deg * M_PI / 180)) return out;
  out.ok = true;
  out.plane << n, -n.dot(fit.centroid);
  out.band = fit.band;
  return out;
}

// Every point of the cloud within `band` of the piece's plane and inside its outline, whatever
// its normal (noisy or edge points of the piece included).
std::vector<std::uint32_t> pointsOnPiece(const Cloud& cloud, const PlanePiece& s, double band) {
  std::vector<std::uint32_t> on;
  const Eigen::Vector3d n = s.plane.head<3>();
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d q = position(cloud, i);
    if (std::abs(n.dot(q) + s.plane[3]) <= band && insideOutline(s.outline, n, q)) on.push_back(i);
  }
  return on;
}

}  // namespace

std::vector<PlanePiece> findPlanePieces(const Cloud& cloud, const PlanePieceParams& p) {
  const Eigen::Vector3d up = p.direction.normalized();
  std::vector<double> heights(cloud.size(), 0);
  std::vector<std::uint32_t> remaining;
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    heights[i] = up.dot(position(cloud, i));
    const Eigen::Vector3d n = cloud[i].getNormalVector3fMap().cast<double>();
    if (n.allFinite() && std::abs(n.dot(up)) >= std::cos(p.max_tilt_deg * M_PI / 180)) remaining.push_back(i);
  }
  const PlaneBasis basis(up);
  std::vector<PlanePiece> pieces_found;
  for (int round = 0; round < p.max_planes && remaining.size() >= kMinPlanePoints; ++round) {
    const auto [peak, count] = densestHeight(heights, remaining, p.inlier_distance);
    if (count < kMinPlanePoints) break;
    std::vector<std::uint32_t> window;
    for (std::uint32_t i : remaining)
      if (std::abs(heights[i] - peak) <= std::max(2 * p.inlier_distance, p.max_band)) window.push_back(i);
    if (p.fit_largest_part) window = largestConnectedPart(cloud, window, basis, p.cell);
    const PlaneFit fit = fitPlaneAlong(cloud, window, p, std::uint64_t(round));
    std::vector<std::uint32_t> on_plane, rest;
    for (std::uint32_t i : remaining) {
      const bool in = fit.ok ? std::abs(fit.plane.head<3>().dot(position(cloud, i)) + fit.plane[3]) <= fit.band
                             : std::abs(heights[i] - peak) <= 2 * p.inlier_distance;
      (in ? on_plane : rest).push_back(i);
    }
    remaining.swap(rest);
    if (!fit.ok) continue;
    std::vector<std::size_t> cells;
    const auto pieces = connectedPieces(cloud, on_plane, basis, p.cell, cells);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const double area = double(cells[k]) * p.cell * p.cell;
      if (area < p.min_area) continue;
      PlanePiece s;
      s.plane = fit.plane;
      s.area = area;
      s.band = fit.band;
      std::vector<Eigen::Vector3d> members;
      for (std::uint32_t i : pieces[k]) members.push_back(position(cloud, i));
      s.outline = outlineOnPlane(members, fit.plane.head<3>(), fit.plane[3]);
      if (p.concave_boundary) s.boundary = concaveOutlineOnPlane(members, fit.plane.head<3>(), fit.plane[3], 2 * p.cell, p.cell / 2);
      s.points = pointsOnPiece(cloud, s, fit.band);
      pieces_found.push_back(std::move(s));
    }
  }
  std::stable_sort(pieces_found.begin(), pieces_found.end(), [](const auto& a, const auto& b) { return a.area > b.area; });
  return pieces_found;
}

namespace {

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain: counter-clockwise in (u, v), which is counter-clockwise from above.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> q) {
  if (q.size() < 3) return q;
  std::sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> hull(2 * q.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  for (std::size_t i = q.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

// The points in the plane's (u, v), outlined there by `outline2d`, and the outline put back on
// the plane n.p + offset = 0.
template <typename Outline2d>
std::vector<Eigen::Vector3d> outlineInPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up, double offset,
                                            Outline2d outline2d) {
  const PlaneBasis basis(up);
  std::vector<Eigen::Vector2d> q;
  q.reserve(points.size());
  for (const auto& p : points) q.push_back(basis.project(p));
  std::vector<Eigen::Vector3d> outline;
  for (const auto& h : outline2d(std::move(q))) outline.push_back(basis.u * h.x() + basis.v * h.y() - up * offset);
  return outline;
}

}  // namespace

std::vector<Eigen::Vector3d> outlineOnPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up,
                                            double offset) {
  return outlineInPlane(points, up, offset, convexHull);
}

std::vector<Eigen::Vector3d> concaveOutlineOnPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up,
                                                   double offset, double alpha_radius, double tolerance) {
  return outlineInPlane(points, up, offset, [&](const std::vector<Eigen::Vector2d>& q) { return concaveOutline(q, alpha_radius, tolerance); });
}

double outlineArea(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& up) {
  const PlaneBasis basis(up);
  std::vector<Eigen::Vector2d> q;
  for (const Eigen::Vector3d& v : outline) q.push_back(basis.project(v));
  return std::abs(doubleSignedArea(q)) / 2;
}

bool insideOutline(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& up, const Eigen::Vector3d& p) {
  if (outline.size() < 3) return false;
  const PlaneBasis basis(up);
  const Eigen::Vector2d q = basis.project(p);
  for (std::size_t i = 0; i < outline.size(); ++i)
    if (cross2(basis.project(outline[i]), basis.project(outline[(i + 1) % outline.size()]), q) < 0) return false;
  return true;
}

double distanceOutsideOutline(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& up, const Eigen::Vector3d& p) {
  if (outline.empty()) return std::numeric_limits<double>::infinity();
  if (insideOutline(outline, up, p)) return 0;
  const PlaneBasis basis(up);
  const Eigen::Vector2d q = basis.project(p);
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d a = basis.project(outline[i]), b = basis.project(outline[(i + 1) % outline.size()]);
    const double t = (b - a).squaredNorm() > 0 ? std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, (a + t * (b - a) - q).norm());
  }
  return nearest;
}

}  // namespace kitchenmap
