// The acquisition stage over a scan and a session.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/acquisition_job.h"
#include "core/cloud_io.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(Acquisition, RemovesOutliersAndSetsNormalsAndFlags) {
  const CloudData d = readCloud(test::sharedData("pcl-oracles/bunny.pcd"));
  const AcquiredScan a = acquireScan(d, {});
  EXPECT_EQ(a.data.size(), 352u);
  EXPECT_EQ(a.outliers_removed, 45u);
  EXPECT_TRUE(a.data.fields.normals);
  EXPECT_EQ(a.boundary.size(), a.data.size());
  EXPECT_EQ(a.edge.size(), a.data.size());
  EXPECT_GT(countSet(a.edge), 0u);
  EXPECT_LT(countSet(a.edge), a.data.size() / 2);
}

TEST(Acquisition, SessionPosesComeFromSensorPosesOrPca) {
  test::ScratchDir d;
  const std::string bunny = test::readText(test::sharedData("pcl-oracles/bun0.pcd"));
  test::writeText(d.file("a.pcd"), bunny);
  test::writeText(d.file("b.pcd"), bunny);
  test::writeText(d.file("c.pcd"), bunny);
  test::writeText(d.file("session.json"), R"({"scans": [{"file": "a.pcd"}, {"file": "b.pcd"},
      {"file": "c.pcd", "sensor_pose": {"translation": [1, 0, 0], "quaternion_xyzw": [0, 0, 0, 1]}}]})");
  const Session s = readSession(d.path());
  const std::vector<AcquiredSessionScan> scans = acquireSession(s, {});
  ASSERT_EQ(scans.size(), 3u);
  EXPECT_EQ(scans[0].pose_source, "reference");
  EXPECT_EQ(scans[1].pose_source, "pca");
  EXPECT_GT(scans[1].pca_overlap, 0.95);  // the same cloud again: PCA finds the identity
  EXPECT_LT(test::rotationAngleDegrees(scans[1].initial_pose.rotation()), 1.0);
  EXPECT_EQ(scans[2].pose_source, "sensor_pose");
  EXPECT_NEAR(scans[2].initial_pose.translation().x(), 1.0, 1e-12);

  writeAcquisition(d.file("out"), s, scans);
  const CloudData written = readCloud(d.file("out/scans/scan_001.pcd"));
  EXPECT_EQ(written.size(), scans[1].scan.data.size());
  const auto summary = nlohmann::json::parse(test::readText(d.file("out/acquisition.json")));
  EXPECT_EQ(summary["scans"].size(), 3u);
  EXPECT_EQ(summary["scans"][2]["pose_source"], "sensor_pose");
}

}  // namespace
}  // namespace kitchenmap
