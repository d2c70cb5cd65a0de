// Statistical outlier removal against PCL's recorded results and PCL itself.
#include <gtest/gtest.h>

#include <pcl/filters/statistical_outlier_removal.h>

#include "core/cloud_io.h"
#include "core/outlier_removal.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(OutlierRemoval, KeepsWhatPclKeepsOnTheTableScene) {
  const CloudData d = readCloud(test::sharedData("real/table_scene_lms400.pcd"));
  const OutlierRemovalResult r = findStatisticalOutliers(d.cloud, {50, 1.0, 2});
  EXPECT_EQ(r.kept, 451410u);
}

TEST(OutlierRemoval, KeepsTheSamePointsAsPclOnTheBunny) {
  const CloudData d = readCloud(test::sharedData("pcl-oracles/bunny.pcd"));
  const OutlierRemovalResult r = findStatisticalOutliers(d.cloud, {50, 1.0, 1});
  EXPECT_EQ(r.kept, 352u);
  pcl::StatisticalOutlierRemoval<Point> pcl_sor;
  pcl_sor.setInputCloud(d.cloud.makeShared());
  pcl_sor.setMeanK(50);
  pcl_sor.setStddevMulThresh(1.0);
  pcl::Indices kept;
  pcl_sor.filter(kept);
  std::vector<bool> pcl_inlier(d.size(), false);
  for (int i : kept) pcl_inlier[i] = true;
  EXPECT_EQ(r.inlier, pcl_inlier);
}

TEST(OutlierRemoval, RemovesFarPointsFromAPlane) {
  Cloud c = test::planeGrid(30, 0.01f);
  for (int i = 0; i < 5; ++i) {
    Point p;
    p.x = 0.15f;
    p.y = 0.15f;
    p.z = 0.5f + 0.3f * i;
    c.push_back(p);
  }
  const OutlierRemovalResult r = findStatisticalOutliers(c, {8, 1.0, 0});
  for (std::size_t i = 900; i < c.size(); ++i) EXPECT_FALSE(r.inlier[i]) << i;
  EXPECT_GT(r.kept, 850u);
}

TEST(OutlierRemoval, TinyCloudsKeepEverything) {
  const Cloud c = test::planeGrid(1, 0.01f);
  EXPECT_EQ(findStatisticalOutliers(c, {}).kept, 1u);
}

}  // namespace
}  // namespace kitchenmap
