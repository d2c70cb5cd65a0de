// Projection onto local planes against known geometry: a plane thickened by noise along its
// normal, a sphere (which a plane projection shrinks by the depth of the neighbours' centroid), and
// points without normals.
#include <gtest/gtest.h>

#include <cmath>

#include "core/knn.h"
#include "core/normals.h"
#include "core/plane_projection.h"
#include "core/random.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

double rmsHeight(const Cloud& c) {
  double sum = 0;
  for (const Point& p : c) sum += double(p.z) * p.z;
  return std::sqrt(sum / double(c.size()));
}

Cloud noisyPlane(double sigma) {
  Cloud c = test::planeGrid(60, 0.01f);
  Random random(7, 0);
  for (Point& p : c) p.z = float(sigma * random.gaussian());
  NormalParams normals;
  normals.neighbours = 15;
  normals.viewpoint = Eigen::Vector3f(0.3f, 0.3f, 2);
  estimateNormals(c, normals);
  return c;
}

TEST(PlaneProjection, ThinsANoisyPlaneAndKeepsItWhereItWas) {
  Cloud c = noisyPlane(0.005);
  const Cloud before = c;
  PlaneProjectionParams params;
  params.passes = 3;
  projectOntoLocalPlanes(c, params);
  EXPECT_LT(rmsHeight(c), 0.35 * rmsHeight(before));
  double mean = 0, slide = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    mean += c[i].z;
    slide = std::max(slide, double((c[i].getVector3fMap() - before[i].getVector3fMap()).head<2>().norm()));
  }
  EXPECT_NEAR(mean / double(c.size()), 0.0, 5e-4);
  EXPECT_LT(slide, 0.01);  // along the normal only: the noisy normals tilt the motion a little
}

TEST(PlaneProjection, MorePassesThinMore) {
  Cloud one = noisyPlane(0.005), three = one;
  PlaneProjectionParams params;
  projectOntoLocalPlanes(one, params);
  params.passes = 3;
  projectOntoLocalPlanes(three, params);
  EXPECT_LT(rmsHeight(three), rmsHeight(one));
}

TEST(PlaneProjection, ASphereShrinksByItsNeighbourhoodsMeanDepthBelowTheTangentPlane) {
  constexpr double kRadius = 0.2;
  Cloud c;  // an even Fibonacci lattice: no pole where the neighbours crowd onto a ring
  constexpr int kPoints = 7200;
  for (int i = 0; i < kPoints; ++i) {
    const double z = 1 - (2 * i + 1.0) / kPoints, ring = std::sqrt(1 - z * z), phi = i * M_PI * (3 - std::sqrt(5.0));
    Point p;
    p.getVector3fMap() = (kRadius * Eigen::Vector3d(ring * std::cos(phi), ring * std::sin(phi), z)).cast<float>();
    c.push_back(p);
  }
  NormalParams normals;
  normals.neighbours = 15;
  estimateNormals(c, normals);
  // A neighbour at chord d lies d^2 / 2R below the tangent plane, so the plane through the
  // neighbours' centroid lies the mean of that below the surface.
  const KnnIndex index(c);
  std::vector<double> depth(c.size());
  std::vector<std::uint32_t> idx;
  std::vector<float> d2;
  for (std::size_t i = 0; i < c.size(); ++i) {
    index.nearest(c[i].getVector3fMap(), 15, idx, d2);
    double sum = 0;
    for (float d : d2) sum += d;
    depth[i] = sum / double(d2.size()) / (2 * kRadius);
  }
  projectOntoLocalPlanes(c, PlaneProjectionParams{});
  for (std::size_t i = 0; i < c.size(); ++i)
    EXPECT_NEAR(kRadius - c[i].getVector3fMap().norm(), depth[i], 0.1 * depth[i] + 1e-5);
}

TEST(PlaneProjection, LeavesPointsWithoutANormal) {
  Cloud c = noisyPlane(0.005);
  c[100].normal_x = c[100].normal_y = c[100].normal_z = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3f before = c[100].getVector3fMap();
  projectOntoLocalPlanes(c, PlaneProjectionParams{});
  EXPECT_EQ(c[100].getVector3fMap(), before);
}

}  // namespace
}  // namespace kitchenmap
