// The axis of round objects' sides: a bottle's, whose radius changes with height, from points
// all round it; a can's from its front half seen through centimetre range noise.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/random.h"
#include "core/round_outline.h"

namespace kitchenmap {
namespace {

// A bottle round (0.02, 0.03) seen all round: a body 4 cm in radius up to 15 cm, a shoulder
// narrowing to a neck 1.5 cm in radius from 20 to 28 cm.
double bottleRadius(double height) {
  if (height < 0.15) return 0.04;
  if (height < 0.20) return 0.04 - (height - 0.15) / 0.05 * 0.025;
  return 0.015;
}

TEST(RoundOutline, ABottlesAxisIsFoundThoughItsRadiusChangesWithHeight) {
  const Eigen::Vector2d axis(0.02, 0.03);
  std::vector<SidePoint> side;
  for (int k = 0; k < 56; ++k)
    for (int a = 0; a < 36; ++a) {
      const double height = 0.005 * k, angle = a * M_PI / 18;
      const Eigen::Vector2d out(std::cos(angle), std::sin(angle));
      side.push_back({axis + bottleRadius(height) * out, out, height});
    }
  const auto found = roundOutline(side, {});
  ASSERT_TRUE(found);
  EXPECT_LT((found->centre - axis).norm(), 1e-4);
  EXPECT_NEAR(found->radius, 0.04, 1e-4);
  RoundOutlineParams one_circle;
  one_circle.slice_height = 1;  // a single radius for all heights fits neither body nor neck
  EXPECT_FALSE(roundOutline(side, one_circle));
}

// A can 5 cm in radius, its axis at the origin, seen from -y: its front half, points evenly
// across it as a camera's rays fall, 1 cm of range noise along y. A circle fitted to them lies
// too far off them to be kept; from one side the axis is found within a few millimetres, where
// the points' middle lies 4 cm towards the sensor.
TEST(RoundOutline, ANoisyCansAxisIsFoundFromTheSideSeen) {
  Random random(3, 0);
  std::vector<SidePoint> side;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  const int count = 600;
  for (int i = 0; i < count; ++i) {
    const double x = 0.05 * (2 * random.uniform() - 1), height = 0.12 * random.uniform();
    const Eigen::Vector2d on(x, -std::sqrt(0.05 * 0.05 - x * x));
    side.push_back({on + Eigen::Vector2d(0, 0.01 * random.gaussian()), on.normalized(), height});
    mean += side.back().position / count;
  }
  EXPECT_FALSE(roundOutline(side, {}));
  const auto found = roundAxisSeenFromOneSide(side, {});
  ASSERT_TRUE(found);
  EXPECT_LT(found->centre.norm(), 0.005);
  EXPECT_NEAR(found->radius, 0.05, 0.003);
  EXPECT_GT(mean.norm(), 0.035);
}

}  // namespace
}  // namespace kitchenmap
