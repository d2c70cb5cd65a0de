#include "segmentation/support_surfaces.h"

#include <algorithm>
#include <cmath>

#include "core/random.h"
#include "core/weighted_ransac.h"

namespace kitchenmap {

namespace {

// Whether another piece lies less than `spacing` above most of piece i (its points' projections).
bool coveredFromAbove(const Cloud& cloud, const std::vector<SupportSurface>& pieces, std::size_t i, const Eigen::Vector3d& up,
                      double spacing) {
  const SupportSurface& s = pieces[i];
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    const double rise = pieces[j].height - s.height;
    if (j == i || rise <= 0.05 || rise > spacing) continue;
    std::size_t under = 0, total = 0;
    const std::size_t stride = std::max<std::size_t>(1, s.points.size() / 2000);
    for (std::size_t k = 0; k < s.points.size(); k += stride, ++total)
      under += insideOutline(pieces[j].polygon, up, cloud[s.points[k]].getVector3fMap().cast<double>());
    if (total && under * 2 >= total) return true;
  }
  return false;
}

}  // namespace

std::vector<SupportSurface> findHorizontalPieces(const Cloud& cloud, const SupportParams& p) {
  PlanePieceParams pieces = p.planes;
  pieces.direction = p.up.normalized();
  pieces.concave_boundary = true;
  std::vector<SupportSurface> surfaces;
  for (PlanePiece& piece : findPlanePieces(cloud, pieces)) {
    SupportSurface s;
    s.plane = piece.plane;
    s.height = -piece.plane[3];
    s.area = piece.area;
    s.points = std::move(piece.points);
    s.polygon = std::move(piece.outline);
    s.boundary = std::move(piece.boundary);
    surfaces.push_back(std::move(s));
  }
  return surfaces;
}

Eigen::Vector3d dominantPlaneNormal(const Cloud& cloud, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> points;
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / 50000);
  for (std::size_t i = 0; i < cloud.size(); i += stride) points.push_back(cloud[i].getVector3fMap().cast<double>());
  const std::vector<double> weights(points.size(), 1.0);
  WeightedRansacParams p;
  p.inlier_distance = 0.01;
  p.max_iterations = 500;
  Random random(seed, 0);
  const WeightedPlaneFit fit = fitPlaneWeightedRansac(points.data(), weights.data(), points.size(), p, random);
  return fit.normal.dot(-fit.centroid) < 0 ? -fit.normal : fit.normal;
}

SupportScene findSupportSurfaces(const Cloud& cloud, const SupportParams& params, const std::optional<Eigen::Vector4d>& ground) {
  SupportScene scene;
  std::vector<SupportSurface> pieces = findHorizontalPieces(cloud, params);
  scene.ground = ground;
  if (!scene.ground && !pieces.empty()) {
    // The lowest of the large pieces (at least 30% of the largest one's area).
    const double large = 0.3 * pieces.front().area;
    std::optional<std::size_t> lowest;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      if (pieces[i].area >= large && (!lowest || -pieces[i].plane[3] < -pieces[*lowest].plane[3])) lowest = i;
    scene.ground = pieces[*lowest].plane;
  }
  const double ground_level = scene.ground ? -(*scene.ground)[3] : 0.0;
  for (SupportSurface& s : pieces) s.height = -s.plane[3] - ground_level;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    SupportSurface& s = pieces[i];
    if (std::abs(s.height) < params.planes.inlier_distance) continue;  // the ground itself
    const bool table = s.height >= params.min_table_height && s.height <= params.max_table_height;
    if (coveredFromAbove(cloud, pieces, i, params.up.normalized(), params.max_shelf_spacing))
      scene.shelves.push_back(std::move(s));
    else
      (table ? scene.tables : scene.others).push_back(std::move(s));
  }
  return scene;
}

}  // namespace kitchenmap
