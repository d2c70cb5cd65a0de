#include "segmentation/flat_objects.h"

#include <algorithm>
#include <cmath>

#include "core/knn.h"
#include "core/statistics.h"
#include "segmentation/clusters.h"
#include "segmentation/plane_pieces.h"

namespace kitchenmap {
namespace {

Eigen::Vector3d position(const Cloud& cloud, std::uint32_t i) { return cloud[i].getVector3fMap().cast<double>(); }

// What one cluster of tops covers: the low points under its outline (nothing of the surface is
// seen there) and those within a cluster distance of a top and above half the noise height (its
// sides; lower down they cannot be told from the surface), and the heights of the surface in a
// ring round it.
struct FlatPart {
  std::vector<std::uint32_t> points;  // indices into the low points
  std::vector<Eigen::Vector3d> outline;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<double> top_heights, ring_heights;
};

FlatPart flatPartOf(const LowPoints& low, const std::vector<std::uint32_t>& cluster, const SupportSurface& surface,
                    const FlatBand& band, const ObjectParams& params, const std::vector<char>& claimed) {
  const double near = params.cluster_distance, ring = 3 * params.cluster_distance;
  FlatPart part;
  Cloud top;
  std::vector<Eigen::Vector3d> top_points;
  Eigen::AlignedBox3d reach;
  for (std::uint32_t k : cluster) {
    top.push_back(low.tops[k]);
    top_points.push_back(low.tops[k].getVector3fMap().cast<double>());
    part.top_heights.push_back(heightAbove(surface, top_points.back()));
    part.centre += top_points.back();
    reach.extend(top_points.back());
  }
  part.centre /= double(cluster.size());
  reach.min().array() -= ring;
  reach.max().array() += ring;
  part.outline = outlineOnPlane(top_points, surface.plane.head<3>(), surface.plane[3]);
  const KnnIndex top_index(top, 1);
  std::vector<std::uint32_t> nearest;
  std::vector<float> squared;
  for (std::uint32_t k = 0; k < low.cloud.size(); ++k) {
    const Eigen::Vector3d p = low.cloud[k].getVector3fMap().cast<double>();
    if (!reach.contains(p)) continue;
    top_index.nearest(low.cloud[k].getVector3fMap(), 1, nearest, squared);
    const double distance = std::sqrt(double(squared[0]));
    const bool side = distance <= near && low.height[k] > band.noise_height / 2;
    const bool covered = side || insideOutline(part.outline, surface.plane.head<3>(), p);
    if (covered && !claimed[k]) part.points.push_back(k);
    else if (!covered && distance <= ring) part.ring_heights.push_back(low.height[k]);
  }
  return part;
}

// Whether the part's top stands out of the surface round it by more than the noise there: a
// range camera's depth steps make terraces on a far table top, flat and facing up, one step
// (a few millimetres) above the rest, where the noise of the ring is as large as the step.
bool standsOut(const FlatPart& part, const FlatBand& band, const ObjectParams& params) {
  double level = 0, spread = 0;
  if (!part.ring_heights.empty()) {
    level = median(part.ring_heights);
    std::vector<double> deviation;
    for (double h : part.ring_heights) deviation.push_back(std::abs(h - level));
    spread = robustSigma(std::move(deviation));
  }
  const double step = median(part.top_heights) - level;
  return step > std::max(band.noise_height, params.surface_sigmas * spread);
}

// The object the part belongs to, or -1: the one whose outline holds its centre (the flat bottom
// of a plate or a bowl, a flat object's top seen past what stands on it), or the one whose side
// it reaches under (a foot), covering some but under half of its points; a part covering more
// holds what stands on it.
int ownerOf(const FlatPart& part, const Cloud& cloud, const SupportSurface& surface, const std::vector<ObjectCandidate>& objects) {
  const Eigen::Vector3d up = surface.plane.head<3>();
  for (std::size_t o = 0; o < objects.size(); ++o) {
    std::vector<Eigen::Vector3d> points;
    for (std::uint32_t i : objects[o].points) points.push_back(position(cloud, i));
    if (insideOutline(outlineOnPlane(points, up, surface.plane[3]), up, part.centre)) return int(o);
    std::size_t under = 0;
    for (const Eigen::Vector3d& p : points) under += insideOutline(part.outline, up, p);
    if (under > 0 && 2 * under < points.size()) return int(o);
  }
  return -1;
}

}  // namespace

bool FlatBand::hasRoom() const { return noise_height < object_height; }

LowPoints::LowPoints(const SupportSurface& surface, const FlatBand& band, const ObjectParams& params)
    : up_(surface.plane.head<3>()), band_(band), cos_top_(std::cos(params.flat_top_angle * M_PI / 180)),
      top_distance_(params.cluster_distance) {}

void LowPoints::offer(const Point& point, std::uint32_t index, double h) {
  if (h > band_.object_height || h < -band_.noise_height) return;
  cloud.push_back(point);
  origin.push_back(index);
  height.push_back(h);
  faces_up_.push_back(std::abs(up_.dot(point.getNormalVector3fMap().cast<double>())) > cos_top_);
}

void LowPoints::settle(const ObjectParams& params, int threads) {
  if (!band_.hasRoom() && params.flat_smoothing_radius > 0 && !cloud.empty()) {
    std::vector<double> mean(height.size());
    const KnnIndex index(cloud, threads);
    forEachNeighbourhood(index, 0, float(params.flat_smoothing_radius), threads, "flat objects",
                         [&](std::size_t k, const std::uint32_t* near, const float*, std::size_t count) {
                           double sum = 0;
                           for (std::size_t n = 0; n < count; ++n) sum += height[near[n]];
                           mean[k] = sum / double(count);
                         });
    height = std::move(mean);
    std::vector<double> distance;
    for (double h : height) distance.push_back(std::abs(h));
    band_.noise_height = std::max(params.smoothed_flat_min_height, params.surface_sigmas * robustSigma(std::move(distance)));
    top_distance_ = std::max(top_distance_, 2 * params.flat_smoothing_radius);
  }
  if (!band_.hasRoom()) return;
  for (std::size_t k = 0; k < cloud.size(); ++k)
    if (height[k] > band_.noise_height && faces_up_[k]) tops.push_back(cloud[k]);
}

void addFlatObjects(const Cloud& cloud, const SupportSurface& surface, std::size_t s, const LowPoints& low,
                    const ObjectParams& params, int threads, std::vector<ObjectCandidate>& objects) {
  const FlatBand& band = low.band();
  if (!band.hasRoom() || low.tops.size() < params.min_points) return;
  std::vector<char> claimed(low.cloud.size(), 0);
  // The largest first: a smaller piece whose centre lies inside an earlier part joins it.
  auto clusters = euclideanClusters(low.tops, low.topDistance(), threads);
  std::stable_sort(clusters.begin(), clusters.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  for (const auto& cluster : clusters) {
    if (cluster.size() < params.min_points) break;
    const FlatPart part = flatPartOf(low, cluster, surface, band, params, claimed);
    if (part.points.size() < params.min_points || !standsOut(part, band, params)) continue;
    std::vector<std::uint32_t> points;
    for (std::uint32_t k : part.points) points.push_back(low.origin[k]), claimed[k] = 1;
    const int owner = ownerOf(part, cloud, surface, objects);
    if (owner < 0) {
      objects.push_back(objectOf(cloud, std::move(points), s));
      continue;
    }
    points.insert(points.end(), objects[owner].points.begin(), objects[owner].points.end());
    objects[owner] = objectOf(cloud, std::move(points), s);
  }
}

}  // namespace kitchenmap
