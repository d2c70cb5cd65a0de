#include "segmentation/concave_outline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "core/polygon.h"

namespace kitchenmap {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Alpha_shape_vertex_base_2<Kernel>;
using Fb = CGAL::Alpha_shape_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using AlphaShape = CGAL::Alpha_shape_2<CGAL::Delaunay_triangulation_2<Kernel, Tds>>;
using Vertex = AlphaShape::Vertex_handle;
// A boundary vertex by its point: keyed by the handle, a pointer, the loops would be walked in
// the order of memory addresses, and where the walk begins changes the simplified outline from
// one run to the next.
using VertexKey = std::pair<double, double>;

VertexKey keyOf(const Vertex& v) { return {v->point().x(), v->point().y()}; }

// The boundary edges, each directed so that the shape's interior lies on its left.
std::map<VertexKey, VertexKey> directedBoundary(const AlphaShape& shape) {
  std::map<VertexKey, VertexKey> next;
  for (auto e = shape.alpha_shape_edges_begin(); e != shape.alpha_shape_edges_end(); ++e) {
    if (shape.classify(*e) != AlphaShape::REGULAR) continue;
    auto face = e->first;
    int i = e->second;
    if (shape.classify(face) != AlphaShape::INTERIOR) {
      const auto mirror = shape.mirror_edge(*e);
      face = mirror.first, i = mirror.second;
    }
    // In a counter-clockwise face the edge opposite vertex i runs ccw(i) -> cw(i) with the face on its left.
    next[keyOf(face->vertex(AlphaShape::ccw(i)))] = keyOf(face->vertex(AlphaShape::cw(i)));
  }
  return next;
}

// Loops of the boundary; the one of largest area, from its lowest point (in x, then y).
std::vector<Eigen::Vector2d> largestLoop(std::map<VertexKey, VertexKey> next) {
  std::vector<Eigen::Vector2d> best;
  double best_area = 0;
  while (!next.empty()) {
    std::vector<Eigen::Vector2d> loop;
    const VertexKey start = next.begin()->first;
    VertexKey v = start;
    while (next.count(v)) {
      loop.emplace_back(v.first, v.second);
      const VertexKey w = next[v];
      next.erase(v);
      v = w;
    }
    const double area = doubleSignedArea(loop);
    if (v == start && area > best_area) best_area = area, best = std::move(loop);
  }
  return best;
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

void simplifyChain(const std::vector<Eigen::Vector2d>& loop, std::size_t first, std::size_t last, double tolerance,
                   std::vector<bool>& keep) {
  double farthest = 0;
  std::size_t index = first;
  for (std::size_t k = first + 1; k < last; ++k) {
    const double d = distanceToSegment(loop[k % loop.size()], loop[first % loop.size()], loop[last % loop.size()]);
    if (d > farthest) farthest = d, index = k;
  }
  if (farthest <= tolerance) return;
  keep[index % loop.size()] = true;
  simplifyChain(loop, first, index, tolerance, keep);
  simplifyChain(loop, index, last, tolerance, keep);
}

// Douglas-Peucker on a closed loop, split at vertex 0 and the vertex farthest from it.
std::vector<Eigen::Vector2d> simplified(const std::vector<Eigen::Vector2d>& loop, double tolerance) {
  if (loop.size() <= 4) return loop;
  std::size_t opposite = 0;
  for (std::size_t k = 1; k < loop.size(); ++k)
    if ((loop[k] - loop[0]).squaredNorm() > (loop[opposite] - loop[0]).squaredNorm()) opposite = k;
  std::vector<bool> keep(loop.size(), false);
  keep[0] = keep[opposite] = true;
  simplifyChain(loop, 0, opposite, tolerance, keep);
  simplifyChain(loop, opposite, loop.size(), tolerance, keep);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t k = 0; k < loop.size(); ++k)
    if (keep[k]) out.push_back(loop[k]);
  return out.size() >= 3 ? out : loop;
}

// The points that can lie on the outline: an empty disc of the alpha radius touching a point
// holds a whole grid cell (of half that radius) within three cells of it, so a point whose cells
// all round to that distance are occupied is inside the shape and is left out.
std::vector<Kernel::Point_2> outerBand(const std::vector<Eigen::Vector2d>& points, double alpha_radius) {
  const double cell = alpha_radius / 2;
  constexpr int kReach = 3;
  const auto key = [&](const Eigen::Vector2d& p) {
    return std::pair<long, long>(long(std::floor(p.x() / cell)), long(std::floor(p.y() / cell)));
  };
  std::set<std::pair<long, long>> occupied;
  for (const auto& p : points) occupied.insert(key(p));
  const auto inside = [&](const std::pair<long, long>& c) {
    for (long dy = -kReach; dy <= kReach; ++dy)
      for (long dx = -kReach; dx <= kReach; ++dx)
        if (!occupied.count({c.first + dx, c.second + dy})) return false;
    return true;
  };
  std::map<std::pair<long, long>, bool> interior;
  std::vector<Kernel::Point_2> band;
  for (const auto& p : points) {
    const auto c = key(p);
    auto it = interior.find(c);
    if (it == interior.end()) it = interior.emplace(c, inside(c)).first;
    if (!it->second) band.emplace_back(p.x(), p.y());
  }
  return band;
}

}  // namespace

std::vector<Eigen::Vector2d> concaveOutline(const std::vector<Eigen::Vector2d>& points, double alpha_radius, double tolerance) {
  if (points.size() < 3) return {};
  const std::vector<Kernel::Point_2> pts = outerBand(points, alpha_radius);
  const AlphaShape shape(pts.begin(), pts.end(), alpha_radius * alpha_radius, AlphaShape::REGULARIZED);
  const std::vector<Eigen::Vector2d> loop = largestLoop(directedBoundary(shape));
  return loop.size() >= 3 ? simplified(loop, tolerance) : std::vector<Eigen::Vector2d>{};
}

}  // namespace kitchenmap
