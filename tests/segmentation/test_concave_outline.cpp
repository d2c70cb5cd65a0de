// A table top's concave outline follows an L-shaped top where the convex hull would cover the
// missing corner, whatever the order of its points; its mesh covers exactly the outline's area.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "core/polygon.h"
#include "segmentation/concave_outline.h"
#include "semantic_map/detail/polygon_mesh.h"

namespace kitchenmap {
namespace {

// A 1 m square top without its 0.5 m upper-right quadrant, sampled every centimetre.
std::vector<Eigen::Vector2d> lShapedTop() {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j)
      if (i <= 50 || j <= 50) points.emplace_back(0.01 * i, 0.01 * j);
  return points;
}

TEST(ConcaveOutline, FollowsAnLShapedTop) {
  const std::vector<Eigen::Vector2d> outline = concaveOutline(lShapedTop(), 0.04, 0.005);
  ASSERT_GE(outline.size(), 6u);
  EXPECT_GT(doubleSignedArea(outline), 0);  // counter-clockwise
  EXPECT_NEAR(doubleSignedArea(outline) / 2, 0.75, 0.01);
  EXPECT_FALSE(insidePolygon(outline, {0.8, 0.8}));  // the missing corner
  EXPECT_TRUE(insidePolygon(outline, {0.2, 0.8}));
  EXPECT_TRUE(insidePolygon(outline, {0.8, 0.2}));
  const Eigen::Vector2d c = areaCentroid(outline);  // of an L: (5/12, 5/12)
  EXPECT_NEAR(c.x(), 5.0 / 12, 0.01);
  EXPECT_NEAR(c.y(), 5.0 / 12, 0.01);
}

TEST(ConcaveOutline, DoesNotDependOnTheOrderOfThePoints) {
  // A ragged top, as a scan gives it: the same points in another order give the same outline,
  // begun at the same vertex (its lowest in x, then y).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.003, 0.003);
  std::vector<Eigen::Vector2d> points = lShapedTop();
  for (Eigen::Vector2d& p : points) p += Eigen::Vector2d(jitter(random), jitter(random));
  const std::vector<Eigen::Vector2d> outline = concaveOutline(points, 0.04, 0.005);
  std::reverse(points.begin(), points.end());
  const std::vector<Eigen::Vector2d> reversed = concaveOutline(points, 0.04, 0.005);
  std::shuffle(points.begin(), points.end(), random);
  const std::vector<Eigen::Vector2d> shuffled = concaveOutline(points, 0.04, 0.005);
  ASSERT_GE(outline.size(), 6u);
  EXPECT_EQ(outline, reversed);
  EXPECT_EQ(outline, shuffled);
  for (const Eigen::Vector2d& p : outline) EXPECT_LE(outline.front().x(), p.x());
}

TEST(PolygonMesh, CoversTheConcaveOutlineExactly) {
  std::vector<Eigen::Vector3d> outline;
  for (const Eigen::Vector2d& p : concaveOutline(lShapedTop(), 0.04, 0.005)) outline.emplace_back(p.x(), p.y(), 0.8);
  const sim::TriangleMesh mesh = triangulatePolygon(outline);
  ASSERT_FALSE(mesh.faces.empty());
  double area = 0;
  for (const auto& f : mesh.faces)
    area += (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm() / 2;
  std::vector<Eigen::Vector2d> flat;
  for (const auto& p : outline) flat.emplace_back(p.x(), p.y());
  EXPECT_NEAR(area, doubleSignedArea(flat) / 2, 1e-9);
  for (const auto& v : mesh.vertices) EXPECT_NEAR(v.z(), 0.8, 1e-9);
}

}  // namespace
}  // namespace kitchenmap
