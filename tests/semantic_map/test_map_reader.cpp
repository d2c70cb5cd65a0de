// The semantic map's contract: a map the job writes reads back unchanged, and malformed maps are
// rejected with an error that says where.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "semantic_map/map_document.h"
#include "semantic_map/map_reader.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

// A small environment: one table, one drawer with its motion, an obstacle, one object on the table.
nlohmann::json smallMap() {
  EnvironmentModel m;
  m.ground = Eigen::Vector4d(0, 0, 1, 0);
  SupportSurface table;
  table.plane = Eigen::Vector4d(0, 0, 1, -0.75);
  table.height = 0.75;
  table.polygon = {{0, 0, 0.75}, {1, 0, 0.75}, {1, 1, 0.75}, {0, 1, 0.75}};
  m.tables.push_back(table);
  DetectedFront drawer;
  drawer.corners = {Eigen::Vector3d(2, 0, 0.7), Eigen::Vector3d(2.6, 0, 0.7), Eigen::Vector3d(2.6, 0, 0.88), Eigen::Vector3d(2, 0, 0.88)};
  drawer.normal = -Eigen::Vector3d::UnitY();
  drawer.cls = "drawer";
  m.fronts.push_back(drawer);
  m.articulations.push_back(impliedArticulation(drawer, ArticulationParams{}));
  Obstacle chair;
  chair.pose.translation() = Eigen::Vector3d(1.5, 1.5, 0.45);
  chair.dimensions = Eigen::Vector3d(0.45, 0.9, 0.4);
  chair.bbox = Eigen::AlignedBox3d(Eigen::Vector3d(1.3, 1.3, 0), Eigen::Vector3d(1.7, 1.7, 0.9));
  m.obstacles.push_back(chair);
  ObjectCandidate cup;
  cup.centroid = Eigen::Vector3d(0.5, 0.5, 0.8);
  cup.bbox = Eigen::AlignedBox3d(Eigen::Vector3d(0.46, 0.46, 0.75), Eigen::Vector3d(0.54, 0.54, 0.85));
  m.objects.push_back(cup);
  m.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(3, 2, 2));
  return environmentDocument(m, {"session", 1, {{"a", 1}}});
}

TEST(MapReader, AWrittenMapReadsBackUnchanged) {
  test::ScratchDir dir;
  const nlohmann::json map = smallMap();
  test::writeText(dir.file("semantic_map.json"), map.dump(2));
  EXPECT_EQ(readSemanticMap(dir.file("semantic_map.json")), map);
}

TEST(MapReader, MalformedMapsAreRejectedSayingWhere) {
  const auto rejects = [](nlohmann::json map, const std::string& where) {
    try {
      checkSemanticMap(map, "m.json");
      ADD_FAILURE() << "accepted: " << where;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
    }
  };
  nlohmann::json m = smallMap();
  m["format"] = "other";
  rejects(m, "format");
  m = smallMap();
  m["furniture"][1]["front"]["corners"].erase(0);
  rejects(m, "furniture[1].front.corners");
  m = smallMap();
  m["furniture"][1]["articulation"]["type"] = "sliding";
  rejects(m, "furniture[1].articulation.type");
  m = smallMap();
  m["objects"][0]["on"] = "f9";
  rejects(m, "objects[0].on");
  m = smallMap();
  m["furniture"][0].erase("polygon");
  rejects(m, "furniture[0].polygon");
  m = smallMap();
  m["furniture"][2].erase("dimensions");
  rejects(m, "furniture[2].dimensions");
  m = smallMap();
  m["objects"][0]["confidence"] = 2.0;
  rejects(m, "objects[0].confidence");
}

}  // namespace
}  // namespace kitchenmap
