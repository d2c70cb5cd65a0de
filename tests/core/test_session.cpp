// Sessions as formats.md section 1 defines them.
#include <gtest/gtest.h>

#include "core/session.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

const char* kTinyPcd = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA ascii\n0 0 0\n1 nan 1\n";

TEST(Session, ReadsTheManifest) {
  test::ScratchDir d;
  test::writeText(d.file("scan_000.pcd"), kTinyPcd);
  test::writeText(d.file("scan_001.pcd"), kTinyPcd);
  test::writeText(d.file("session.json"), R"({
    "format": "kitchenmap-session/1", "units": "m",
    "scans": [
      {"file": "scan_000.pcd", "sensor_pose": {"translation": [1, 2, 1.2], "quaternion_xyzw": [0, 0, 0.7071068, 0.7071068]}, "state": "closed"},
      {"file": "scan_001.pcd", "sensor_pose": null, "state": "open"}],
    "ground_plane": [0, 0, 2, 0]})");
  const Session s = readSession(d.path());
  ASSERT_EQ(s.scans.size(), 2u);
  EXPECT_TRUE(s.has_manifest);
  ASSERT_TRUE(s.scans[0].sensor_pose.has_value());
  const Eigen::Vector3d x = *s.scans[0].sensor_pose * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(x.x(), 1.0, 1e-6);  // rotated 90 degrees about z, then moved
  EXPECT_NEAR(x.y(), 3.0, 1e-6);
  EXPECT_NEAR(x.z(), 1.2, 1e-6);
  EXPECT_FALSE(s.scans[1].sensor_pose.has_value());
  EXPECT_EQ(s.scans[1].state, FrontState::Open);
  ASSERT_TRUE(s.ground_plane.has_value());
  EXPECT_NEAR((*s.ground_plane)[2], 1.0, 1e-12);
  const Scan scan = loadScan(s.scans[0]);
  EXPECT_EQ(scan.data.size(), 1u);
  EXPECT_EQ(scan.data.dropped_nonfinite, 1u);
}

TEST(Session, ADirectoryWithoutManifestListsItsCloudsByName) {
  test::ScratchDir d;
  test::writeText(d.file("b.pcd"), kTinyPcd);
  test::writeText(d.file("a.pcd"), kTinyPcd);
  test::writeText(d.file("notes.txt"), "not a scan");
  const Session s = readSession(d.path());
  EXPECT_FALSE(s.has_manifest);
  ASSERT_EQ(s.scans.size(), 2u);
  EXPECT_EQ(s.scans[0].file, "a.pcd");
  EXPECT_EQ(s.scans[1].file, "b.pcd");
  EXPECT_FALSE(s.scans[0].sensor_pose.has_value());
}

TEST(Session, TheEmbeddedDemoSessionIsValid) {
  const Session s = readSession(test::projectData("demo_session"));
  EXPECT_GE(s.scans.size(), 2u);
}

}  // namespace
}  // namespace kitchenmap
