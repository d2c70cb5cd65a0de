// WRANSAC planes and lines against known geometry with half the weight on outliers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/weighted_ransac.h"

namespace kitchenmap {
namespace {

struct Points {
  std::vector<Eigen::Vector3d> xyz;
  std::vector<double> weights;
  std::size_t true_count = 0;  // the first true_count points lie on the model
};

// `on_model(t)` gives a point of the model for t in [0, 1)^2; outliers are uniform in a 1 m cube.
template <typename OnModel>
Points withOutliers(OnModel on_model, std::size_t count, double noise, Random& random) {
  Points p;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d jitter(random.gaussian() * noise, random.gaussian() * noise, random.gaussian() * noise);
    p.xyz.push_back(on_model(random.uniform(), random.uniform()) + jitter);
  }
  p.true_count = count;
  for (std::size_t i = 0; i < count; ++i) p.xyz.emplace_back(random.uniform(), random.uniform(), random.uniform());
  p.weights.assign(p.xyz.size(), 1.0);
  return p;
}

TEST(WeightedRansac, FindsAPlaneThroughHalfOutliers) {
  Random random(3, 0);
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 1).normalized();
  const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
  const Points p = withOutliers([&](double s, double t) -> Eigen::Vector3d { return Eigen::Vector3d(0.5, 0.5, 0.5) + (s - 0.5) * a + (t - 0.5) * b; },
                                500, 0.001, random);
  WeightedRansacParams params;
  params.inlier_distance = 0.005;
  const WeightedPlaneFit fit = fitPlaneWeightedRansac(p.xyz.data(), p.weights.data(), p.xyz.size(), params, random);
  ASSERT_TRUE(fit.ok);
  EXPECT_GT(std::abs(fit.normal.dot(n)), std::cos(0.5 * M_PI / 180));
  EXPECT_NEAR(n.dot(fit.centroid - Eigen::Vector3d(0.5, 0.5, 0.5)), 0, 0.001);
  std::size_t true_inliers = 0;
  for (std::uint32_t i : fit.inliers) true_inliers += i < p.true_count;
  EXPECT_GE(true_inliers, 490u);
  EXPECT_LE(fit.inliers.size() - true_inliers, 15u);  // outliers that happen to lie in the band
}

TEST(WeightedRansac, FindsALineThroughHalfOutliers) {
  Random random(4, 0);
  const Eigen::Vector3d origin(0.1, 0.2, 0.3), direction = Eigen::Vector3d(1, 0.5, 0.25).normalized();
  const Points p = withOutliers([&](double s, double) -> Eigen::Vector3d { return origin + 0.8 * s * direction; }, 300, 0.001, random);
  WeightedRansacParams params;
  params.inlier_distance = 0.005;
  const WeightedLineFit fit = fitLineWeightedRansac(p.xyz.data(), p.weights.data(), p.xyz.size(), params, random);
  ASSERT_TRUE(fit.ok);
  EXPECT_GT(std::abs(fit.direction.dot(direction)), std::cos(0.5 * M_PI / 180));
  EXPECT_LT(direction.cross(fit.point - origin).norm(), 0.001);
  std::size_t true_inliers = 0;
  for (std::uint32_t i : fit.inliers) true_inliers += i < p.true_count;
  EXPECT_GE(true_inliers, 295u);
  EXPECT_LE(fit.inliers.size() - true_inliers, 3u);
}

TEST(WeightedRansac, HeavyPointsDecideBetweenTwoLines) {
  // Two equally populated lines; the points of the second weigh ten times more.
  Random random(5, 0);
  std::vector<Eigen::Vector3d> xyz;
  std::vector<double> weights;
  for (int i = 0; i < 200; ++i) {
    xyz.emplace_back(0.005 * i, 0, 0), weights.push_back(0.1);
    xyz.emplace_back(0, 0.005 * i, 0.5), weights.push_back(1.0);
  }
  WeightedRansacParams params;
  params.inlier_distance = 0.005;
  const WeightedLineFit fit = fitLineWeightedRansac(xyz.data(), weights.data(), xyz.size(), params, random);
  ASSERT_TRUE(fit.ok);
  EXPECT_GT(std::abs(fit.direction.y()), 0.999);
  EXPECT_NEAR(fit.point.z(), 0.5, 1e-9);
}

}  // namespace
}  // namespace kitchenmap
