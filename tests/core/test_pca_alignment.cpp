// PCA initial alignment recovers known transforms, whatever the eigenvector signs.
#include <gtest/gtest.h>

#include <pcl/common/transforms.h>

#include "core/cloud_io.h"
#include "core/pca_alignment.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

struct Motion {
  double angle_degrees;
  Eigen::Vector3d axis;
  Eigen::Vector3d translation;
};

class PcaAlignment : public ::testing::TestWithParam<Motion> {};

TEST_P(PcaAlignment, RecoversARigidMotionOfTheSameScan) {
  const CloudData d = readCloud(test::sharedData("registration/bunny/bun000.ply"));
  const Motion m = GetParam();
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(m.angle_degrees * M_PI / 180, m.axis.normalized()).toRotationMatrix();
  truth.translation() = m.translation;
  Cloud moved;
  pcl::transformPointCloud(d.cloud, moved, truth.matrix().cast<float>());
  const PcaAlignmentResult r = alignByPca(moved, d.cloud, {});
  const Eigen::Matrix4d error = r.transform * truth.matrix();  // moved -> original, after truth
  EXPECT_LT(test::rotationAngleDegrees(error.topLeftCorner<3, 3>()), 0.5);
  EXPECT_LT((error.topRightCorner<3, 1>().norm()), 1e-3);
  EXPECT_GT(r.overlap, 0.95);
  ASSERT_EQ(r.hypothesis_overlaps.size(), 4u);
}

INSTANTIATE_TEST_SUITE_P(Motions, PcaAlignment,
                         ::testing::Values(Motion{0, {0, 0, 1}, {0, 0, 0}}, Motion{90, {0, 0, 1}, {0.1, 0, 0}},
                                           Motion{180, {1, 0, 0}, {0, 0.2, -0.1}}, Motion{135, {1, 1, 0}, {0.05, 0.05, 0.05}},
                                           Motion{60, {0.3, -1, 0.5}, {-0.3, 0.1, 0.2}}),
                         [](const ::testing::TestParamInfo<Motion>& info) {
                           return "rotation" + std::to_string(static_cast<int>(info.param.angle_degrees)) + "deg_" +
                                  std::to_string(info.index);
                         });

TEST(PcaAlignment, InverseOfTheInverse) {
  const CloudData a = readCloud(test::sharedData("pcl-oracles/bun0.pcd"));
  const CloudData b = readCloud(test::sharedData("pcl-oracles/bun4.pcd"));
  const PcaAlignmentResult ab = alignByPca(a.cloud, b.cloud, {});
  const PcaAlignmentResult ba = alignByPca(b.cloud, a.cloud, {});
  EXPECT_LT(test::rotationAngleDegrees((ab.transform * ba.transform).topLeftCorner<3, 3>()), 1.0);
}

TEST(PcaAlignment, MedianSpacingOfAGrid) {
  EXPECT_NEAR(medianPointSpacing(test::planeGrid(20, 0.02f)), 0.02, 1e-6);
}

}  // namespace
}  // namespace kitchenmap
