// Line segments on known edges, and fronts with their motion on a simulated kitchen scored by the
// simulator's own scorer against its ground truth.
#include <gtest/gtest.h>

#include "core/session.h"
#include "registration/merge.h"
#include "semantic_map/map_document.h"
#include "simulation/evaluate.h"
#include "simulation/simulated_session.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(LineSegments, TheBorderOfARectangleAndASparseGapGiveTwoPerpendicularFamilies) {
  std::vector<Eigen::Vector2d> border, gap;
  for (int i = 0; i <= 80; ++i) border.emplace_back(0.01 * i, 0.0), border.emplace_back(0.01 * i, 0.5);
  for (int j = 1; j < 50; ++j) border.emplace_back(0.0, 0.01 * j), border.emplace_back(0.8, 0.01 * j);
  for (int j = 0; j < 8; ++j) gap.emplace_back(0.4, 0.03 + 0.065 * j);  // seen every 6.5 cm only
  std::vector<Segment2> segments = fitSegments(border, std::vector<double>(border.size(), 1.0), LineParams{});
  const std::vector<Segment2> sparse = fitSegments(gap, std::vector<double>(gap.size(), 1.0), sparseLines());
  ASSERT_EQ(sparse.size(), 1u);
  segments.insert(segments.end(), sparse.begin(), sparse.end());
  const std::vector<LineFamily> families = groupIntoLines(segments, LineParams{});
  ASSERT_EQ(families.size(), 2u);
  EXPECT_LT(std::abs(families[0].direction.dot(families[1].direction)), std::sin(1 * M_PI / 180));
  for (const LineFamily& f : families) {
    const bool vertical = std::abs(f.direction.y()) > 0.99;
    ASSERT_EQ(f.lines.size(), vertical ? 3u : 2u);
    const Line2& outer = f.lines.front();
    const double from = 0.0, to = vertical ? 0.5 : 0.8;
    const double sign = (vertical ? f.direction.y() : f.direction.x()) > 0 ? 1 : -1;
    EXPECT_GT(sign > 0 ? outer.coverage(from, to) : outer.coverage(-to, -from), 0.9);
  }
}

struct SimulatedModel {
  nlohmann::json truth;
  MergeResult merged;
};

SimulatedModel laserKitchen(const test::ScratchDir& dir) {
  sim::SimulationParams p;
  p.sensor = sim::laserSensor();
  p.views = 8;
  p.seed = p.kitchen.seed = 3;
  p.kitchen.open_fronts = {0, 1, 2, 5};
  sim::simulateSession(p, dir.path());
  MergeParams merge;
  merge.trust_poses = true;
  return {nlohmann::json::parse(test::readText(dir.file("ground_truth.json"))), mergeSession(readSession(dir.path()), merge)};
}

TEST(Fronts, ASimulatedKitchenRowIsFoundWithHowItsFrontsOpen) {
  test::ScratchDir dir;
  const SimulatedModel s = laserKitchen(dir);
  ASSERT_TRUE(s.merged.open_model.has_value());
  const EnvironmentModel m = modelEnvironment(s.merged.model.cloud, EnvironmentParams{}, &s.merged.open_model->cloud);
  const nlohmann::json scores = sim::evaluateMap(s.truth, environmentDocument(m, {}), "segments");
  EXPECT_GE(scores["front_recall"].get<double>(), 0.9) << scores.dump();
  EXPECT_GE(scores["front_precision"].get<double>(), 0.75) << scores.dump();
  EXPECT_GE(scores["door_drawer_accuracy"].get<double>(), 0.95) << scores.dump();
  EXPECT_LT(scores["corner_error"].get<double>(), 0.05) << scores.dump();
  EXPECT_EQ(scores["opened_matched"].get<int>(), 4) << scores.dump();
  EXPECT_EQ(scores["opened_articulation_accuracy"].get<double>(), 1.0) << scores.dump();
  EXPECT_LT(scores["table_height_error"].get<double>(), 0.01) << scores.dump();
  // The carcasses stand 58 cm deep plus the 19 mm fronts against the back wall.
  for (const DetectedFront& f : m.fronts) {
    if (f.depth && f.corners[0].z() < 1.0) {
      EXPECT_NEAR(*f.depth, 0.599, 0.02);
    }
  }
  // The opened doors turned by about the simulator's 70 degrees, the drawers came out about 30 cm.
  for (const Articulation& a : m.articulations) {
    if (!a.observed) continue;
    if (a.type == "revolute") {
      EXPECT_NEAR(a.opening, 70 * M_PI / 180, 10 * M_PI / 180);
    }
    if (a.type == "prismatic") {
      EXPECT_NEAR(a.opening, 0.30, 0.04);
    }
  }
}

}  // namespace
}  // namespace kitchenmap
