#pragma once
// Cupboard and drawer fronts (Rusu et al., section IV-B) on vertical planes of a registered model.
// For every vertical plane piece, the model is read as an image of the plane: points on it, points
// behind it (the gaps between fronts, which open onto the carcass), points on it unlike the
// fronts in colour (the carcass edge or a shadow seen through a gap) and points standing proud
// (handles). Edge points - the piece's border and the gap cells - give WRANSAC line segments,
// joined into horizontal lines. The piece is then laid out as columns side by side, each a stack
// of fronts: most gaps between fronts are invisible, so the columns are chosen (by dynamic
// programming) where the handles fit them best - a drawer's handle in the middle of its width, a
// door's near its free edge, one front per handle at a height - and where a gap shows here and
// there all along a column's height; a column is cut along its well-supported horizontal lines
// and between its stacked handles. Parts within the size limits that carry a handle (or show
// gaps along two sides beside a handled front) are the fronts; a class (door or drawer) follows
// from their shape and handle.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"
#include "segmentation/line_segments.h"
#include "segmentation/plane_pieces.h"

namespace kitchenmap {

// Line search for sparse evidence: few points, far apart.
inline LineParams sparseLines() {
  LineParams p;
  p.min_points = 4;
  p.max_gap = 0.25;
  p.cluster_distance = 0.25;
  return p;
}

struct FrontParams {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double min_width = 0.15, max_width = 1.50;    // metres; doors are 30-150 cm, the narrowest units (pull-outs) 15 cm
  double min_height = 0.10, max_height = 1.50;  // metres; drawer fronts are often only 12-25 cm tall
  double min_plane_area = 0.04;   // square metres: smaller vertical pieces hold no front
  double plane_distance = 0.015;  // metres: least band of a front plane (widened to its noise)
  double cell = 0.01;             // metres: the plane image's grid
  double gap_depth = 0.10;        // metres behind the plane still counted as seen through a gap
  double handle_depth = 0.08;     // metres in front of the plane still counted as a handle
  double handle_height = 0.015;   // metres: a handle's cells stand this far out on average ...
  double handle_rim_height = 0.010;  // ... and the cells around them that belong to it at least this far
  double min_handle_area = 2.2e-4; // square metres: a handle shows as many points standing out by handle_height as the plane's typical cell around it holds over this area
  double handle_standoff = 0.05;   // metres: the farthest a handle's face stands out (pulls and knobs stand 2-4.5 cm out)
  double handle_inset = 0.04;     // metres from a door's free edge to its handle's centre, typically
  double handle_tolerance = 0.02; // metres a handle may miss the middle of a drawer or a door's inset
  double off_plane_row = 0.01;    // metres: rows at a piece's top or bottom this far off its level hold no front (a counter's edge, a plinth)
  double min_side_support = 0.5;  // share of a cut (or a side) that edge points must cover
  double min_fill = 0.6;          // share of a front's cells on the plane (or a handle), up to where the view of it ends
  double min_seen_share = 0.3;    // share of a front's whole rectangle that the scans saw
  double max_depth = 1.2;         // metres: the farthest a wall behind a front may be to give its depth
  LineParams lines;               // through the border of the plane's points
  LineParams gap_lines = sparseLines();  // through the gap cells, which a scan hits only here and there
  std::uint64_t seed = 1;
};

struct FrontHandle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of the proud points
  std::string kind;               // "bar" (elongated) or "knob"
  bool vertical = false;          // a bar along up
};

struct DetectedFront {
  std::array<Eigen::Vector3d, 4> corners;   // formats.md order: counter-clockwise seen from in front, from bottom-left
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward, unit
  std::optional<FrontHandle> handle;
  std::string cls;                          // "cabinet" (a door) or "drawer"
  double support = 0;                       // mean share of the four sides on detected edges
  std::optional<double> depth;              // metres to the wall behind, when one was seen
  std::vector<std::uint32_t> points;        // model points on the front and its handle, ascending
  double width() const { return (corners[1] - corners[0]).norm(); }
  double height() const { return (corners[3] - corners[0]).norm(); }
};

// Needs normals. The vertical plane pieces (walls and front rows) along the main horizontal
// directions of the normals.
std::vector<PlanePiece> findVerticalPieces(const Cloud& cloud, const FrontParams& params);

// The fronts of every piece of `vertical` (from findVerticalPieces), piece by piece.
// `views` (CloudData::views, one per point, or empty where not known): the scans behind each point.
std::vector<DetectedFront> findFronts(const Cloud& cloud, const std::vector<PlanePiece>& vertical, const FrontParams& params,
                                      const std::vector<std::uint64_t>& views = {});

}  // namespace kitchenmap
