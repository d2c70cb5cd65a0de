#include "apps/environment_options.h"

namespace kitchenmap::app {

void addEnvironmentOptions(CLI::App& sub, EnvironmentParams& e) {
  const std::string g = "Environment modelling";
  sub.add_option("--min-table-height", e.support.min_table_height, "Tables: lowest top above the ground (m)")->capture_default_str()->group(g);
  sub.add_option("--max-table-height", e.support.max_table_height, "Tables: highest top above the ground (m)")->capture_default_str()->group(g);
  sub.add_option("--max-shelf-spacing", e.support.max_shelf_spacing, "A horizontal piece with another this close above it is a shelf (m)")->capture_default_str()->group(g);
  sub.add_option("--min-area", e.support.planes.min_area, "Smallest horizontal surface kept (square metres)")->capture_default_str()->group(g);
  sub.add_option("--plane-distance", e.support.planes.inlier_distance, "WRANSAC band of a plane (m)")->capture_default_str()->group(g);
  sub.add_option("--min-front-width", e.fronts.min_width, "Narrowest front (m)")->capture_default_str()->group(g);
  sub.add_option("--max-front-width", e.fronts.max_width, "Widest front (m)")->capture_default_str()->group(g);
  sub.add_option("--min-front-height", e.fronts.min_height, "Lowest front, e.g. a drawer (m)")->capture_default_str()->group(g);
  sub.add_option("--max-front-height", e.fronts.max_height, "Tallest front (m)")->capture_default_str()->group(g);
  sub.add_option("--handle-height", e.fronts.handle_height, "How far a handle's cells stand out of its front on average (m)")->capture_default_str()->group(g);
  sub.add_option("--handle-rim-height", e.fronts.handle_rim_height, "How far the cells around them that belong to the handle stand out at least (m)")->capture_default_str()->group(g);
  sub.add_option("--min-handle-area", e.fronts.min_handle_area, "A handle shows as many points standing out by the handle height as the plane around it holds over this area (m2)")->capture_default_str()->group(g);
  sub.add_option("--handle-standoff", e.fronts.handle_standoff, "The farthest a handle's face stands out of its front (m)")->capture_default_str()->group(g);
  sub.add_option("--handle-inset", e.fronts.handle_inset, "Typical distance from a door's free edge to its handle (m)")->capture_default_str()->group(g);
  sub.add_option("--handle-tolerance", e.fronts.handle_tolerance, "How far a handle may miss a drawer's middle or a door's inset (m)")->capture_default_str()->group(g);
  sub.add_option("--cluster-distance", e.objects.cluster_distance, "Object points closer than this cluster together (m)")->capture_default_str()->group(g);
  sub.add_option("--max-object-height", e.objects.max_height, "Highest object point above its table (m)")->capture_default_str()->group(g);
  sub.add_option("--edge-margin", e.objects.edge_margin, "How far beyond a table's outline objects may stand (m)")
      ->capture_default_str()->check(CLI::NonNegativeNumber)->group(g);
  sub.add_option("--unseen-edge-margin", e.objects.unseen_edge_margin,
                 "Where the sensors are known: how far beyond a table's outline objects may stand where the table's plane "
                 "under them lay out of every view (m)")
      ->capture_default_str()->check(CLI::NonNegativeNumber)->group(g);
  sub.add_option("--top-probe-height", e.objects.top_probe_height,
                 "Where the sensors are known: an object whose space this high above its highest points lay out of every view "
                 "is classified as cut off at the top (m)")
      ->capture_default_str()->check(CLI::PositiveNumber)->group(g);
  sub.add_option("--min-wall-height", e.walls.min_height, "A vertical plane that does not bound the model is a wall when it rises this far along 1 m or more (m)")->capture_default_str()->group(g);
  sub.add_option("--obstacle-cluster-distance", e.obstacles.cluster_distance, "Obstacle points closer than this cluster together (m)")->capture_default_str()->group(g);
  sub.add_option("--max-obstacle-ground-gap", e.obstacles.max_ground_gap, "Highest an obstacle's lowest seen point may be above the ground (m)")->capture_default_str()->group(g);
}

}  // namespace kitchenmap::app
