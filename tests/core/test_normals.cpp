// Normals and curvature against PCL's NormalEstimation and against known geometry.
#include <gtest/gtest.h>

#include <cmath>

#include <pcl/features/normal_3d.h>

#include "core/cloud_io.h"
#include "core/normals.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(Normals, PlaneHasItsNormalAndNoCurvature) {
  Cloud c = test::planeGrid(20, 0.01f);
  NormalParams params;
  params.neighbours = 9;
  params.viewpoint = Eigen::Vector3f(0, 0, 5);
  estimateNormals(c, params);
  for (const Point& p : c) {
    EXPECT_NEAR(p.normal_z, 1.0f, 1e-5f);
    EXPECT_NEAR(p.curvature, 0.0f, 1e-6f);
  }
}

TEST(Normals, FaceTheViewpoint) {
  Cloud c = test::planeGrid(10, 0.01f);
  NormalParams params;
  params.viewpoint = Eigen::Vector3f(0, 0, -2);
  estimateNormals(c, params);
  for (const Point& p : c) EXPECT_NEAR(p.normal_z, -1.0f, 1e-5f);
}

TEST(Normals, SphereNormalsAreRadialWithCurvature) {
  Cloud c;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 120; ++j) {
      const double theta = M_PI * (i + 0.5) / 60, phi = 2 * M_PI * j / 120;
      Point p;
      p.getVector3fMap() = Eigen::Vector3f(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)) * 0.5f;
      c.push_back(p);
    }
  NormalParams params;
  params.radius = 0.06;
  estimateNormals(c, params);  // viewpoint at the centre: normals point inwards
  for (const Point& p : c) {
    EXPECT_GT(p.getNormalVector3fMap().dot(-p.getVector3fMap().normalized()), 0.995f);
    EXPECT_GT(p.curvature, 1e-4f);
  }
}

TEST(Normals, AgreeWithPclOnTheBunny) {
  const CloudData d = readCloud(test::sharedData("registration/bunny/bun000.ply"));
  Cloud ours = d.cloud;
  NormalParams params;
  params.neighbours = 20;
  estimateNormals(ours, params);
  pcl::NormalEstimation<Point, pcl::Normal> pcl_normals;
  pcl_normals.setInputCloud(d.cloud.makeShared());
  pcl_normals.setKSearch(20);
  pcl::PointCloud<pcl::Normal> theirs;
  pcl_normals.compute(theirs);
  double angle_sum = 0, curvature_diff = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const float dot = std::abs(ours[i].getNormalVector3fMap().dot(theirs[i].getNormalVector3fMap()));
    angle_sum += std::acos(std::min(1.0f, dot)) * 180.0 / M_PI;
    curvature_diff += std::abs(ours[i].curvature - theirs[i].curvature);
  }
  EXPECT_LT(angle_sum / double(ours.size()), 0.1);
  EXPECT_LT(curvature_diff / double(ours.size()), 1e-4);
}

}  // namespace
}  // namespace kitchenmap
