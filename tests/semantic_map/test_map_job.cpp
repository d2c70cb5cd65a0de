#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/pose_json.h"
#include "core/session.h"
#include "semantic_map/map_job.h"
#include "simulation/simulated_session.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(MapJob, WithoutPosesTheMapIsLevelledOnTheFloor) {
  // Two camera views, poses hidden: the map frame is scan 0's turned so that the ground's normal
  // is +z. The camera looks 28 degrees down, so the sensor's -y is far from up. Fitted once
  // among the pieces up to 45 degrees off it, the floor came out 6.2 degrees off (6.1 with the
  // earlier single fit up to 30 degrees), fitted again from there 1.0 degree; fitted until it
  // settles, 0.13 degrees.
  test::ScratchDir dir;
  sim::SimulationParams simulation;
  simulation.kitchen.seed = simulation.seed = 1;
  simulation.sensor.columns = 320;
  simulation.sensor.rows = 240;
  simulation.views = 2;
  simulation.hide_poses = true;
  sim::simulateSession(simulation, dir.path());
  const nlohmann::json truth = nlohmann::json::parse(test::readText(dir.file("ground_truth.json")));
  const MapResult r = buildMap(readSession(dir.path()), MapParams{}, nlohmann::json::object(), "levelled");
  ASSERT_EQ(r.map["frame"], "scan_0_levelled");
  const Eigen::Isometry3d in_map = r.merged.scans[0].pose, in_world = poseFromJson(truth["scans"][0]["pose"], "truth");
  const Eigen::Vector3d true_up = (in_map.linear() * in_world.linear().transpose()).col(2);
  EXPECT_LT(std::acos(std::min(1.0, true_up.z())) * 180 / M_PI, 0.5);
  EXPECT_NEAR(in_map.translation().z(), in_world.translation().z(), 0.01);  // the sensor's height above the floor
}

}  // namespace
}  // namespace kitchenmap
