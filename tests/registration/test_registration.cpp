// Registration against exact ground truth: the Stanford bunny's scanner poses, and clouds moved
// by known transforms. Components are checked on their own, then the whole pipeline.
#include <cmath>

#include <gtest/gtest.h>

#include "core/cloud_io.h"
#include "core/color.h"
#include "registration/registration.h"
#include "tests/support/ground_truth.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

struct BunnyPair {
  CloudData source, target;
  Eigen::Matrix4d truth;
};

const BunnyPair& bunny() {
  static const BunnyPair pair = [] {
    const std::string dir = test::sharedData("registration/bunny/");
    const auto poses = truth::readStanfordConf(dir + "bun.conf");
    return BunnyPair{readCloud(dir + "bun045.ply"), readCloud(dir + "bun000.ply"),
                     (poses.at("bun000.ply").inverse() * poses.at("bun045.ply")).matrix()};
  }();
  return pair;
}

// A smooth, curved test surface (a bumpy sheet) with exact normals.
Cloud bumpySheet(int side, float spacing) {
  Cloud c;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      Point p;
      const float x = i * spacing, y = j * spacing;
      p.x = x;
      p.y = y;
      p.z = 0.05f * std::sin(12 * x) * std::cos(9 * y);
      const Eigen::Vector3f n(-0.05f * 12 * std::cos(12 * x) * std::cos(9 * y), 0.05f * 9 * std::sin(12 * x) * std::sin(9 * y), 1);
      p.getNormalVector3fMap() = n.normalized();
      p.curvature = 0;
      c.push_back(p);
    }
  return c;
}

Eigen::Matrix4d smallMotion(double degrees, const Eigen::Vector3d& axis, const Eigen::Vector3d& offset) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
  t.topRightCorner<3, 1>() = offset;
  return t;
}

// Identity correspondences between a cloud and its moved copy.
Correspondences identityMatches(std::size_t n) {
  Correspondences c;
  for (std::uint32_t i = 0; i < n; ++i) c.push_back({i, i, 0.f});
  return c;
}

TEST(Color, SrgbToLabMatchesReferenceValues) {
  const Eigen::Vector3f white = srgbToLab(255, 255, 255), red = srgbToLab(255, 0, 0), black = srgbToLab(0, 0, 0);
  EXPECT_NEAR(white.x(), 100.0, 0.01);
  EXPECT_NEAR(white.y(), 0.0, 0.01);
  EXPECT_NEAR(white.z(), 0.0, 0.01);
  EXPECT_NEAR(red.x(), 53.24, 0.02);  // CIE reference values of sRGB red under D65
  EXPECT_NEAR(red.y(), 80.09, 0.05);
  EXPECT_NEAR(red.z(), 67.20, 0.05);
  EXPECT_NEAR(black.x(), 0.0, 1e-4);
}

TEST(Estimation, SvdRecoversAKnownMotionFromExactMatches) {
  const Cloud model = bumpySheet(20, 0.01f);
  const Eigen::Matrix4d motion = smallMotion(25, {1, 2, 3}, {0.1, -0.05, 0.2});
  const Cloud source = truth::transformed(model, motion.inverse());
  const auto step = makeSvdEstimator()->estimate(source, model, identityMatches(model.size()));
  ASSERT_TRUE(step);
  EXPECT_LT(truth::rotationErrorDegrees(step->matrix(), motion), 1e-4);
  EXPECT_LT(truth::translationError(step->matrix(), motion), 1e-5);
}

TEST(Estimation, PointToPlaneConvergesToAKnownMotion) {
  const Cloud model = bumpySheet(30, 0.01f);
  const Eigen::Matrix4d motion = smallMotion(2, {0.3, -1, 0.5}, {0.003, 0.002, -0.004});
  IcpComponents c{makeNearestPointSearch(1), makeNoRejection(), makePointToPlaneEstimator()};
  IcpParams params;
  params.max_iterations = 50;
  const IcpState state = match(model, truth::transformed(model, motion.inverse()), std::move(c), params);
  EXPECT_TRUE(state.converged);
  EXPECT_LT(truth::rotationErrorDegrees(state.transform.matrix(), motion), 1e-3);
  EXPECT_LT(truth::translationError(state.transform.matrix(), motion), 1e-5);
}

TEST(Estimation, PointToPlaneLeavesUnconstrainedDirectionsAlone) {
  // On a plane, in-plane motion is undetermined: the step must not fail, and must not move in-plane.
  const Cloud model = test::planeGrid(20, 0.01f);
  Cloud source = model;
  for (Point& p : source) p.z += 0.002f;
  Cloud with_normals = model;
  for (Point& p : with_normals) p.getNormalVector3fMap() = Eigen::Vector3f::UnitZ();
  const auto step = makePointToPlaneEstimator()->estimate(source, with_normals, identityMatches(model.size()));
  ASSERT_TRUE(step);
  EXPECT_NEAR(step->translation().z(), -0.002, 1e-6);
  EXPECT_NEAR(step->translation().head<2>().norm(), 0.0, 1e-6);
}

TEST(Estimation, RobustPointToPlaneIgnoresGrossOutliers) {
  const Cloud model = bumpySheet(30, 0.01f);
  const Eigen::Matrix4d motion = smallMotion(1, {0, 0, 1}, {0.002, 0, 0.001});
  Cloud source = truth::transformed(model, motion.inverse());
  Correspondences matches = identityMatches(model.size());
  for (std::size_t i = 0; i < matches.size(); i += 4) matches[i].target = std::uint32_t((i * 7919) % model.size());  // 25% wrong
  const auto plain = makePointToPlaneEstimator()->estimate(source, model, matches);
  const auto robust = makeRobustPointToPlaneEstimator(RobustLoss::Cauchy, 0.001)->estimate(source, model, matches);
  ASSERT_TRUE(plain && robust);
  EXPECT_LT(truth::translationError(robust->matrix(), motion), 0.5 * truth::translationError(plain->matrix(), motion));
  EXPECT_LT(truth::rotationErrorDegrees(robust->matrix(), motion), 0.2);
}

TEST(Rejection, StatisticalRejectionDropsFarMatchesAndKeepsCloseOnes) {
  Correspondences c;
  for (std::uint32_t i = 0; i < 1000; ++i) c.push_back({i, i, 0.001f * float(i % 10) / 10.f});  // within 1 mm
  for (std::uint32_t i = 1000; i < 1100; ++i) c.push_back({i, i, 0.05f});                      // 5 cm off
  const auto rejector = makeStatisticalRejection(0.004);
  rejector->reject(c);
  EXPECT_EQ(c.size(), 1000u);
  EXPECT_LT(rejector->maxDistance(), 0.05);
}

TEST(Rejection, BorderRejectionDropsMatchesOntoBorderPointsBeforeTheNextRule) {
  Correspondences c;
  for (std::uint32_t i = 0; i < 100; ++i) c.push_back({i, i, i == 99 ? 0.5f : 0.001f});  // the last one far off
  std::vector<bool> border(100, false);
  for (std::uint32_t i = 0; i < 100; i += 10) border[i] = true;
  const auto rejector = makeBorderRejection(border, makeDistanceRejection(0.1));
  rejector->reject(c);
  ASSERT_EQ(c.size(), 89u);
  for (const Correspondence& m : c) EXPECT_FALSE(border[m.target] || m.target == 99) << m.target;
  EXPECT_DOUBLE_EQ(rejector->maxDistance(), 0.1);
}

TEST(Correspondence, NdSearchWithoutExtraWeightsMatchesTheNearestPoint) {
  const Cloud model = bumpySheet(25, 0.01f);
  const Cloud query = truth::transformed(model, smallMotion(3, {1, 1, 0}, {0.004, 0.003, 0.002}));
  auto nd = makeNearestFeatureSearch(FeatureWeights{}, 1);
  auto xyz = makeNearestPointSearch(1);
  nd->setModel(model);
  xyz->setModel(model);
  Correspondences a, b;
  nd->find(query, a);
  xyz->find(query, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i].distance, b[i].distance, 1e-7);
}

TEST(Icp, DataNormalsTurnWithTheTransform) {
  // The model is the data rotated by R with its normals. Started at exactly R, an nD search
  // dominated by normals finds every point's own twin only if the data's normals were turned too.
  const Cloud data = bumpySheet(25, 0.01f);
  const Eigen::Matrix4d r = smallMotion(40, {0, 1, 0}, Eigen::Vector3d::Zero());
  const Cloud model = truth::transformed(data, r);
  FeatureWeights w;
  w.normal = 1.0;
  IcpComponents c{makeNearestFeatureSearch(w, 1), makeNoRejection(), makeSvdEstimator()};
  RnDIcp icp(std::move(c), IcpParams{});
  icp.setModel(model);
  icp.setData(data);
  icp.setTransform(Eigen::Isometry3d(r));
  ASSERT_TRUE(icp.performNextIteration());
  EXPECT_LT(icp.state().rmse, 1e-6);
  EXPECT_LT(icp.state().last_rotation, 1e-6);
}

TEST(Icp, StatefulAndStatelessInterfacesAgree) {
  const Cloud model = bumpySheet(25, 0.01f);
  const Eigen::Matrix4d motion = smallMotion(3, {1, 0, 1}, {0.002, 0.001, 0});
  const Cloud data = truth::transformed(model, motion.inverse());
  auto components = [] { return IcpComponents{makeNearestPointSearch(1), makeNoRejection(), makePointToPlaneEstimator()}; };
  const IcpState once = match(model, data, components(), IcpParams{});
  RnDIcp icp(components(), IcpParams{});
  icp.setModel(model);
  icp.setData(data);
  icp.setTransform(Eigen::Isometry3d::Identity());
  int steps = 0;
  while (icp.performNextIteration()) ++steps;
  EXPECT_EQ(steps, once.iterations);
  EXPECT_TRUE(icp.state().transform.matrix().isApprox(once.transform.matrix(), 1e-12));
}

TEST(Registration, BunnyFromTheIdentityStartMeetsTheGroundTruth) {
  const RegistrationResult r = registerClouds(bunny().source, bunny().target, RegistrationParams{});
  EXPECT_EQ(r.status, RegistrationStatus::Ok);
  EXPECT_LE(truth::rotationErrorDegrees(r.transform, bunny().truth), 0.15);
  EXPECT_LE(truth::translationError(r.transform, bunny().truth), 0.0005);
  EXPECT_GT(r.fitness, 0.5);
}

TEST(Registration, SameSeedSameResult) {
  RegistrationParams p;
  p.initialisation = InitialisationKind::Global;
  const RegistrationResult a = registerClouds(bunny().source, bunny().target, p);
  const RegistrationResult b = registerClouds(bunny().source, bunny().target, p);
  EXPECT_EQ(a.transform, b.transform);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(Registration, GlobalAlignmentRecoversALargeRotation) {
  // bun045 put into bun000's frame, then turned by 120 degrees: beyond any ICP basin.
  CloudData moved = bunny().source;
  const Eigen::Matrix4d turn = smallMotion(120, {0.2, 1, 0.1}, {0.03, 0, -0.02});
  moved.cloud = truth::transformed(bunny().source.cloud, turn * bunny().truth);
  const RegistrationResult r = registerClouds(moved, bunny().target, RegistrationParams{});
  EXPECT_EQ(r.status, RegistrationStatus::Ok);
  EXPECT_LT(truth::rotationErrorDegrees(r.transform, turn.inverse()), 0.5);
  EXPECT_LT(truth::translationError(r.transform, turn.inverse()), 0.001);
}

TEST(Registration, DisjointCloudsReportLowOverlap) {
  // The bunny's top and bottom thirds share no surface.
  const CloudData top = fromCloud(truth::cropAlong(bunny().target.cloud, 1, 0.67, 1.0));
  const CloudData bottom = fromCloud(truth::cropAlong(bunny().target.cloud, 1, 0.0, 0.33));
  const RegistrationResult r = registerClouds(top, bottom, RegistrationParams{});
  EXPECT_NE(r.status, RegistrationStatus::Ok);
  EXPECT_LT(r.fitness, 0.3);
}

// Every estimator with every correspondence search, from a start near the truth.
using Policies = std::tuple<EstimatorKind, CorrespondenceKind>;
class RegistrationPolicies : public ::testing::TestWithParam<Policies> {};

TEST_P(RegistrationPolicies, ConvergeOnTheBunnyFromANearStart) {
  RegistrationParams p;
  p.estimator = std::get<0>(GetParam());
  p.correspondence = std::get<1>(GetParam());
  const Eigen::Matrix4d start = smallMotion(5, {1, -1, 2}, {0.005, -0.003, 0.004}) * bunny().truth;
  const RegistrationResult r = registerClouds(bunny().source, bunny().target, p, start);
  EXPECT_EQ(r.status, RegistrationStatus::Ok) << r.iterations << " iterations";
  EXPECT_LT(truth::rotationErrorDegrees(r.transform, bunny().truth), 0.3);
  EXPECT_LT(truth::translationError(r.transform, bunny().truth), 0.001);
}

INSTANTIATE_TEST_SUITE_P(AllPolicies, RegistrationPolicies,
                         ::testing::Combine(::testing::Values(EstimatorKind::Svd, EstimatorKind::PointToPlane,
                                                              EstimatorKind::RobustPointToPlane),
                                            ::testing::Values(CorrespondenceKind::Point, CorrespondenceKind::Feature)));

}  // namespace
}  // namespace kitchenmap
