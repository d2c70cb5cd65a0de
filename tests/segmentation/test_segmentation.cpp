// Environment modelling on real scans: the table of table_scene_lms400 (~0.68 m above the floor,
// PCL's data README) and the table-top scenes of the Object Segmentation Database, scored against
// their per-point labels.
#include <map>

#include <gtest/gtest.h>

#include "core/cloud_io.h"
#include "core/normals.h"
#include "segmentation/tabletop_objects.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

CloudData withNormals(const std::string& file) {
  CloudData data = readCloud(test::sharedData(file));
  estimateNormals(data.cloud, NormalParams{});
  return data;
}

TEST(Segmentation, TheLaserScanTableStandsAbout68cmAboveTheFloor) {
  const CloudData data = withNormals("real/table_scene_lms400.pcd");
  SupportParams p;
  p.up = dominantPlaneNormal(data.cloud, 1);  // the floor dominates this scan
  const SupportScene scene = findSupportSurfaces(data.cloud, p);
  ASSERT_TRUE(scene.ground.has_value());
  ASSERT_EQ(scene.tables.size(), 1u);
  // The height is read at the top, as the mean of its points' distances from the floor's plane.
  // Here that is 0.706 m; the README's ~0.68 m is the difference of the two planes' offsets,
  // read at the sensor a metre away, and the table's plane tilts 1.1 degrees against the floor's.
  double mean_height = 0;
  for (std::uint32_t i : scene.tables[0].points)
    mean_height += scene.ground->head<3>().dot(data.cloud[i].getVector3fMap().cast<double>()) + (*scene.ground)[3];
  mean_height /= double(scene.tables[0].points.size());
  EXPECT_NEAR(scene.tables[0].height, mean_height, 0.002);
  EXPECT_NEAR(scene.tables[0].height, 0.68, 0.03);
  EXPECT_GT(scene.tables[0].area, 0.5);
  const auto objects = findObjectsOn(data.cloud, scene.tables, ObjectParams{});
  ASSERT_GE(objects.size(), 1u);
  for (const auto& o : objects) EXPECT_LT(o.bbox.sizes().maxCoeff(), 0.5);
}

struct OsdScore {
  double table_iou = 0;
  std::size_t segments = 0, matched = 0;
  std::size_t over = 0;   // true segments spread over two or more objects (each with >= 20% of it)
  std::size_t under = 0;  // objects spread over two or more true segments (>= 20% of each)
};

// The mOSD protocol for model-free methods: each label >= 10 is one ground-truth segment, matched
// when a predicted object covers it with IoU >= 0.7; labels 1..9 are the table.
OsdScore scoreOsd(const CloudData& data, const SupportSurface& table, const std::vector<ObjectCandidate>& objects) {
  std::vector<int> predicted(data.size(), 0);
  for (std::uint32_t i : table.points) predicted[i] = 1;
  for (std::size_t k = 0; k < objects.size(); ++k)
    for (std::uint32_t i : objects[k].points) predicted[i] = int(k) + 2;
  std::size_t table_both = 0, table_either = 0;
  std::map<std::uint32_t, std::map<int, std::size_t>> overlap;
  std::map<std::uint32_t, std::size_t> truth_size;
  std::map<int, std::size_t> predicted_size;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::uint32_t t = data.label[i];
    if (t == 0) continue;
    const bool true_table = t < 10, our_table = predicted[i] == 1;
    table_both += true_table && our_table;
    table_either += true_table || our_table;
    if (predicted[i] >= 2) ++predicted_size[predicted[i]];
    if (t >= 10) {
      ++truth_size[t];
      if (predicted[i] >= 2) ++overlap[t][predicted[i]];
    }
  }
  OsdScore s;
  s.table_iou = table_either ? double(table_both) / double(table_either) : 0;
  std::map<int, std::size_t> segments_in;  // per object: the true segments it holds >= 20% of
  for (const auto& [t, size] : truth_size) {
    ++s.segments;
    std::size_t parts = 0;
    bool matched = false;
    for (const auto& [k, both] : overlap[t]) {
      matched = matched || double(both) / double(size + predicted_size[k] - both) >= 0.7;
      if (double(both) >= 0.2 * double(size)) ++parts, ++segments_in[k];
    }
    s.matched += matched;
    s.over += parts >= 2;
  }
  for (const auto& [k, n] : segments_in) s.under += n >= 2;
  return s;
}

TEST(Segmentation, OsdTableTopScenes) {
  std::size_t segments = 0, matched = 0, over = 0, under = 0;
  for (const char* file : {"real/osd/learn0.pcd", "real/osd/learn5.pcd", "real/osd/learn17.pcd", "real/osd/learn20.pcd", "real/osd/learn25.pcd", "real/osd/learn28.pcd", "real/osd/learn33.pcd", "real/osd/learn40.pcd"}) {
    const CloudData data = withNormals(file);
    ASSERT_TRUE(data.fields.label) << file;
    SupportParams p;
    p.up = dominantPlaneNormal(data.cloud, 1);
    const std::vector<SupportSurface> pieces = findHorizontalPieces(data.cloud, p);
    ASSERT_FALSE(pieces.empty()) << file;
    const std::vector<SupportSurface> table = {pieces.front()};
    const OsdScore s = scoreOsd(data, table.front(), findObjectsOn(data.cloud, table, ObjectParams{}));
    EXPECT_GE(s.table_iou, 0.95) << file;
    segments += s.segments;
    matched += s.matched;
    over += s.over;
    under += s.under;
    std::printf("%s: table IoU %.3f, segments matched %zu of %zu, over-segmented %zu, under-segmented objects %zu\n", file,
                s.table_iou, s.matched, s.segments, s.over, s.under);
  }
  std::printf("segments matched %zu of %zu, over-segmented %zu, under-segmented objects %zu\n", matched, segments, over, under);
  // The floor: 24 of 26 since flat objects are found by their tops (22 before; 14
  // before touching objects were cut at concave folds).
  EXPECT_GE(double(matched) / double(segments), 0.9);
}

}  // namespace
}  // namespace kitchenmap
