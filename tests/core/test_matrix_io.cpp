// 4x4 transform files: exact round trip, and rejection of what is not a rigid transform.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/errors.h"
#include "core/matrix_io.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(MatrixIo, RoundTripIsExact) {
  test::ScratchDir d;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.1, -2.5, 1e-7);
  writeTransformFile(d.file("t.txt"), t.matrix());
  EXPECT_EQ(readTransformFile(d.file("t.txt")), t.matrix());
}

TEST(MatrixIo, RejectsMalformedAndNonRigid) {
  test::ScratchDir d;
  test::writeText(d.file("short.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 0\n");
  EXPECT_THROW(readTransformFile(d.file("short.txt")), InputError);
  test::writeText(d.file("scaled.txt"), "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  EXPECT_THROW(readTransformFile(d.file("scaled.txt")), InputError);
  test::writeText(d.file("word.txt"), "1 0 0 0\n0 1 0 x\n0 0 1 0\n0 0 0 1\n");
  EXPECT_THROW(readTransformFile(d.file("word.txt")), InputError);
  EXPECT_THROW(readTransformFile(d.file("missing.txt")), InputError);
}

}  // namespace
}  // namespace kitchenmap
