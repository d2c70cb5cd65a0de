// Voxel-centroid reduction against PCL's VoxelGrid and the recorded figure.
#include <gtest/gtest.h>

#include <pcl/filters/voxel_grid.h>

#include "core/cloud_io.h"
#include "core/voxel_reduction.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(VoxelReduction, MatchesPclVoxelGridOnTheTableScene) {
  const CloudData d = readCloud(test::sharedData("real/table_scene_lms400.pcd"));
  const CloudData reduced = reduceToVoxelCentroids(d, {0.01});
  EXPECT_EQ(reduced.size(), 41049u);
  pcl::VoxelGrid<Point> grid;
  grid.setInputCloud(d.cloud.makeShared());
  grid.setLeafSize(0.01f, 0.01f, 0.01f);
  Cloud theirs;
  grid.filter(theirs);
  EXPECT_EQ(reduced.size(), theirs.size());
}

TEST(VoxelReduction, AveragesPointsAndAttributes) {
  CloudData d;
  d.fields.label = true;
  for (int i = 0; i < 4; ++i) {
    Point p;
    p.getVector3fMap() = Eigen::Vector3f(0.001f * i, 0.002f, 0.003f);
    p.r = static_cast<std::uint8_t>(10 * i);
    p.getNormalVector3fMap() = Eigen::Vector3f(0, 0, 1);
    d.cloud.push_back(p);
    d.file_index.push_back(i);
    d.label.push_back(i < 3 ? 7 : 9);
  }
  Point far;
  far.getVector3fMap() = Eigen::Vector3f(0.5f, 0.5f, 0.5f);
  d.cloud.push_back(far);
  d.file_index.push_back(4);
  d.label.push_back(1);
  const CloudData r = reduceToVoxelCentroids(d, {0.01});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r.cloud[0].x, 0.0015f, 1e-6f);
  EXPECT_EQ(r.cloud[0].r, 15);
  EXPECT_EQ(r.label[0], 7u);
  EXPECT_EQ(r.label[1], 1u);
}

TEST(VoxelReduction, AVoxelKeepsEveryScanBehindItsPoints) {
  CloudData d;
  const std::vector<Eigen::Vector3f> at = {{0.001f, 0, 0}, {0.004f, 0, 0}, {0.5f, 0, 0}};
  const std::vector<std::uint64_t> scans = {0b0001, 0b0100, 0b0010};
  for (std::size_t i = 0; i < at.size(); ++i) {
    Point p;
    p.getVector3fMap() = at[i];
    d.cloud.push_back(p);
    d.file_index.push_back(std::uint32_t(i));
  }
  d.views = scans;
  const CloudData r = reduceToVoxelCentroids(d, {0.01});
  ASSERT_EQ(r.views.size(), 2u);
  EXPECT_EQ(r.views[0], 0b0101u);
  EXPECT_EQ(r.views[1], 0b0010u);
  EXPECT_EQ(selectPoints(r, std::vector<std::uint32_t>{1}).views, std::vector<std::uint64_t>{0b0010});
}

TEST(VoxelReduction, RejectsANonPositiveLeaf) {
  EXPECT_THROW(reduceToVoxelCentroids(CloudData{}, {0.0}), std::exception);
}

}  // namespace
}  // namespace kitchenmap
