// The kitchen simulator and the map scorer: determinism, labels that lie on their parts, noise as
// configured, kitchens as the issue describes them, and the scorer on hand-made maps.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/cloud_io.h"
#include "core/pose_json.h"
#include "simulation/evaluate.h"
#include "simulation/simulated_session.h"
#include "tests/support/test_support.h"

namespace kitchenmap::sim {
namespace {

SensorParams smallCamera() {
  SensorParams p;
  p.columns = 160;
  p.rows = 120;
  return p;
}

SensorParams noiseless(SensorParams p) {
  p.noise_base = p.noise_quadratic = 0;
  p.mixed_pixel_probability = p.sparse_outliers = p.dark_dropout = 0;
  p.outlier_clusters = 0;
  return p;
}

TEST(Kitchen, FrontsTablesAndObjectsAreAsRealKitchensHaveThem) {
  for (std::uint64_t seed : {1, 2, 3}) {
    KitchenParams params;
    params.seed = seed;
    const Kitchen k = buildKitchen(params);
    int doors = 0;
    for (const Front& f : k.fronts) {
      const double w = (f.corners[1] - f.corners[0]).norm(), h = (f.corners[3] - f.corners[0]).norm();
      if (f.cls == "drawer") {
        EXPECT_GE(h, 0.12);
        EXPECT_LE(h, 0.40);
        EXPECT_GE(w, 0.30);
        EXPECT_LE(w, 1.20);
      } else {
        ++doors;
        EXPECT_GE(std::min(w, h), 0.30);
        EXPECT_LE(std::max(w, h), 1.50);
      }
      EXPECT_TRUE(f.handle.has_value());
    }
    EXPECT_GT(doors, 0) << seed;
    int tables = 0;
    for (const Surface& s : k.surfaces)
      if (s.kind == "table") {
        ++tables;
        EXPECT_GE(s.height, 0.6);
        EXPECT_LE(s.height, 1.0);
      }
    EXPECT_EQ(tables, 1);
    EXPECT_GE(k.objects.size(), 3u);
    EXPECT_LE(k.objects.size(), 8u);
  }
}

TEST(Kitchen, FrontsAreSeparatedByGaps) {
  const Kitchen k = buildKitchen(KitchenParams{});
  for (std::size_t a = 0; a < k.fronts.size(); ++a)
    for (std::size_t b = a + 1; b < k.fronts.size(); ++b) {
      const auto& fa = k.fronts[a].corners;
      const auto& fb = k.fronts[b].corners;
      if (std::abs(fa[0].y() - fb[0].y()) > 1e-9) continue;  // base and wall rows
      const double gap_x = std::max(fb[0].x() - fa[1].x(), fa[0].x() - fb[1].x());
      const double gap_z = std::max(fb[0].z() - fa[3].z(), fa[0].z() - fb[3].z());
      const double gap = std::max(gap_x, gap_z);
      EXPECT_GE(gap, 0.002 - 1e-9) << a << " " << b;
    }
}

TEST(Simulation, SameSeedSameBytes) {
  test::ScratchDir a, b;
  SimulationParams p;
  p.sensor = smallCamera();
  p.views = 3;
  simulateSession(p, a.path());
  simulateSession(p, b.path());
  for (const char* f : {"scan_000.pcd", "scan_002.pcd", "scan_001.labels", "ground_truth.json", "session.json"})
    EXPECT_EQ(test::readText(a.file(f)), test::readText(b.file(f))) << f;
  p.seed = 2;
  p.kitchen.seed = 2;
  test::ScratchDir c;
  simulateSession(p, c.path());
  EXPECT_NE(test::readText(a.file("scan_000.pcd")), test::readText(c.file("scan_000.pcd")));
}

TEST(Simulation, APointLabelledAsAFrontLiesOnThatFront) {
  const Kitchen k = buildKitchen(KitchenParams{});
  const Raycaster caster(k.mesh);
  const Eigen::Isometry3d pose = sensorPath(k, 3, 1)[1];
  const SimulatedView view = simulateView(caster, k, pose, noiseless(smallCamera()), 1, 0);
  std::size_t checked = 0;
  for (const Front& f : k.fronts) {
    for (std::size_t i = 0; i < view.cloud.size(); ++i) {
      if (view.labels[i] != f.part) continue;
      const Eigen::Vector3d p = pose * view.cloud[i].getVector3fMap().cast<double>();
      // On the panel: within its rectangle, between its outer face and 19 mm behind (its edges).
      EXPECT_GE(p.x(), f.corners[0].x() - 1e-3);
      EXPECT_LE(p.x(), f.corners[1].x() + 1e-3);
      EXPECT_GE(p.z(), f.corners[0].z() - 1e-3);
      EXPECT_LE(p.z(), f.corners[3].z() + 1e-3);
      EXPECT_GE(p.y(), f.corners[0].y() - 1e-3);
      EXPECT_LE(p.y(), f.corners[0].y() + 0.02);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500u);
}

TEST(Simulation, RangeNoiseHasTheConfiguredSpread) {
  const Kitchen k = buildKitchen(KitchenParams{});
  const Raycaster caster(k.mesh);
  const Eigen::Isometry3d pose = sensorPath(k, 3, 1)[1];
  const SensorParams clean = noiseless(smallCamera());
  SensorParams noisy = clean;
  noisy.noise_base = 0.002;
  noisy.noise_quadratic = 0.003;
  const SimulatedView a = simulateView(caster, k, pose, clean, 1, 0), b = simulateView(caster, k, pose, noisy, 1, 0);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  double sum_sq = 0;
  for (std::size_t i = 0; i < a.cloud.size(); ++i) {
    const double r = a.cloud[i].getVector3fMap().norm();
    const double z = (b.cloud[i].getVector3fMap().norm() - r) / (noisy.noise_base + noisy.noise_quadratic * r * r);
    sum_sq += z * z;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / double(a.cloud.size())), 1.0, 0.03);
}

TEST(Simulation, OpenFrontsMoveAndThePathOverlaps) {
  KitchenParams params;
  const Kitchen closed = buildKitchen(params);
  params.open_fronts = {0};
  const Kitchen open = buildKitchen(params);
  ASSERT_EQ(closed.fronts.size(), open.fronts.size());
  EXPECT_TRUE(open.fronts[0].open);
  const auto path = sensorPath(closed, 3, 1);
  for (const Eigen::Isometry3d& p : path) {
    EXPECT_GE(p.translation().z(), 1.2);
    EXPECT_LE(p.translation().z(), 1.6);
  }
  // Consecutive views look at the same stretch of cabinets: their optical axes hit the front
  // plane closer than half the view's footprint there.
  for (std::size_t i = 1; i < path.size(); ++i) {
    auto hit = [&](const Eigen::Isometry3d& p) -> Eigen::Vector3d {
      const Eigen::Vector3d o = p.translation(), d = p.linear().col(2);
      return o + d * ((closed.cabinet_front_y - o.y()) / d.y());
    };
    const double footprint = 2 * std::tan(29 * M_PI / 180) * (closed.cabinet_front_y - path[i].translation().y());
    EXPECT_LT((hit(path[i]) - hit(path[i - 1])).norm(), footprint / 2);
  }
}

// A section-2 map made from the ground truth itself.
nlohmann::json perfectMap(const nlohmann::json& truth) {
  nlohmann::json furniture = nlohmann::json::array(), objects = nlohmann::json::array(), scans = nlohmann::json::array();
  for (const auto& f : truth["fronts"])
    furniture.push_back({{"class", f["class"]}, {"front", {{"corners", f["corners"]}, {"normal", f["normal"]}}},
                         {"articulation", f["articulation"]}});
  for (const auto& t : truth["tables"])
    furniture.push_back({{"class", "table"}, {"kind", t["kind"]}, {"height", t["height"]}, {"polygon", t["polygon"]}});
  for (const auto& o : truth["objects"]) objects.push_back({{"class", o["class"]}, {"centroid", o["centroid"]}});
  for (const auto& s : truth["scans"]) scans.push_back({{"file", s["file"]}, {"pose", s["pose"]}, {"status", "ok"}});
  return {{"frame", "world"}, {"furniture", furniture}, {"objects", objects}, {"scans", scans}};
}

nlohmann::json movedMap(nlohmann::json map, const Eigen::Isometry3d& t) {
  auto move = [&](nlohmann::json& p) {
    const Eigen::Vector3d q = t * Eigen::Vector3d(p[0], p[1], p[2]);
    p = {q.x(), q.y(), q.z()};
  };
  for (auto& f : map["furniture"]) {
    if (f.contains("front")) {
      for (auto& c : f["front"]["corners"]) move(c);
      const Eigen::Vector3d n = t.linear() * Eigen::Vector3d(f["front"]["normal"][0], f["front"]["normal"][1], f["front"]["normal"][2]);
      f["front"]["normal"] = {n.x(), n.y(), n.z()};
    }
    if (f.contains("polygon"))
      for (auto& c : f["polygon"]) move(c);
  }
  for (auto& o : map["objects"]) move(o["centroid"]);
  for (auto& s : map["scans"]) s["pose"] = poseToJson(t * poseFromJson(s["pose"], "test"));
  map["frame"] = "scan_0";
  return map;
}

nlohmann::json simulatedTruth() {
  const Kitchen k = buildKitchen(KitchenParams{});
  const auto poses = sensorPath(k, 3, 1);
  return groundTruthJson(k, {"scan_000.pcd", "scan_001.pcd", "scan_002.pcd"}, poses, {"closed", "closed", "closed"});
}

TEST(Evaluate, APerfectMapScoresOne) {
  const nlohmann::json truth = simulatedTruth();
  const nlohmann::json s = evaluateMap(truth, perfectMap(truth), "map");
  EXPECT_DOUBLE_EQ(s["score"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["articulation_accuracy"].get<double>(), 1.0);
  EXPECT_NEAR(s["corner_error"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(s["table_height_error"].get<double>(), 0.0, 1e-12);
  ASSERT_EQ(s["scans"].size(), 3u);
  EXPECT_NEAR(s["scans"][2]["rotation_deg"].get<double>(), 0.0, 1e-6);
}

TEST(Evaluate, AnEmptyMapScoresZero) {
  const nlohmann::json empty = {{"frame", "world"}, {"furniture", nlohmann::json::array()}};
  const nlohmann::json s = evaluateMap(simulatedTruth(), empty, "map");
  EXPECT_DOUBLE_EQ(s["score"].get<double>(), 0.0);
  EXPECT_EQ(s["fronts_matched"], 0);
}

TEST(Evaluate, AMovedMapScoresOneAfterAlignment) {
  const nlohmann::json truth = simulatedTruth();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(1.5, -2, 0.3);
  nlohmann::json moved = movedMap(perfectMap(truth), t);
  // With its scans the map is anchored on its first scan; without them, on its fronts.
  nlohmann::json s = evaluateMap(truth, moved, "map");
  EXPECT_TRUE(s["aligned_from_first_scan"].get<bool>());
  EXPECT_NEAR(s["score"].get<double>(), 1.0, 1e-9);
  EXPECT_LT(s["corner_error"].get<double>(), 1e-6);
  EXPECT_LT(s["scans"][1]["translation_mm"].get<double>(), 1e-3);
  moved["scans"] = nlohmann::json::array();
  s = evaluateMap(truth, moved, "map");
  EXPECT_TRUE(s["aligned_from_fronts"].get<bool>());
  EXPECT_NEAR(s["score"].get<double>(), 1.0, 1e-9);
  EXPECT_LT(s["corner_error"].get<double>(), 1e-6);
}

TEST(Evaluate, AShiftedFrontStopsMatching) {
  const nlohmann::json truth = simulatedTruth();
  nlohmann::json map = perfectMap(truth);
  for (auto& c : map["furniture"][0]["front"]["corners"]) c[0] = c[0].get<double>() + 10.0;  // 10 m away
  const nlohmann::json s = evaluateMap(truth, map, "map");
  EXPECT_EQ(s["fronts_matched"].get<std::size_t>() + 1, s["fronts_true"].get<std::size_t>());
  EXPECT_LT(s["front_recall"].get<double>(), 1.0);
}

TEST(Evaluate, EachTrueObjectTellsWhatItWasMappedAs) {
  const nlohmann::json truth = simulatedTruth();
  ASSERT_GE(truth["objects"].size(), 2u);
  nlohmann::json map = perfectMap(truth);
  const std::string other = truth["objects"][1]["class"] == "mug" ? "bowl" : "mug";
  map["objects"][1]["class"] = other;
  map["objects"].erase(0);
  const nlohmann::json s = evaluateMap(truth, map, "map");
  ASSERT_EQ(s["objects"].size(), truth["objects"].size());
  EXPECT_TRUE(s["objects"][0]["mapped_class"].is_null());
  EXPECT_EQ(s["objects"][0]["class"], truth["objects"][0]["class"]);
  EXPECT_EQ(s["objects"][1]["mapped_class"], other);
  EXPECT_LT(s["objects"][1]["distance"].get<double>(), 1e-6);
  EXPECT_DOUBLE_EQ(s["object_class_accuracy"].get<double>(), 1.0 - 1.0 / double(truth["objects"].size() - 1));
}

// Recall counts the objects the scans hit at least min_object_points times, as it counts the
// fronts they saw: a mug behind a bottle in every view is no miss; a seen one is.
TEST(Evaluate, AnObjectTheScansDidNotSeeIsNoMiss) {
  nlohmann::json truth = simulatedTruth();
  ASSERT_GE(truth["objects"].size(), 2u);
  for (auto& o : truth["objects"]) o["seen_points"] = 1000;
  truth["objects"][0]["seen_points"] = 20;
  nlohmann::json map = perfectMap(truth);
  map["objects"].erase(0);
  nlohmann::json s = evaluateMap(truth, map, "map");
  EXPECT_EQ(s["objects_seen"].get<std::size_t>(), truth["objects"].size() - 1);
  EXPECT_DOUBLE_EQ(s["object_recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["object_precision"].get<double>(), 1.0);
  map["objects"].push_back({{"class", "mug"}, {"centroid", {10, 10, 10}}});
  s = evaluateMap(truth, map, "map");
  EXPECT_DOUBLE_EQ(s["object_precision"].get<double>(), 1.0 - 1.0 / double(map["objects"].size()));
  map["objects"].erase(map["objects"].size() - 1);
  map["objects"].erase(0);
  s = evaluateMap(truth, map, "map");
  EXPECT_DOUBLE_EQ(s["object_recall"].get<double>(), 1.0 - 1.0 / double(truth["objects"].size() - 1));
}

}  // namespace
}  // namespace kitchenmap::sim
