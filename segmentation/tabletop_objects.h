#pragma once
// Objects standing on a support surface: the points above its outline (or a little beyond, where
// nothing goes on below it), from where its noise ends up to a height limit, clustered by
// Euclidean distance, each cluster kept when it touches the surface and cut where touching
// objects meet (concave_split.h); and flat objects lower than where the others begin
// (flat_objects.h).
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "segmentation/concave_split.h"
#include "core/line_of_sight.h"
#include "segmentation/object_extent.h"
#include "segmentation/support_surfaces.h"

namespace kitchenmap {

struct ObjectParams {
  // Where objects begin above the surface: `surface_sigmas` robust sigmas of the surface's own
  // points about its plane, within [lowest_min_height, min_height] metres. Below 1.5 cm the feet
  // of objects standing together join.
  double min_height = 0.03;
  double lowest_min_height = 0.015;
  double surface_sigmas = 4;
  double max_height = 0.50;        // metres above the surface: higher points are not on it
  double cluster_distance = 0.015; // metres: points closer than this belong to one object
  std::size_t min_points = 30;
  double contact_distance = 0.04;  // metres: an object's lowest point is at most this high ...
  // ... unless the surface under its outline is seen at under this share of its density in a
  // ring this wide round it: no view saw under it, nor so its foot (0: off).
  double hidden_surface_share = 0.1;
  double hidden_surface_ring = 0.03;  // metres
  // Metres beyond the surface's outline that objects may stand (a sensor looking across a table
  // misses its front strip), unless they go on below the surface there, down to under_depth.
  // An object mostly beyond it may begin up to edge_contact_distance high: its foot is as unseen
  // as the strip.
  double edge_margin = 0.10;
  double under_depth = 0.30;
  double edge_contact_distance = 0.10;
  // Where the sensors are known, objects may stand this far beyond the outline (metres) where
  // the surface's plane under them lay out of every view: a camera close in front of a table and
  // pitched down misses a strip of it 30 cm deep. Beyond a counter's back edge the plane runs
  // into the wall, which the sensors saw in front of it: that is not out of view.
  double unseen_edge_margin = 0.35;
  double flat_top_angle = 25;      // degrees off up: the top of a flat object (flat_objects.h)
  // Metres: where the surface's noise swamps flat objects, heights are averaged over this radius
  // (0: off), and a flat object must stand at least smoothed_flat_min_height out: averaging
  // leaves the surface's own unevenness (scans fused a few millimetres apart), not only noise.
  double flat_smoothing_radius = 0.02;
  double smoothed_flat_min_height = 0.01;
  // Metres above an object's highest points where the sensors' sight is asked whether its top
  // was in view (ObjectCandidate::top_out_of_view): a few of line_of_sight.h's 0.5 degree bins at
  // a few metres, so that the bins next to the field of view's edge do not answer.
  double top_probe_height = 0.05;
  ConcaveSplitParams split;        // touching objects: a cluster is cut where its surface folds inward
  ExtentParams extent;             // each object's centre and box from the part seen
};

struct ObjectCandidate {
  std::vector<std::uint32_t> points;  // indices into the cloud, ascending
  // The whole object's, as far as the part seen tells (object_extent.h): not the mean of the
  // points seen, which lies towards the sensor.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d bbox;
  std::size_t surface = 0;            // index into the surfaces searched
  // No sensor saw the space just above its highest points (core/line_of_sight.h): the object may
  // be taller than seen, as a bottle on a counter whose top lay above a camera's field of view.
  // A sensor that saw nothing in a direction tells nothing of it, so where nothing stood behind
  // the object within the sensors' range its top counts as out of view as well.
  bool top_out_of_view = false;
};

// The object of these cloud points on surface number `surface`, its centroid and bbox theirs.
ObjectCandidate objectOf(const Cloud& cloud, std::vector<std::uint32_t> points, std::size_t surface);

// `taken` (empty, or one flag per point): points that are known to be something else (a wall
// behind a counter), which no object holds. `views` (one scan bitmask per point, CloudData) and
// `viewpoints`, where known: a cluster that does not reach down to the surface then also stands
// on it when the space below it lay outside the sensors' fields of view (core/line_of_sight.h),
// and each object tells whether its top was in view.
std::vector<ObjectCandidate> findObjectsOn(const Cloud& cloud, const std::vector<SupportSurface>& surfaces,
                                           const ObjectParams& params, int threads = 0, const std::vector<char>& taken = {},
                                           const std::vector<std::uint64_t>& views = {},
                                           const std::vector<Viewpoint>& viewpoints = {});

}  // namespace kitchenmap
