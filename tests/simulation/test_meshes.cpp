// Meshes: reading every file format, the shared meshes standing upright, and the procedural
// kitchenware.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"
#include "simulation/kitchenware.h"
#include "simulation/mesh.h"
#include "simulation/mesh_io.h"
#include "simulation/mesh_surface.h"
#include "tests/support/test_support.h"

namespace kitchenmap::sim {
namespace {

double area(const TriangleMesh& mesh) { return makeMeshSurface(mesh, "mesh")->area(); }

TEST(MeshFiles, EveryFormatGivesTheSameTriangles) {
  test::ScratchDir dir;
  // A unit square as one quad with v/vt/vn indices, and the same as OFF, ascii STL and PLY.
  test::writeText(dir.file("quad.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\n");
  test::writeText(dir.file("quad.off"), "OFF\n# a square\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  test::writeText(dir.file("quad.stl"),
                  "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"
                  "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid q\n");
  test::writeText(dir.file("quad.ply"), "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  for (const char* name : {"quad.obj", "quad.off", "quad.stl", "quad.ply"}) {
    const TriangleMesh m = readMesh(dir.file(name));
    EXPECT_EQ(m.faces.size(), 2u) << name;
    EXPECT_NEAR(area(m), 1.0, 1e-9) << name;
  }
  // Written as binary PLY and read back.
  Random random(1, 0);
  const TriangleMesh bowl = makeKitchenware("bowl", random);
  writePlyMesh(dir.file("bowl.ply"), bowl);
  EXPECT_NEAR(area(readMesh(dir.file("bowl.ply"))), area(bowl), 1e-6);
  test::writeText(dir.file("broken.obj"), "v 0 0 0\nf 1 2 3\n");
  EXPECT_THROW(readMesh(dir.file("broken.obj")), InputError);
}

TEST(MeshFiles, TheSharedMeshesStandUprightInMetres) {
  // The bowl has quads; the mug is in centimetres.
  const TriangleMesh bowl = readMeshStanding(test::sharedData("meshes/bowl/evo_bowl.obj"));
  const TriangleMesh mug = readMeshStanding(test::sharedData("meshes/mug/mujoco_mug_cm.obj"));
  for (const auto* m : {&bowl, &mug}) {
    const Eigen::AlignedBox3d box = bounds(*m);
    EXPECT_NEAR(box.min().z(), 0, 1e-9);
    EXPECT_LT(box.sizes().maxCoeff(), 0.4);
    EXPECT_GT(box.sizes().maxCoeff(), 0.05);
  }
}

TEST(ProceduralMeshes, StandOnTheTableAtKitchenwareSizes) {
  for (const std::string& cls : defaultClasses())
    for (std::uint64_t k = 0; k < 10; ++k) {
      Random random(3, k);
      const TriangleMesh m = makeKitchenware(cls, random);
      const Eigen::AlignedBox3d box = bounds(m);
      EXPECT_NEAR(box.min().z(), 0, 1e-9) << cls;
      EXPECT_GT(box.sizes().maxCoeff(), 0.04) << cls;
      EXPECT_LT(box.sizes().maxCoeff(), 0.40) << cls;
      EXPECT_GT(area(m), 0.001) << cls;
    }
  Random random(1, 0);
  EXPECT_THROW(makeKitchenware("teapot", random), InputError);
}

}  // namespace
}  // namespace kitchenmap::sim
