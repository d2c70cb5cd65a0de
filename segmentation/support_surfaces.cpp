#include "segmentation/support_surfaces.h"

#include <algorithm>
#include <cmath>

#include "core/random.h"
#include "core/weighted_ransac.h"

namespace kitchenmap {

namespace {

// Whether piece j's outline holds most of piece i's points (their projections).
bool overMostOf(const Cloud& cloud, const std::vector<SupportSurface>& pieces, std::size_t j, std::size_t i, const Eigen::Vector3d& up) {
  const SupportSurface& s = pieces[i];
  std::size_t under = 0, total = 0;
  const std::size_t stride = std::max<std::size_t>(1, s.points.size() / 2000);
  for (std::size_t k = 0; k < s.points.size(); k += stride, ++total)
    under += insideOutline(pieces[j].polygon, up, cloud[s.points[k]].getVector3fMap().cast<double>());
  return total && under * 2 >= total;
}

// Whether another piece lies less than `spacing` above most of piece i.
bool coveredFromAbove(const Cloud& cloud, const std::vector<SupportSurface>& pieces, std::size_t i, const Eigen::Vector3d& up,
                      double spacing) {
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    const double rise = pieces[j].height - pieces[i].height;
    if (j != i && rise > 0.05 && rise <= spacing && overMostOf(cloud, pieces, j, i, up)) return true;
  }
  return false;
}

// Whether piece i is a copy of a larger piece (pieces come by falling area) within `gap` of its
// height over most of it: one surface seen doubled by scans registered apart, whose copy would
// hold every object on it a second time.
bool doubledSurface(const Cloud& cloud, const std::vector<SupportSurface>& pieces, std::size_t i, const Eigen::Vector3d& up,
                    double gap) {
  for (std::size_t j = 0; j < i; ++j)
    if (std::abs(pieces[j].height - pieces[i].height) <= gap && overMostOf(cloud, pieces, j, i, up)) return true;
  return false;
}

enum class Role { ground, doubled, shelf, table, other };

Role roleOf(const Cloud& cloud, const std::vector<SupportSurface>& pieces, std::size_t i, const SupportParams& params) {
  const SupportSurface& s = pieces[i];
  const Eigen::Vector3d up = params.up.normalized();
  if (std::abs(s.height) < params.planes.inlier_distance) return Role::ground;
  if (doubledSurface(cloud, pieces, i, up, params.max_doubled_gap)) return Role::doubled;
  if (coveredFromAbove(cloud, pieces, i, up, params.max_shelf_spacing)) return Role::shelf;
  return s.height >= params.min_table_height && s.height <= params.max_table_height ? Role::table : Role::other;
}

// The mean of the piece's points moved onto its plane: where its height is read. A plane that
// tilts a little reads another height far off, at the origin.
Eigen::Vector3d centreOnPlane(const Cloud& cloud, const SupportSurface& s) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::uint32_t i : s.points) sum += cloud[i].getVector3fMap().cast<double>();
  const Eigen::Vector3d mean = s.points.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sum / double(s.points.size()));
  return mean - heightAbove(s, mean) * s.plane.head<3>();
}

// The lowest of the large pieces (at least 30% of the largest one's area); none without pieces.
std::optional<Eigen::Vector4d> lowestLargePiece(const std::vector<SupportSurface>& pieces) {
  if (pieces.empty()) return std::nullopt;
  const double large = 0.3 * pieces.front().area;
  std::optional<std::size_t> lowest;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (pieces[i].area >= large && (!lowest || -pieces[i].plane[3] < -pieces[*lowest].plane[3])) lowest = i;
  return pieces[*lowest].plane;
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
    s.area = piece.area;
    s.points = std::move(piece.points);
    s.centre = centreOnPlane(cloud, s);
    s.height = pieces.direction.dot(s.centre);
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

std::optional<Eigen::Vector4d> findGround(const Cloud& cloud, const SupportParams& params) {
  return lowestLargePiece(findHorizontalPieces(cloud, params));
}

SupportScene findSupportSurfaces(const Cloud& cloud, const SupportParams& params, const std::optional<Eigen::Vector4d>& ground) {
  SupportScene scene;
  std::vector<SupportSurface> pieces = findHorizontalPieces(cloud, params);
  scene.ground = ground ? ground : lowestLargePiece(pieces);
  if (scene.ground)
    for (SupportSurface& s : pieces) s.height = scene.ground->head<3>().dot(s.centre) + (*scene.ground)[3];
  // Every piece is judged against all the others before any is moved out.
  std::vector<Role> roles;
  for (std::size_t i = 0; i < pieces.size(); ++i) roles.push_back(roleOf(cloud, pieces, i, params));
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (roles[i] == Role::shelf) scene.shelves.push_back(std::move(pieces[i]));
    if (roles[i] == Role::table) scene.tables.push_back(std::move(pieces[i]));
    if (roles[i] == Role::other) scene.others.push_back(std::move(pieces[i]));
  }
  return scene;
}

}  // namespace kitchenmap
