// Objects on a table: open vessels stay whole (their inside meets the rim concavely) and objects
// standing apart stay apart, seen as a sensor sees them.
#include <algorithm>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "classification/procedural_meshes.h"
#include "core/normals.h"
#include "core/random.h"
#include "segmentation/tabletop_objects.h"
#include "simulation/raycaster.h"

namespace kitchenmap {
namespace {

TEST(TabletopObjects, ABowlAMugAndABoxOnATableAreThreeObjects) {
  Random random(11, 0);
  sim::TriangleMesh scene;
  // A 60 x 60 cm table top at 0.75 m and three objects 20 cm apart on it.
  scene.append(sim::makeBox({0.6, 0.6, 0.02}), Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.74)), 0);
  const char* classes[] = {"bowl", "mug", "box"};
  for (int k = 0; k < 3; ++k)
    scene.append(makeKitchenware(classes[k], random), Eigen::Isometry3d(Eigen::Translation3d(-0.2 + 0.2 * k, 0, 0.75)), k + 1);
  // A sensor 1 m in front and 0.7 m above the table, rays about 1.3 mm apart at the objects, 1 mm noise.
  const Eigen::Vector3d eye(0, -1.0, 1.45), target(0, 0, 0.8);
  const Eigen::Vector3d forward = (target - eye).normalized(), right = forward.cross(Eigen::Vector3d::UnitZ()).normalized(),
                        down = forward.cross(right);
  const double angle = 0.0012;  // radians between rays
  const sim::Raycaster caster(scene);
  Cloud cloud;
  for (int j = -250; j <= 250; ++j)
    for (int i = -350; i <= 350; ++i) {
      const Eigen::Vector3d ray = (forward + right * (i * angle) + down * (j * angle)).normalized();
      const auto hit = caster.cast(eye, ray, 3.0);
      if (!hit) continue;
      Point q;
      q.getVector3fMap() = (eye + (hit->range + 0.001 * random.gaussian()) * ray).cast<float>();
      cloud.push_back(q);
    }
  NormalParams normals;
  normals.radius = 0.01;
  normals.viewpoint = eye.cast<float>();
  estimateNormals(cloud, normals);
  SupportSurface table;
  table.plane = Eigen::Vector4d(0, 0, 1, -0.75);
  table.polygon = {{-0.3, -0.3, 0.75}, {0.3, -0.3, 0.75}, {0.3, 0.3, 0.75}, {-0.3, 0.3, 0.75}};
  const std::vector<ObjectCandidate> objects = findObjectsOn(cloud, {table}, ObjectParams{});
  ASSERT_EQ(objects.size(), 3u);
  std::vector<double> x;
  for (const ObjectCandidate& o : objects) {
    EXPECT_NEAR(o.centroid.y(), 0, 0.06);
    x.push_back(o.centroid.x());
  }
  std::sort(x.begin(), x.end());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[k], -0.2 + 0.2 * k, 0.06);
}

}  // namespace
}  // namespace kitchenmap
