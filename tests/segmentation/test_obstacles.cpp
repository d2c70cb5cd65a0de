// Walls, obstacles and support surfaces in synthetic rooms whose geometry is known exactly.
#include <algorithm>

#include <gtest/gtest.h>

#include "core/random.h"
#include "segmentation/environment.h"

namespace kitchenmap {
namespace {

constexpr double kStep = 0.01;

// Points on the axis-aligned rectangle from `lo` to `hi` (one coordinate equal), every kStep,
// with `normal`.
void addRectangle(Cloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d size = hi - lo;
  int flat = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(size[k]) < std::abs(size[flat])) flat = k;
  const int a = (flat + 1) % 3, b = (flat + 2) % 3;
  for (double s = kStep / 2; s < size[a]; s += kStep)
    for (double t = kStep / 2; t < size[b]; t += kStep) {
      Eigen::Vector3d p = lo;
      p[a] += s, p[b] += t;
      Point q;
      q.getVector3fMap() = p.cast<float>();
      q.getNormalVector3fMap() = normal.cast<float>();
      cloud.push_back(q);
    }
}

// The faces of a box that a sensor in front of it (at lower y) and above it sees.
void addBox(Cloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  addRectangle(cloud, {lo.x(), lo.y(), hi.z()}, hi, Eigen::Vector3d::UnitZ());
  addRectangle(cloud, lo, {hi.x(), lo.y(), hi.z()}, -Eigen::Vector3d::UnitY());
  addRectangle(cloud, lo, {lo.x(), hi.y(), hi.z()}, -Eigen::Vector3d::UnitX());
  addRectangle(cloud, {hi.x(), lo.y(), lo.z()}, hi, Eigen::Vector3d::UnitX());
}

// A room corner: the floor, a back wall 2.2 m high at y = 3, a side wall at x = 0 seen only up
// to 40 cm, a bin standing on the floor and a chair whose legs are hidden (its seat and back
// float 30 cm above the floor). The obstacles' true boxes reach down to the floor.
struct RoomCorner {
  Cloud cloud;
  Eigen::AlignedBox3d bin{Eigen::Vector3d(1.0, 1.0, 0.0), Eigen::Vector3d(1.3, 1.2, 0.5)};
  Eigen::AlignedBox3d chair{Eigen::Vector3d(2.0, 1.5, 0.0), Eigen::Vector3d(2.4, 1.9, 0.90)};  // its box down to the floor
  RoomCorner() {
    addRectangle(cloud, {0, 0, 0}, {3, 3, 0}, Eigen::Vector3d::UnitZ());
    addRectangle(cloud, {0, 3, 0}, {3, 3, 2.2}, -Eigen::Vector3d::UnitY());
    addRectangle(cloud, {0, 0, 0}, {0, 3, 0.4}, Eigen::Vector3d::UnitX());
    addBox(cloud, bin.min(), bin.max());
    addBox(cloud, {chair.min().x(), chair.min().y(), 0.30}, {chair.max().x(), chair.max().y(), 0.34});  // the seat
    addBox(cloud, {chair.min().x(), chair.max().y() - 0.04, 0.34}, chair.max());                         // the back
  }
};

TEST(Walls, TheTallWallAndTheWallSeenOnlyAtItsFootBoundTheRoom) {
  const RoomCorner room;
  FrontParams fronts;
  const std::vector<Wall> walls = findWalls(room.cloud, findVerticalPieces(room.cloud, fronts), {}, Eigen::Vector3d::UnitZ(), {});
  ASSERT_EQ(walls.size(), 2u);
  for (const Wall& w : walls) {
    const Eigen::Vector3d n = w.plane.head<3>();
    const bool back = std::abs(n.y()) > 0.99;
    EXPECT_GT(back ? -n.y() : n.x(), 0.99) << "the normal points into the room";
    EXPECT_NEAR(back ? -w.plane[3] / n.y() : -w.plane[3] / n.x(), back ? 3.0 : 0.0, 0.005);
    EXPECT_NEAR(w.to - w.from, 3.0, 0.02);
  }
}

TEST(Walls, ARoomsWallRunsOnWhereTooLittleOfItWasSeenForAPiece) {
  // The back wall's foot seen apart from the rest, 6 cm high and 50 cm long: too small for a
  // plane piece of its own, but still the wall.
  RoomCorner room;
  const std::size_t first = room.cloud.size();
  addRectangle(room.cloud, {3.3, 3, 0}, {3.8, 3, 0.06}, -Eigen::Vector3d::UnitY());
  const std::vector<Wall> walls = findWalls(room.cloud, findVerticalPieces(room.cloud, FrontParams{}), {}, Eigen::Vector3d::UnitZ(), {});
  const std::vector<char> at = pointsAtWalls(room.cloud, walls, Eigen::Vector3d::UnitZ(), {});
  for (std::size_t i = first; i < room.cloud.size(); ++i) EXPECT_TRUE(at[i]) << i;
}

// A box near the room's edge, seen from a sensor between it and that edge: its front face has
// almost nothing behind it, but it was seen from outside the room it would bound, so it is no
// wall (a wall there would claim what stands along its plane across the room).
TEST(Walls, ABoxFaceSeenFromTheRoomsEdgeIsNoWall) {
  RoomCorner room;
  addBox(room.cloud, {1.5, 0.1, 0}, {1.9, 0.3, 0.5});
  const std::vector<Wall> walls = findWalls(room.cloud, findVerticalPieces(room.cloud, FrontParams{}), {}, Eigen::Vector3d::UnitZ(), {});
  EXPECT_EQ(walls.size(), 2u);
  for (const Wall& w : walls)
    EXPECT_FALSE(std::abs(w.plane.y()) > 0.99 && std::abs(std::abs(w.plane[3]) - 0.1) < 0.01) << "a wall through the box's face";
}

TEST(Obstacles, WhatStandsOnTheFloorIsBoxedAlsoWhenItsLegsAreHidden) {
  const RoomCorner room;
  EnvironmentParams params;
  params.ground = Eigen::Vector4d(0, 0, 1, 0);
  const EnvironmentModel m = modelEnvironment(fromCloud(room.cloud), params);
  ASSERT_EQ(m.obstacles.size(), 2u);
  for (const Obstacle& o : m.obstacles) {
    const Eigen::AlignedBox3d& truth = o.bbox.center().x() < 1.5 ? room.bin : room.chair;
    EXPECT_LT((o.bbox.min() - truth.min()).norm(), 0.02) << o.bbox.min().transpose();
    EXPECT_LT((o.bbox.max() - truth.max()).norm(), 0.02) << o.bbox.max().transpose();
    EXPECT_LT((o.pose.translation() - truth.center()).norm(), 0.02);
    // formats.md's order [x, z, y] of the body frame, whose x runs along the footprint's longer side.
    const Eigen::Vector3d size = truth.sizes();
    EXPECT_NEAR(o.dimensions[1], size.z(), 0.02);
    EXPECT_NEAR(std::max(o.dimensions[0], o.dimensions[2]), std::max(size.x(), size.y()), 0.02);
    EXPECT_GE(o.dimensions[0], o.dimensions[2] - 1e-9);
    EXPECT_NEAR(o.pose.linear().col(2).z(), 1.0, 1e-9);
  }
  // Nothing of the walls or the floor is an obstacle.
  std::size_t on_obstacles = 0;
  for (const Obstacle& o : m.obstacles) on_obstacles += o.points.size();
  std::size_t expected = 0;
  const auto grown = [](const Eigen::AlignedBox3d& b) {
    return Eigen::AlignedBox3d(b.min() - Eigen::Vector3d::Constant(1e-3), b.max() + Eigen::Vector3d::Constant(1e-3));
  };
  for (const Point& p : room.cloud) {
    const Eigen::Vector3d v = p.getVector3fMap().cast<double>();
    expected += (grown(room.bin).contains(v) || grown(room.chair).contains(v)) && v.z() > 0.05;
  }
  EXPECT_EQ(on_obstacles, expected);
}

// A table top seen doubled (a copy 2.5 cm lower under half of it, as scans registered apart
// give) is one table. A board 40 cm under a larger top is a shelf: the larger piece comes first,
// and each piece is judged against all the others.
TEST(SupportSurfaces, ADoubledTopIsOneTableAndABoardUnderALargerTopIsAShelf) {
  Cloud cloud;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  addRectangle(cloud, {0, 0, 0}, {3, 3, 0}, up);
  addRectangle(cloud, {0.5, 0.5, 0.75}, {1.7, 1.3, 0.75}, up);
  addRectangle(cloud, {0.5, 0.5, 0.725}, {1.1, 1.3, 0.725}, up);
  addRectangle(cloud, {2.0, 0.5, 0.9}, {2.9, 1.5, 0.9}, up);
  addRectangle(cloud, {2.1, 0.6, 0.5}, {2.8, 1.4, 0.5}, up);
  const SupportScene scene = findSupportSurfaces(cloud, SupportParams{}, Eigen::Vector4d(0, 0, 1, 0));
  ASSERT_EQ(scene.tables.size(), 2u);
  std::vector<double> heights = {scene.tables[0].height, scene.tables[1].height};
  std::sort(heights.begin(), heights.end());
  EXPECT_NEAR(heights[0], 0.75, 0.005);
  EXPECT_NEAR(heights[1], 0.90, 0.005);
  ASSERT_EQ(scene.shelves.size(), 1u);
  EXPECT_NEAR(scene.shelves[0].height, 0.5, 0.005);
}

// A table top and, a metre off, a board 3 cm higher, both in 6 mm of noise: one window of
// heights holds both, and a plane fitted across them tilts to pass through both and sits off
// each. The table's plane comes from the table alone, and its height is read at the table.
TEST(SupportSurfaces, ABoardBesideATableAtAnotherHeightDoesNotTiltTheTable) {
  Cloud cloud;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  addRectangle(cloud, {0, 0, 0}, {4, 4, 0}, up);
  addRectangle(cloud, {0.9, 1.6, 0.76}, {2.1, 2.4, 0.76}, up);
  addRectangle(cloud, {3.0, 3.2, 0.79}, {3.6, 3.8, 0.79}, up);
  Random random(7, 0);
  for (Point& p : cloud) p.z += float(0.006 * random.gaussian());
  const SupportScene scene = findSupportSurfaces(cloud, SupportParams{}, Eigen::Vector4d(0, 0, 1, 0));
  ASSERT_FALSE(scene.tables.empty());
  const SupportSurface& table = scene.tables.front();
  EXPECT_NEAR(table.area, 1.2 * 0.8, 0.1);
  EXPECT_LT(std::acos(std::min(1.0, table.plane.head<3>().dot(up))) * 180 / M_PI, 0.1);
  EXPECT_NEAR(table.height, 0.76, 0.003);
}

}  // namespace
}  // namespace kitchenmap
