// Reading the real shared files in every supported encoding, and write/read round trips.
#include <gtest/gtest.h>

#include "core/cloud_io.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {
using test::sharedData;

TEST(CloudIo, ReadsBinaryCompressedPcdWithExtraFields) {
  const CloudData d = readCloud(sharedData("real/table_scene_lms400.pcd"));
  EXPECT_EQ(d.size(), 460400u);
  EXPECT_EQ(d.dropped_nonfinite, 0u);
  EXPECT_TRUE(d.fields.intensity);
  EXPECT_FALSE(d.fields.color);
  EXPECT_EQ(d.file_fields, (std::vector<std::string>{"x", "y", "z", "intensity", "distance", "sid"}));
}

TEST(CloudIo, DropsNanPointsOfOrganisedCloudsAndKeepsTheirFilePositions) {
  const CloudData d = readCloud(sharedData("real/table_scene_mug_stereo_textured.pcd"));
  EXPECT_EQ(d.width, 640u);
  EXPECT_EQ(d.height, 480u);
  EXPECT_EQ(d.dropped_nonfinite, 97920u);
  EXPECT_EQ(d.size(), 307200u - 97920u);
  EXPECT_TRUE(d.fields.color);
  ASSERT_EQ(d.file_index.size(), d.size());
  for (std::size_t i = 1; i < d.size(); ++i) ASSERT_LT(d.file_index[i - 1], d.file_index[i]);
  EXPECT_LT(d.file_index.back(), 307200u);
}

TEST(CloudIo, ReadsLabelsAndRgbaOfTheSegmentationDatabase) {
  const CloudData d = readCloud(sharedData("real/osd/learn0.pcd"));
  ASSERT_TRUE(d.fields.label);
  ASSERT_TRUE(d.fields.color);
  std::size_t table = 0, object = 0;
  for (std::uint32_t l : d.label) {
    table += (l >= 1 && l <= 9);
    object += (l >= 10);
  }
  EXPECT_GT(table, 10000u);
  EXPECT_GT(object, 1000u);
}

TEST(CloudIo, ReadsAsciiPcdWithNormals) {
  const CloudData d = readCloud(sharedData("pcl-oracles/bun0.pcd"));
  EXPECT_EQ(d.size(), 397u);
  EXPECT_TRUE(d.fields.normals);
  EXPECT_TRUE(d.fields.curvature);
  EXPECT_NEAR(d.cloud[0].getNormalVector3fMap().norm(), 1.0f, 1e-3f);
}

TEST(CloudIo, ReadsBinaryPcd) {
  const CloudData d = readCloud(sharedData("real/open3d/cloud_bin_0.pcd"));
  EXPECT_EQ(d.size(), 3903u);
  EXPECT_TRUE(d.fields.normals);
  EXPECT_TRUE(d.fields.color);
}

TEST(CloudIo, ReadsStanfordPlyWithCrlfAndRangeGrid) {
  const CloudData d = readCloud(sharedData("registration/bunny/bun000.ply"));
  ASSERT_EQ(d.size(), 40256u);
  EXPECT_FLOAT_EQ(d.cloud[0].x, -0.06325f);
  EXPECT_FLOAT_EQ(d.cloud[0].y, 0.0359793f);
  EXPECT_FLOAT_EQ(d.cloud[0].z, 0.0420873f);
  EXPECT_FALSE(d.fields.color);
}

TEST(CloudIo, ReadsBinaryPlyWithColourNormalsAndFaces) {
  const CloudData d = readCloud(sharedData("real/open3d/frag_115.ply"));
  EXPECT_EQ(d.size(), 64365u);
  EXPECT_TRUE(d.fields.color);
  EXPECT_TRUE(d.fields.normals);
}

CloudData smallCloud() {
  CloudData d;
  d.fields.color = d.fields.normals = d.fields.curvature = d.fields.label = d.fields.intensity = true;
  for (int i = 0; i < 5; ++i) {
    Point p;
    p.x = 0.1f * i;
    p.y = -0.2f * i;
    p.z = 1.5f + i;
    p.r = static_cast<std::uint8_t>(10 * i);
    p.g = 200;
    p.b = static_cast<std::uint8_t>(255 - i);
    p.normal_x = 0;
    p.normal_y = 0;
    p.normal_z = 1;
    p.curvature = 0.01f * i;
    d.cloud.push_back(p);
    d.label.push_back(100 + i);
    d.intensity.push_back(0.5f * i);
    d.file_index.push_back(i);
  }
  d.width = 5;
  d.height = 1;
  return d;
}

void expectSameCloud(const CloudData& a, const CloudData& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.cloud[i].getVector3fMap(), b.cloud[i].getVector3fMap());
    EXPECT_EQ(a.cloud[i].r, b.cloud[i].r);
    EXPECT_EQ(a.cloud[i].g, b.cloud[i].g);
    EXPECT_EQ(a.cloud[i].b, b.cloud[i].b);
    EXPECT_EQ(a.cloud[i].getNormalVector3fMap(), b.cloud[i].getNormalVector3fMap());
    EXPECT_EQ(a.cloud[i].curvature, b.cloud[i].curvature);
    EXPECT_EQ(a.label[i], b.label[i]);
    EXPECT_EQ(a.intensity[i], b.intensity[i]);
  }
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, KeepsEveryField) {
  test::ScratchDir dir;
  const CloudData original = smallCloud();
  const std::string path = dir.file("cloud" + GetParam());
  writeCloud(path, original, {{"instance", {3, -1, 4, 1, 5}}});
  const CloudData back = readCloud(path);
  expectSameCloud(original, back);
  EXPECT_NE(std::find(back.file_fields.begin(), back.file_fields.end(), "instance"), back.file_fields.end());
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values(".pcd", ".ply"));

TEST(CloudIo, ReadsXyzTextWithColour) {
  test::ScratchDir dir;
  test::writeText(dir.file("c.xyz"), "# x y z r g b\n0 0 0 255 0 0\r\n1,2,3,0,128,255\n\nnan 0 0 1 1 1\n");
  const CloudData d = readCloud(dir.file("c.xyz"));
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d.dropped_nonfinite, 1u);
  EXPECT_TRUE(d.fields.color);
  EXPECT_EQ(d.cloud[1].g, 128);
  EXPECT_FLOAT_EQ(d.cloud[1].z, 3.0f);
}

}  // namespace
}  // namespace kitchenmap
