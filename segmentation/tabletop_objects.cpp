#include "segmentation/tabletop_objects.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/knn.h"
#include "core/statistics.h"
#include "segmentation/clusters.h"
#include "segmentation/concave_split.h"
#include "segmentation/flat_objects.h"
#include "core/line_of_sight.h"
#include "segmentation/object_extent.h"
#include "segmentation/plane_pieces.h"

namespace kitchenmap {
namespace {

std::vector<std::uint32_t> originOf(const std::vector<std::uint32_t>& part, const std::vector<std::uint32_t>& origin) {
  std::vector<std::uint32_t> points;
  for (std::uint32_t k : part) points.push_back(origin[k]);
  return points;
}

// The height below which a point may be the surface's own noise: `surface_sigmas` times the
// robust spread of its points about its plane.
double noiseHeight(const Cloud& cloud, const SupportSurface& surface, const ObjectParams& params) {
  if (surface.points.empty()) return params.min_height;
  std::vector<double> distance;
  for (std::uint32_t i : surface.points) distance.push_back(std::abs(heightAbove(surface, cloud[i].getVector3fMap().cast<double>())));
  return params.surface_sigmas * robustSigma(std::move(distance));
}

// The points that may stand on a surface: above where objects begin, up to max_height, over its
// outline or up to edge_margin beyond it (a sensor looking across a table often misses its front
// strip, and so what stands there lies beyond the outline of the top it saw), or, where the
// sensors are known, up to unseen_edge_margin beyond it where the plane under the point lay out
// of every view. Beyond the outline it also keeps, flattened onto the surface, the points below
// it, with which whatever rises past the edge (a chair's back) continues downwards.
struct StandingSpace {
  Cloud above;
  std::vector<std::uint32_t> origin;
  std::vector<double> height;
  std::vector<char> beyond;  // per point of `above`: outside the outline
  Cloud under;               // below the surface beyond its outline, flattened onto it
  LowPoints low;             // under where objects begin, inside the outline (flat_objects.h)
};

StandingSpace standingSpace(const Cloud& cloud, const SupportSurface& surface, const FlatBand& band, const ObjectParams& params,
                            const std::vector<char>& taken, const LineOfSight* sight) {
  const Eigen::Vector3d up = surface.plane.head<3>();
  const double min_height = band.object_height;
  const double margin = sight ? std::max(params.edge_margin, params.unseen_edge_margin) : params.edge_margin;
  const auto standsBeyond = [&](const Eigen::Vector3d& on_plane, double outside) {
    return outside <= params.edge_margin || sight->sightOf(on_plane) == LineOfSight::Sight::OutOfView;
  };
  StandingSpace space{{}, {}, {}, {}, {}, LowPoints(surface, band, params)};
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    if (!taken.empty() && taken[i]) continue;
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    const double h = heightAbove(surface, p);
    if (h > params.max_height || h < -params.under_depth) continue;
    const double outside = distanceOutsideOutline(surface.polygon, up, p);
    if (outside > margin + params.cluster_distance) continue;
    if (outside == 0) space.low.offer(cloud[i], i, h);
    if (h < -min_height && outside > 0) {
      Point flat = cloud[i];
      flat.getVector3fMap() = (p - h * up).cast<float>();
      space.under.push_back(flat);
    }
    if (h <= min_height || outside > margin || !standsBeyond(p - h * up, outside)) continue;
    space.above.push_back(cloud[i]);
    space.origin.push_back(i);
    space.height.push_back(h);
    space.beyond.push_back(outside > 0);
  }
  return space;
}

// Whether a cluster reaching beyond the outline goes on below the surface there: more than
// half of its points beyond have a point below within a cluster distance.
bool continuesBelow(const StandingSpace& space, const KnnIndex* under, const std::vector<std::uint32_t>& cluster,
                    const SupportSurface& surface, const ObjectParams& params) {
  if (!under) return false;
  const Eigen::Vector3d up = surface.plane.head<3>();
  std::size_t beyond = 0, over_something = 0;
  std::vector<std::uint32_t> near;
  std::vector<float> squared;
  for (std::uint32_t k : cluster) {
    if (!space.beyond[k]) continue;
    ++beyond;
    const Eigen::Vector3d p = space.above[k].getVector3fMap().cast<double>();
    under->nearest((p - space.height[k] * up).cast<float>(), 1, near, squared);
    over_something += !near.empty() && squared[0] <= params.cluster_distance * params.cluster_distance;
  }
  return 2 * over_something > beyond;
}

// The area of the ring `width` wide round a convex outline: its perimeter times the width, plus
// a disc at its corners.
double ringArea(const std::vector<Eigen::Vector3d>& outline, double width) {
  double perimeter = 0;
  for (std::size_t i = 0; i < outline.size(); ++i) perimeter += (outline[(i + 1) % outline.size()] - outline[i]).norm();
  return perimeter * width + M_PI * width * width;
}

// Whether a cluster that does not reach down to the surface hides the surface under the
// outline of its part over it, which is seen round it: no view saw under it, so its foot was as
// unseen as the surface there (a box whose sides the views saw edge-on or from behind), and it
// stands there. Something floating above a surface leaves the surface under it seen by views
// from the side. Undecided, and so floating, where the ring round it holds too few points to tell.
bool hidesTheSurfaceUnderIt(const Cloud& cloud, const SupportSurface& surface, const StandingSpace& space,
                            const std::vector<std::uint32_t>& cluster, const ObjectParams& params) {
  const Eigen::Vector3d up = surface.plane.head<3>();
  std::vector<Eigen::Vector3d> points;
  for (std::uint32_t k : cluster)
    if (!space.beyond[k]) points.push_back(space.above[k].getVector3fMap().cast<double>());
  const std::vector<Eigen::Vector3d> outline = outlineOnPlane(points, up, surface.plane[3]);
  if (outline.size() < 3) return false;
  const double ring = params.hidden_surface_ring;
  Eigen::AlignedBox3d reach;
  for (const Eigen::Vector3d& p : outline) reach.extend(p);
  reach.min().array() -= ring + params.min_height;
  reach.max().array() += ring + params.min_height;
  std::size_t under = 0, round = 0;
  for (std::uint32_t i : surface.points) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    if (!reach.contains(p)) continue;
    const double outside = distanceOutsideOutline(outline, up, p);
    under += outside == 0;
    round += outside > 0 && outside <= ring;
  }
  const double expected_under = double(round) * outlineArea(outline, up) / ringArea(outline, ring);
  return expected_under >= double(params.min_points) && double(under) < params.hidden_surface_share * expected_under;
}

// Whether the space between a cluster and the surface lay outside the sensors' fields of view:
// of the points halfway down below its lowest points, most were out of view (core/line_of_sight.h).
// Where they were hidden behind something in front, it is not told: that may be the object's own
// front, as a bowl's front rim hides the foot of its back wall, seen on its own.
bool footOutOfView(const LineOfSight& sight, const StandingSpace& space, const std::vector<std::uint32_t>& cluster,
                   const SupportSurface& surface, double lowest, double min_height, const ObjectParams& params) {
  const Eigen::Vector3d up = surface.plane.head<3>();
  std::vector<std::uint32_t> bottom;
  for (std::uint32_t k : cluster)
    if (space.height[k] <= lowest + params.cluster_distance) bottom.push_back(k);
  const std::size_t stride = std::max<std::size_t>(1, bottom.size() / 16);
  const double halfway = (lowest + min_height) / 2;
  std::size_t tried = 0, out_of_view = 0;
  for (std::size_t j = 0; j < bottom.size(); j += stride, ++tried) {
    const std::uint32_t k = bottom[j];
    const Eigen::Vector3d below = space.above[k].getVector3fMap().cast<double>() - (space.height[k] - halfway) * up;
    out_of_view += sight.sightOf(below) == LineOfSight::Sight::OutOfView;
  }
  return 2 * out_of_view > tried;
}

// Whether the space above an object lay outside the sensors' fields of view: of the points
// `top_probe_height` above its highest points, most were out of view. Where a sensor saw beyond
// them the object ends where it was seen.
bool topOutOfView(const LineOfSight& sight, const Cloud& cloud, const ObjectCandidate& object, const SupportSurface& surface,
                  const ObjectParams& params) {
  const Eigen::Vector3d up = surface.plane.head<3>();
  const auto pointOf = [&](std::uint32_t i) { return Eigen::Vector3d(cloud[i].getVector3fMap().cast<double>()); };
  double highest = -1e300;
  for (std::uint32_t i : object.points) highest = std::max(highest, heightAbove(surface, pointOf(i)));
  std::vector<std::uint32_t> top;
  for (std::uint32_t i : object.points)
    if (heightAbove(surface, pointOf(i)) >= highest - params.cluster_distance) top.push_back(i);
  const std::size_t stride = std::max<std::size_t>(1, top.size() / 16);
  std::size_t tried = 0, out_of_view = 0;
  for (std::size_t j = 0; j < top.size(); j += stride, ++tried) {
    const Eigen::Vector3d p = pointOf(top[j]);
    const Eigen::Vector3d above = p + (highest + params.top_probe_height - heightAbove(surface, p)) * up;
    out_of_view += sight.sightOf(above) == LineOfSight::Sight::OutOfView;
  }
  return 2 * out_of_view > tried;
}

}  // namespace

ObjectCandidate objectOf(const Cloud& cloud, std::vector<std::uint32_t> points, std::size_t surface) {
  ObjectCandidate o;
  o.surface = surface;
  std::sort(points.begin(), points.end());
  for (std::uint32_t i : points) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    o.centroid += p;
    o.bbox.extend(p);
  }
  if (!points.empty()) o.centroid /= double(points.size());
  o.points = std::move(points);
  return o;
}

std::vector<ObjectCandidate> findObjectsOn(const Cloud& cloud, const std::vector<SupportSurface>& surfaces,
                                           const ObjectParams& params, int threads, const std::vector<char>& taken,
                                           const std::vector<std::uint64_t>& views, const std::vector<Viewpoint>& viewpoints) {
  std::vector<ObjectCandidate> objects;
  std::unique_ptr<LineOfSight> sight;  // built when first asked; null where the sensors are unknown
  const auto sensors = [&]() -> const LineOfSight* {
    if (viewpoints.empty() || views.size() != cloud.size()) return nullptr;
    if (!sight) sight = std::make_unique<LineOfSight>(cloud, views, viewpoints, params.cluster_distance);
    return sight.get();
  };
  const auto footIsOutOfView = [&](const StandingSpace& space, const std::vector<std::uint32_t>& cluster, std::size_t s,
                                    double lowest, double min_height) {
    return sensors() && footOutOfView(*sensors(), space, cluster, surfaces[s], lowest, min_height, params);
  };
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    // Where the surface ends and what stands on it begins: its noise, within [lowest_min_height,
    // min_height]. A fixed 3 cm loses every plate and the bottom of every object; a band as thin
    // as the noise allows keeps them.
    const double noise_height = noiseHeight(cloud, surfaces[s], params);
    const double min_height = std::clamp(noise_height, params.lowest_min_height, params.min_height);
    const FlatBand band{noise_height, min_height};
    StandingSpace space = standingSpace(cloud, surfaces[s], band, params, taken, sensors());
    space.low.settle(params, threads);
    const std::unique_ptr<KnnIndex> under = space.under.empty() ? nullptr : std::make_unique<KnnIndex>(space.under, threads);
    std::vector<ObjectCandidate> on_surface;
    for (const auto& cluster : euclideanClusters(space.above, params.cluster_distance, threads)) {
      if (cluster.size() < params.min_points) continue;
      double lowest = 1e300;
      for (std::uint32_t k : cluster) lowest = std::min(lowest, space.height[k]);
      const std::size_t beyond = std::count_if(cluster.begin(), cluster.end(), [&](std::uint32_t k) { return space.beyond[k]; });
      // Floating: not standing on the surface, unless its foot is as unseen as the surface
      // under it (beyond the outline, or hidden by the object itself), or the space below it lay
      // outside the sensors' fields of view.
      const bool mostly_beyond = 2 * beyond > cluster.size();
      if (lowest > (mostly_beyond ? params.edge_contact_distance : params.contact_distance) &&
          !hidesTheSurfaceUnderIt(cloud, surfaces[s], space, cluster, params) &&
          !footIsOutOfView(space, cluster, s, lowest, min_height))
        continue;
      if (beyond > 0 && continuesBelow(space, under.get(), cluster, surfaces[s], params)) continue;
      for (const auto& part : splitAtConcaveFolds(space.above, cluster, params.split))
        if (part.size() >= params.min_points) on_surface.push_back(objectOf(cloud, originOf(part, space.origin), s));
    }
    addFlatObjects(cloud, surfaces[s], s, space.low, params, threads, on_surface);
    for (ObjectCandidate& o : on_surface) {
      const ObjectExtent extent = objectExtent(cloud, o.points, surfaces[s].plane, params.extent);
      o.centroid = extent.centre;
      o.bbox = extent.bbox;
      o.top_out_of_view = sensors() && topOutOfView(*sensors(), cloud, o, surfaces[s], params);
    }
    objects.insert(objects.end(), on_surface.begin(), on_surface.end());
  }
  return objects;
}

}  // namespace kitchenmap
