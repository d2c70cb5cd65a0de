#include "segmentation/line_segments.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "core/random.h"
#include "core/weighted_ransac.h"

namespace kitchenmap {
namespace {

// Clusters of points joined by chains of neighbours closer than `distance` (grid + union-find).
std::vector<std::vector<std::uint32_t>> clusterPoints(const std::vector<Eigen::Vector2d>& points, double distance) {
  std::vector<std::uint32_t> parent(points.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::map<std::pair<long, long>, std::vector<std::uint32_t>> grid;
  const auto key = [&](const Eigen::Vector2d& p) {
    return std::pair<long, long>(long(std::floor(p.x() / distance)), long(std::floor(p.y() / distance)));
  };
  for (std::uint32_t i = 0; i < points.size(); ++i) grid[key(points[i])].push_back(i);
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const auto [cx, cy] = key(points[i]);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find({cx + dx, cy + dy});
        if (it == grid.end()) continue;
        for (std::uint32_t j : it->second)
          if (j > i && (points[i] - points[j]).norm() < distance) parent[find(j)] = find(i);
      }
  }
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_root;
  for (std::uint32_t i = 0; i < points.size(); ++i) by_root[find(i)].push_back(i);
  std::vector<std::vector<std::uint32_t>> clusters;
  for (auto& [root, members] : by_root) clusters.push_back(std::move(members));
  return clusters;
}

// The runs of a line's inliers (positions along it, ascending) that hold together.
std::vector<std::pair<std::size_t, std::size_t>> runsOf(const std::vector<double>& along, double max_gap) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::size_t begin = 0;
  for (std::size_t k = 1; k <= along.size(); ++k)
    if (k == along.size() || along[k] - along[k - 1] > max_gap) {
      runs.push_back({begin, k});
      begin = k;
    }
  return runs;
}

// Segments of one cluster: lines by WRANSAC, each line's inliers taken out before the next.
void segmentsOfCluster(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& weights,
                       std::vector<std::uint32_t> members, const LineParams& p, Random& random,
                       std::vector<Segment2>& out) {
  WeightedRansacParams w;
  w.inlier_distance = p.distance;
  w.max_iterations = 100;
  for (int line = 0; line < p.max_lines_per_cluster && members.size() >= std::size_t(p.min_points); ++line) {
    std::vector<Eigen::Vector3d> xyz;
    std::vector<double> wt;
    for (std::uint32_t i : members) xyz.emplace_back(points[i].x(), points[i].y(), 0.0), wt.push_back(weights[i]);
    const WeightedLineFit fit = fitLineWeightedRansac(xyz.data(), wt.data(), xyz.size(), w, random);
    if (!fit.ok || fit.inliers.size() < std::size_t(p.min_points)) return;
    const Eigen::Vector2d origin = fit.point.head<2>(), direction = fit.direction.head<2>().normalized();
    std::vector<std::pair<double, std::uint32_t>> along;
    for (std::uint32_t k : fit.inliers) along.push_back({direction.dot(points[members[k]] - origin), members[k]});
    std::sort(along.begin(), along.end());
    std::vector<double> t;
    for (const auto& a : along) t.push_back(a.first);
    for (const auto& [begin, end] : runsOf(t, p.max_gap)) {
      if (end - begin < std::size_t(p.min_points) || t[end - 1] - t[begin] < p.min_length) continue;
      Segment2 s;
      s.a = origin + t[begin] * direction;
      s.b = origin + t[end - 1] * direction;
      for (std::size_t k = begin; k < end; ++k) s.weight += weights[along[k].second];
      out.push_back(s);
    }
    std::vector<bool> taken(members.size(), false);
    for (std::uint32_t k : fit.inliers) taken[k] = true;
    std::vector<std::uint32_t> rest;
    for (std::size_t k = 0; k < members.size(); ++k)
      if (!taken[k]) rest.push_back(members[k]);
    members.swap(rest);
  }
}

// A direction as an angle in [0, pi): lines have no orientation.
double angleOf(const Eigen::Vector2d& d) {
  double a = std::atan2(d.y(), d.x());
  if (a < 0) a += M_PI;
  return a >= M_PI ? a - M_PI : a;
}

double angleBetween(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, M_PI - d);
}

// The segments of one family joined into lines: sorted by offset, a segment within
// merge_distance of the current line joins it (offset re-weighted, support extended).
std::vector<Line2> joinCollinear(const std::vector<Segment2>& segments, const Eigen::Vector2d& direction, double merge_distance) {
  const Eigen::Vector2d normal(-direction.y(), direction.x());
  std::vector<std::pair<double, const Segment2*>> by_offset;
  for (const Segment2& s : segments) by_offset.push_back({normal.dot((s.a + s.b) / 2), &s});
  std::sort(by_offset.begin(), by_offset.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<Line2> lines;
  for (const auto& [offset, s] : by_offset) {
    if (lines.empty() || offset - lines.back().offset > merge_distance) lines.push_back(Line2{offset, {}, 0});
    Line2& line = lines.back();
    line.offset = (line.offset * line.weight + offset * s->weight) / (line.weight + s->weight);
    line.weight += s->weight;
    const double u = direction.dot(s->a), v = direction.dot(s->b);
    line.support.push_back({std::min(u, v), std::max(u, v)});
  }
  for (Line2& line : lines) {
    std::sort(line.support.begin(), line.support.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& iv : line.support)
      if (!merged.empty() && iv.first <= merged.back().second) merged.back().second = std::max(merged.back().second, iv.second);
      else merged.push_back(iv);
    line.support.swap(merged);
  }
  return lines;
}

}  // namespace

double Line2::coverage(double from, double to) const {
  if (!(to > from)) return 0;
  double covered = 0;
  for (const auto& [a, b] : support) covered += std::max(0.0, std::min(b, to) - std::max(a, from));
  return covered / (to - from);
}

std::vector<Segment2> fitSegments(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& weights,
                                  const LineParams& params) {
  std::vector<Segment2> segments;
  Random random(params.seed, 0);
  for (const auto& cluster : clusterPoints(points, params.cluster_distance))
    segmentsOfCluster(points, weights, cluster, params, random, segments);
  return segments;
}

std::vector<LineFamily> groupIntoLines(const std::vector<Segment2>& segments, const LineParams& params) {
  const double tolerance = params.direction_tolerance_deg * M_PI / 180;
  std::vector<std::size_t> order(segments.size());
  std::iota(order.begin(), order.end(), 0);
  const auto length = [&](std::size_t i) { return (segments[i].b - segments[i].a).norm(); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return length(i) > length(j); });
  std::vector<bool> used(segments.size(), false);
  std::vector<LineFamily> families;
  for (std::size_t seed : order) {
    if (used[seed]) continue;
    // The family around the longest free segment: its members' length-weighted mean direction
    // (each direction flipped into the seed's half-plane first).
    const Eigen::Vector2d seed_direction = (segments[seed].b - segments[seed].a).normalized();
    const double seed_angle = angleOf(seed_direction);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    std::vector<Segment2> members;
    for (std::size_t i : order) {
      if (used[i]) continue;
      Eigen::Vector2d d = segments[i].b - segments[i].a;
      if (angleBetween(angleOf(d), seed_angle) > tolerance) continue;
      if (d.dot(seed_direction) < 0) d = -d;
      sum += d;
      used[i] = true;
      members.push_back(segments[i]);
    }
    LineFamily family;
    family.direction = sum.normalized();
    family.lines = joinCollinear(members, family.direction, params.merge_distance);
    families.push_back(std::move(family));
  }
  return families;
}

}  // namespace kitchenmap
