// Boundary and edge points on shapes whose boundaries and creases are known.
#include <gtest/gtest.h>

#include "core/features.h"
#include "core/normals.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(Features, BoundaryPointsAreTheRimOfAPlane) {
  const int side = 30;
  Cloud c = test::planeGrid(side, 0.01f);
  NormalParams normals;
  normals.viewpoint = Eigen::Vector3f(0, 0, 1);
  estimateNormals(c, normals);
  const std::vector<bool> boundary = findBoundaryPoints(c, {});
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const bool rim = i == 0 || j == 0 || i == side - 1 || j == side - 1;
      const bool inner = i >= 3 && j >= 3 && i < side - 3 && j < side - 3;
      if (rim) {
        EXPECT_TRUE(boundary[i * side + j]) << i << "," << j;
      }
      if (inner) {
        EXPECT_FALSE(boundary[i * side + j]) << i << "," << j;
      }
    }
}

TEST(Features, EdgePointsLieOnTheCreaseBetweenTwoPlanes) {
  // Two perpendicular faces meeting along the line x = 0, z = 0.
  Cloud c;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      Point floor, wall;
      floor.getVector3fMap() = Eigen::Vector3f(0.01f * i, 0.01f * j, 0);
      wall.getVector3fMap() = Eigen::Vector3f(0, 0.01f * j, 0.01f * (i + 1));
      c.push_back(floor);
      c.push_back(wall);
    }
  NormalParams normals;
  normals.viewpoint = Eigen::Vector3f(1, 0.15f, 1);
  estimateNormals(c, normals);
  const EdgeResult edges = findEdgePoints(c, {1.0});
  std::size_t near_crease = 0, far_flagged = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const float distance = std::max(c[i].x, c[i].z);
    if (!edges.edge[i]) continue;
    if (distance <= 0.03f) ++near_crease;
    else ++far_flagged;
  }
  EXPECT_GT(near_crease, 40u);
  EXPECT_EQ(far_flagged, 0u);
}

}  // namespace
}  // namespace kitchenmap
