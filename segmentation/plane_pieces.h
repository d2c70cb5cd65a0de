#pragma once
// Planes with a given orientation and their connected pieces: the points whose normals lie
// within a tilt of `direction` are binned by their offset along it, each dense offset is fitted by
// WRANSAC (weighted by local planarity), and the plane's points are split into pieces that touch
// on a grid. Horizontal pieces are floors, tables and shelves; vertical ones walls and fronts.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

struct PlanePieceParams {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // the planes' normal, up to max_tilt_deg
  double max_tilt_deg = 10;
  double inlier_distance = 0.015;  // metres: WRANSAC band around a plane, the least ...
  double band_sigmas = 2.5;        // ... widened to this many robust sigmas of the plane's noise ...
  double max_band = 0.03;          // ... up to this many metres
  double cell = 0.02;              // metres: grid for area, connectivity and the outline
  double min_area = 0.06;          // square metres: smaller pieces are dropped
  int max_planes = 12;
  bool concave_boundary = false;   // also the pieces' concave outlines (costly on large pieces; tables need them)
  // Fit each plane on the largest connected part of the points at its offset, not on all of them:
  // a table and a board a few centimetres higher beside it share an offset window, and a plane
  // across both tilts. Support surfaces need it; the fronts' vertical pieces measured worse with
  // it (docs/benchmarks.md, stop 28).
  bool fit_largest_part = true;
  std::uint64_t seed = 1;
};

struct PlanePiece {
  Eigen::Vector4d plane = Eigen::Vector4d(0, 0, 1, 0);  // unit normal along direction, n.p + d = 0
  double area = 0;                        // square metres of occupied cells
  double band = 0;                        // metres: the plane's band, adapted to its noise
  std::vector<std::uint32_t> points;      // every point within the band inside the outline, ascending
  std::vector<Eigen::Vector3d> outline;   // convex, counter-clockwise seen from along the normal
  std::vector<Eigen::Vector3d> boundary;  // with concave_boundary: concave (alpha shape of radius 2 cells), counter-clockwise; empty where that fails
};

// Needs normals. Every piece of at least min_area, by falling area.
std::vector<PlanePiece> findPlanePieces(const Cloud& cloud, const PlanePieceParams& params);

// The convex outline of points projected on the plane with unit normal `normal` and offset
// `offset` (n.p + offset = 0), counter-clockwise seen from along the normal.
std::vector<Eigen::Vector3d> outlineOnPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal,
                                            double offset);

// The concave outline of the same (concave_outline.h): bays wider than about 2 alpha_radius show,
// simplified to within `tolerance`; empty when the points span no area.
std::vector<Eigen::Vector3d> concaveOutlineOnPlane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal,
                                                   double offset, double alpha_radius, double tolerance);

// The area inside an outline on the plane with unit normal `normal`.
double outlineArea(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& normal);

// Whether `p` projected along `normal` falls inside the convex outline.
bool insideOutline(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& normal, const Eigen::Vector3d& p);

// How far `p` projected along `normal` lies outside the convex outline (0 inside).
double distanceOutsideOutline(const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& normal, const Eigen::Vector3d& p);

}  // namespace kitchenmap
