// The known-object test: new views of an object in the library are recognised as that object
// after registration; other objects, and the same shape at another size, are not.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "classification/known_object.h"
#include "core/random.h"
#include "simulation/kitchenware.h"
#include "simulation/mesh_io.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

KnownObjectParams quickParams() {
  KnownObjectParams p;
  p.training_views = 10;
  p.yaw_starts = 6;
  return p;
}

// A view of `mesh` as a robot meets it: another viewpoint and noise than training used, turned
// and moved on the table.
Cloud newView(const sim::TriangleMesh& mesh, std::uint64_t seed) {
  Random random(seed, 99);
  ViewParams view;
  view.noise = 0.001;
  Cloud cloud = partialView(mesh, view, random);
  const Eigen::Affine3f t = Eigen::Translation3f(0.5f, -0.2f, 0.8f) * Eigen::AngleAxisf(float(seed), Eigen::Vector3f::UnitZ());
  for (Point& p : cloud) p.getVector3fMap() = t * p.getVector3fMap();
  return cloud;
}

sim::TriangleMesh scaled(sim::TriangleMesh mesh, double factor) {
  for (Eigen::Vector3d& v : mesh.vertices) v *= factor;
  return mesh;
}

TEST(KnownObject, TellsTheSameMugFromOthers) {
  const sim::TriangleMesh mug = sim::readMeshStanding(test::sharedData("meshes/mug/mujoco_mug_cm.obj"));
  const KnownObjectParams p = quickParams();
  const KnownObject known = learnKnownObject(mug, p);
  EXPECT_GT(known.threshold, 0);
  for (std::uint64_t seed : {101u, 202u, 303u}) {
    const ObservationTest t = testObservation(known, newView(mug, seed), p);
    EXPECT_TRUE(t.same_object) << "seed " << seed << " score " << t.score << " threshold " << t.threshold;
    EXPECT_GT(t.matched_share, 0.9);
  }
  Random random(5, 0);
  const sim::TriangleMesh others[] = {scaled(mug, 1.15), sim::makeKitchenware("bowl", random), sim::makeKitchenware("can", random),
                                      sim::readMeshStanding(test::sharedData("meshes/can/005_tomato_soup_can.obj"))};
  for (const sim::TriangleMesh& other : others) {
    const ObservationTest t = testObservation(known, newView(other, 404), p);
    EXPECT_FALSE(t.same_object) << "score " << t.score << " threshold " << t.threshold;
  }
}

}  // namespace
}  // namespace kitchenmap
