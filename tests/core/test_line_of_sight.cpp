// What a sensor saw along its rays: a wall 2 m in front of it, seen from the origin.
#include <gtest/gtest.h>

#include "core/line_of_sight.h"

namespace kitchenmap {
namespace {

// A 1 m x 1 m wall at x = 2, every 1 cm, all of it seen by the sensor of view bit 1.
Cloud wallAtTwoMetres() {
  Cloud wall;
  for (int i = -50; i <= 50; ++i)
    for (int j = -50; j <= 50; ++j) {
      Point p;
      p.x = 2.0f;
      p.y = 0.01f * float(i);
      p.z = 0.01f * float(j);
      wall.push_back(p);
    }
  return wall;
}

TEST(LineOfSight, TellsEmptySeenHiddenAndOutOfViewAlongTheRays) {
  const Cloud wall = wallAtTwoMetres();
  const LineOfSight sight(wall, std::vector<std::uint64_t>(wall.size(), 1), {{Eigen::Vector3d::Zero(), 1}}, 0.05);
  EXPECT_EQ(sight.sightOf({1.0, 0.1, 0.1}), LineOfSight::Sight::Empty);      // the sensor saw the wall beyond it
  EXPECT_EQ(sight.sightOf({2.02, 0.1, 0.1}), LineOfSight::Sight::Seen);      // on the wall, within the tolerance
  EXPECT_EQ(sight.sightOf({3.0, 0.15, 0.15}), LineOfSight::Sight::Hidden);   // behind it
  EXPECT_EQ(sight.sightOf({-1.0, 0.0, 0.0}), LineOfSight::Sight::OutOfView);  // behind the sensor: nothing seen there
}

TEST(LineOfSight, PointsOfAnotherScanTellNothing) {
  // The same wall, but seen by scan 2 only: the sensor of scan 1 saw nothing anywhere.
  const Cloud wall = wallAtTwoMetres();
  const LineOfSight sight(wall, std::vector<std::uint64_t>(wall.size(), 2), {{Eigen::Vector3d::Zero(), 1}}, 0.05);
  EXPECT_EQ(sight.sightOf({1.0, 0.1, 0.1}), LineOfSight::Sight::OutOfView);
}

}  // namespace
}  // namespace kitchenmap
