// Multi-view registration: the pose graph on exact chains and on a row whose registrations or
// sensor poses err, and whole sessions cut from a real fragment with known poses.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/cloud_io.h"
#include "core/pose_json.h"
#include "core/random.h"
#include "registration/merge.h"
#include "simulation/simulated_session.h"
#include "tests/support/ground_truth.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

Eigen::Isometry3d pose(double degrees, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
  p.translation() = t;
  return p;
}

std::vector<Eigen::Isometry3d> chain() {
  return {Eigen::Isometry3d::Identity(), pose(20, {0, 0, 1}, {1, 0, 0}), pose(40, {0, 0.2, 1}, {2, 0.5, 0}),
          pose(60, {0.1, 0, 1}, {2.5, 1.5, 0.1})};
}

TEST(PoseGraph, ExactEdgesPullAPerturbedPoseBack) {
  const std::vector<Eigen::Isometry3d> truth = chain();
  std::vector<PoseGraphEdge> edges;
  for (std::size_t i = 1; i < truth.size(); ++i) edges.push_back({i, i - 1, truth[i - 1].inverse() * truth[i], Information::Identity()});
  edges.push_back({3, 1, truth[1].inverse() * truth[3], Information::Identity()});
  std::vector<Eigen::Isometry3d> initial = truth;
  initial[2] = pose(5, {1, 0, 0}, {0.1, -0.1, 0.05}) * truth[2];
  const auto solved = optimisePoseGraph(initial, edges, {}, PoseGraphParams{});
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT(truth::rotationErrorDegrees(solved[i].matrix(), truth[i].matrix()), 1e-4) << i;
    EXPECT_LT(truth::translationError(solved[i].matrix(), truth[i].matrix()), 1e-5) << i;
  }
}

TEST(PoseGraph, ALoopSpreadsTheErrorOfOneBadEdge) {
  const std::vector<Eigen::Isometry3d> truth = chain();
  std::vector<PoseGraphEdge> edges;
  for (std::size_t i = 1; i < truth.size(); ++i) edges.push_back({i, i - 1, truth[i - 1].inverse() * truth[i], Information::Identity()});
  edges.push_back({3, 0, truth[3], Information::Identity()});
  edges[1].relative = pose(2, {0, 0, 1}, {0.02, 0, 0}) * edges[1].relative;  // one wrong edge
  // Chaining the edges puts the last pose off by the wrong edge's full error; the graph spreads it.
  std::vector<Eigen::Isometry3d> chained(truth.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < truth.size(); ++i) chained[i] = chained[i - 1] * edges[i - 1].relative;
  const auto solved = optimisePoseGraph(chained, edges, {}, PoseGraphParams{});
  EXPECT_LT(truth::rotationErrorDegrees(solved[3].matrix(), truth[3].matrix()),
            0.5 * truth::rotationErrorDegrees(chained[3].matrix(), truth[3].matrix()));
}

TEST(PoseGraph, AHeldPoseStaysAndTheOthersFollowIt) {
  // Scan 1 held 2 cm and 1 degree off the chain's truth, the others started at the truth: they
  // follow it along the exact edges, scan 0 too (no gauge is needed with a pose held).
  const std::vector<Eigen::Isometry3d> truth = chain();
  std::vector<PoseGraphEdge> edges;
  for (std::size_t i = 1; i < truth.size(); ++i) edges.push_back({i, i - 1, truth[i - 1].inverse() * truth[i], Information::Identity()});
  const Eigen::Isometry3d shift = pose(1, {0, 0, 1}, {0.02, 0, 0});
  std::vector<Eigen::Isometry3d> initial = truth;
  initial[1] = shift * truth[1];
  const auto solved = optimisePoseGraph(initial, edges, {}, PoseGraphParams{}, {false, true, false, false});
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Matrix4d expected = (shift * truth[i]).matrix();
    EXPECT_LT(truth::rotationErrorDegrees(solved[i].matrix(), expected), 1e-4) << i;
    EXPECT_LT(truth::translationError(solved[i].matrix(), expected), 1e-5) << i;
  }
}

TEST(PoseGraph, PriorsAloneAreKept) {
  const std::vector<Eigen::Isometry3d> truth = chain();
  std::vector<PosePrior> priors;
  for (std::size_t i = 0; i < truth.size(); ++i) priors.push_back({i, truth[i], 1.0});
  const std::vector<Eigen::Isometry3d> start(truth.size(), Eigen::Isometry3d::Identity());
  const auto solved = optimisePoseGraph(start, {}, priors, PoseGraphParams{});
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_LT(truth::translationError(solved[i].matrix(), truth[i].matrix()), 1e-6) << i;
}

// Eight scans 0.5 m apart along a row (x), with edges to the next two before each, as along a
// row of plain fronts: an edge fixes y, z and the rotation to a tenth of a millimetre but errs
// along the row by up to `row_error` metres, where its information claims a millimetre.
struct Row {
  std::vector<Eigen::Isometry3d> truth;
  std::vector<PoseGraphEdge> edges;
};

Row rowOfScans(double row_error, Random& random) {
  Row row;
  for (int i = 0; i < 8; ++i) row.truth.push_back(pose(3 * i, {0, 0, 1}, {0.5 * i, 0.1 * std::sin(i), 0}));
  Information claimed = Information::Identity() * 1e8;
  claimed(3, 3) = 1e6;  // translation along the row (in the scans' frames, which turn a little)
  for (std::size_t i = 1; i < row.truth.size(); ++i)
    for (std::size_t j = i - std::min<std::size_t>(i, 2); j < i; ++j) {
      const Eigen::Vector3d error(row_error * (2 * random.uniform() - 1), 1e-4 * random.gaussian(), 1e-4 * random.gaussian());
      const Eigen::Isometry3d relative = row.truth[j].inverse() * row.truth[i] * pose(0, {0, 0, 1}, error);
      row.edges.push_back({i, j, relative, claimed});
    }
  return row;
}

double worstError(const std::vector<Eigen::Isometry3d>& solved, const std::vector<Eigen::Isometry3d>& truth) {
  double worst = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, truth::translationError(solved[i].matrix(), truth[i].matrix()));
  return worst;
}

TEST(PoseGraph, GoodSensorPosesAreKeptWhereTheRegistrationsErrAlongARow) {
  Random random(3, 0);
  const Row row = rowOfScans(0.03, random);
  std::vector<PosePrior> priors;
  for (std::size_t i = 0; i < row.truth.size(); ++i) priors.push_back({i, row.truth[i], 1 / (0.05 * 0.05)});
  // As the registrations claim, the edges outweigh priors of 5 cm, and the row drifts.
  EXPECT_GT(worstError(optimisePoseGraph(row.truth, row.edges, priors, PoseGraphParams{}), row.truth), 0.01);
  PoseGraphWeights weights;
  const auto solved = optimiseWeighedPoseGraph(row.truth, row.edges, priors, PoseGraphParams{}, &weights);
  EXPECT_LT(worstError(solved, row.truth), 0.003);
  EXPECT_GT(weights.edge_variance_factor, 10);
  EXPECT_LE(weights.prior_sigma, 0.002);
}

TEST(PoseGraph, ARegistrationThatSlidAlongTheRowGivesWayToTheRest) {
  // The edges err by up to 3 mm along the row, but one across a small overlap (scan 3 to 1) slid
  // 6 cm, as registrations there do; good sensor poses. Weighed like the others, that edge drags
  // the row 2.2 mm off; under the Cauchy loss 0.2 mm.
  Random random(5, 0);
  Row row = rowOfScans(0.003, random);
  for (PoseGraphEdge& e : row.edges)
    if (e.from == 3 && e.to == 1) e.relative = e.relative * pose(0, {0, 0, 1}, {0.06, 0, 0});
  std::vector<PosePrior> priors;
  for (std::size_t i = 0; i < row.truth.size(); ++i) priors.push_back({i, row.truth[i], 1 / (0.05 * 0.05)});
  const auto solved = optimiseWeighedPoseGraph(row.truth, row.edges, priors, PoseGraphParams{});
  EXPECT_LT(worstError(solved, row.truth), 0.001);
}

TEST(PoseGraph, WithoutPriorsARegistrationThatSlidAlongTheRowGivesWayToTheRest) {
  // The same row without sensor poses: scan 0 holds the row, the edges alone place the rest, and
  // their errors of up to 3 mm add up to 3.0 mm at worst. Weighed as it claims, the edge that
  // slid drags the row 25.6 mm off; weighed against the others under the Cauchy loss, 5.9 mm.
  Random random(5, 0);
  Row row = rowOfScans(0.003, random);
  for (PoseGraphEdge& e : row.edges)
    if (e.from == 3 && e.to == 1) e.relative = e.relative * pose(0, {0, 0, 1}, {0.06, 0, 0});
  const double plain = worstError(optimisePoseGraph(row.truth, row.edges, {}, PoseGraphParams{}), row.truth);
  const double weighed = worstError(optimiseWeighedPoseGraph(row.truth, row.edges, {}, PoseGraphParams{}), row.truth);
  EXPECT_GT(plain, 0.02);
  EXPECT_LT(weighed, 0.3 * plain);
}

TEST(PoseGraph, PoorSensorPosesGiveWayToTheRegistrations) {
  Random random(4, 0);
  const Row row = rowOfScans(0.001, random);  // the registrations are as good as they claim
  std::vector<PosePrior> priors;
  for (std::size_t i = 0; i < row.truth.size(); ++i) {
    const Eigen::Vector3d off(0.04 * random.gaussian(), 0.04 * random.gaussian(), 0.04 * random.gaussian());
    priors.push_back({i, pose(0, {0, 0, 1}, off) * row.truth[i], 1 / (0.001 * 0.001)});  // claimed: 1 mm
  }
  PoseGraphWeights weights;
  const auto solved = optimiseWeighedPoseGraph(row.truth, row.edges, priors, PoseGraphParams{}, &weights);
  EXPECT_GT(weights.prior_sigma, 0.02);
  // The poses may move together (the priors say little about where the whole row is), but not apart.
  for (std::size_t i = 1; i < row.truth.size(); ++i) {
    const Eigen::Isometry3d step = solved[i - 1].inverse() * solved[i], true_step = row.truth[i - 1].inverse() * row.truth[i];
    EXPECT_LT(truth::translationError(step.matrix(), true_step.matrix()), 0.003) << i;
  }
}

// Three overlapping crops of fragment.pcd, each expressed in its own frame.
struct CutSession {
  Session session;
  std::vector<Eigen::Isometry3d> truth;  // scan frame -> fragment frame
};

CutSession cutFragment(const std::string& dir, bool with_poses) {
  const CloudData fragment = readCloud(test::sharedData("real/open3d/fragment.pcd"));
  CutSession s;
  s.session.directory = dir;
  const double ranges[3][2] = {{0.0, 0.5}, {0.25, 0.75}, {0.5, 1.0}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Isometry3d p = pose(15.0 * k, {0.1, 0.2, 1}, {0.2 * k, -0.1 * k, 0.05 * k});
    const std::string name = "scan_" + std::to_string(k) + ".pcd";
    const std::string path = dir + "/" + name;
    CloudData view = fromCloud(truth::transformed(truth::cropAlong(fragment.cloud, 0, ranges[k][0], ranges[k][1]),
                                                   p.inverse().matrix()));
    writeCloud(path, view);
    ScanEntry e{name, path, std::nullopt, FrontState::Closed};
    if (with_poses) e.sensor_pose = Eigen::Isometry3d(pose(1, {1, 0, 0}, {0.01, 0, 0})) * p;  // a little off
    s.session.scans.push_back(e);
    s.truth.push_back(p);
  }
  return s;
}

void expectPosesRelativeToScanZero(const MergeResult& r, const CutSession& s, double degrees, double metres) {
  ASSERT_EQ(r.scans.size(), s.truth.size());
  for (std::size_t i = 0; i < r.scans.size(); ++i) {
    EXPECT_EQ(r.scans[i].status, RegistrationStatus::Ok) << i;
    const Eigen::Matrix4d est = (r.scans[0].pose.inverse() * r.scans[i].pose).matrix();
    const Eigen::Matrix4d tru = (s.truth[0].inverse() * s.truth[i]).matrix();
    EXPECT_LT(truth::rotationErrorDegrees(est, tru), degrees) << i;
    EXPECT_LT(truth::translationError(est, tru), metres) << i;
  }
}

// Crops of a fused fragment are not what a sensor at their origin saw, as a session's scans are
// (formats.md section 1), so the slide search and the settling, which need that, are off for them.
MergeParams withoutSensorOrigins() {
  MergeParams params;
  params.registration.slide_search_share = 0;
  params.registration.settle_reach_in_voxels = 0;
  return params;
}

TEST(Merge, RecoversUnknownPosesOfOverlappingCrops) {
  test::ScratchDir dir;
  const CutSession s = cutFragment(dir.path(), false);
  const MergeResult r = mergeSession(s.session, withoutSensorOrigins());
  expectPosesRelativeToScanZero(r, s, 0.5, 0.005);
  EXPECT_FALSE(r.world_frame);
  EXPECT_GE(r.edges, 2u);
}

TEST(Merge, RefinesNoisyPriorsAndWritesModelAndPoses) {
  test::ScratchDir dir;
  const CutSession s = cutFragment(dir.path(), true);
  const MergeResult r = mergeSession(s.session, withoutSensorOrigins());
  expectPosesRelativeToScanZero(r, s, 0.5, 0.005);
  EXPECT_TRUE(r.world_frame);
  writeMerge(dir.file("out"), r);
  const CloudData model = readCloud(dir.file("out/model.pcd"));
  EXPECT_EQ(model.size(), r.model.size());
  EXPECT_TRUE(model.fields.normals);
  const auto poses = nlohmann::json::parse(test::readText(dir.file("out/poses.json")));
  EXPECT_EQ(poses["format"], "kitchenmap-poses/1");
  EXPECT_EQ(poses["frame"], "world");
  ASSERT_EQ(poses["scans"].size(), 3u);
  EXPECT_EQ(poses["scans"][1]["status"], "ok");
  EXPECT_TRUE(poses["scans"][1]["pose"].contains("quaternion_xyzw"));
}

struct SimulatedViews {
  Session session;
  nlohmann::json truth;  // ground_truth.json
};

// A small simulated session of `views` views along the cabinet row (again with `open_fronts`
// opened, when any), as read back, and its ground truth.
SimulatedViews simulateViews(const test::ScratchDir& dir, int columns, int rows, bool hide_poses, std::vector<int> open_fronts,
                             int views = 3, unsigned seed = 1) {
  sim::SimulationParams simulation;
  simulation.kitchen.seed = simulation.seed = seed;
  simulation.sensor.columns = columns;
  simulation.sensor.rows = rows;
  simulation.views = views;
  simulation.hide_poses = hide_poses;
  simulation.kitchen.open_fronts = std::move(open_fronts);
  sim::simulateSession(simulation, dir.path());
  return {readSession(dir.path()), nlohmann::json::parse(test::readText(dir.file("ground_truth.json")))};
}

// Scan i's pose relative to scan 0 in `r` and in the simulator's ground truth.
struct RelativePoses {
  Eigen::Matrix4d estimated, truth;
};

// Scan `to`'s true pose in scan `from`'s frame.
Eigen::Matrix4d trueRelativePose(const nlohmann::json& truth, std::size_t from, std::size_t to) {
  const auto pose = [&](std::size_t i) { return poseFromJson(truth["scans"][i]["pose"], "truth"); };
  return (pose(from).inverse() * pose(to)).matrix();
}

RelativePoses relativeToScanZero(const MergeResult& r, const nlohmann::json& truth, std::size_t i) {
  return {(r.scans[0].pose.inverse() * r.scans[i].pose).matrix(), trueRelativePose(truth, 0, i)};
}

double translationOffTruth(const MergeResult& r, const nlohmann::json& truth, std::size_t i) {
  const RelativePoses p = relativeToScanZero(r, truth, i);
  return truth::translationError(p.estimated, p.truth);
}

TEST(Merge, ASimulatedKitchenWithHiddenPosesComesOutAsSimulated) {
  test::ScratchDir dir;
  const auto [session, truth] = simulateViews(dir, 320, 240, true, {});
  const MergeResult r = mergeSession(session, MergeParams{});
  ASSERT_EQ(r.scans.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.scans[i].status, RegistrationStatus::Ok) << i;
    const RelativePoses p = relativeToScanZero(r, truth, i);
    EXPECT_LT(truth::rotationErrorDegrees(p.estimated, p.truth), 1.0) << i;
    EXPECT_LT(truth::translationError(p.estimated, p.truth), 0.05) << i;
  }
}

// Two neighbouring camera views of a simulated row and the true step between them.
struct NeighbourViews {
  CloudData source, target;
  Eigen::Matrix4d step;
};

// Scans `from` and `to` of the eight views at 320 x 240 along the row of kitchen `seed`, and
// the true step from one to the other.
NeighbourViews viewsOfRow(test::ScratchDir& dir, unsigned seed, std::size_t from, std::size_t to) {
  const auto [session, truth] = simulateViews(dir, 320, 240, false, {}, 8, seed);
  return {loadScan(session.scans[from]).data, loadScan(session.scans[to]).data, trueRelativePose(truth, to, from)};
}

NeighbourViews neighbourViews(test::ScratchDir& dir) { return viewsOfRow(dir, 2, 1, 0); }

TEST(Merge, MatchesOntoTheBorderOfAViewDoNotShortenTheStepToTheNext) {
  // Scan 1 sees the row beyond the end of scan 0's view. On the surfaces as the noise left them
  // (no projection), matched to the points along that end, those parts pull it back towards
  // scan 0 by 18 mm although it starts at the true pose; with the matches onto border points
  // dropped it stays within a few millimetres.
  test::ScratchDir dir;
  const NeighbourViews views = neighbourViews(dir);
  RegistrationParams params;
  params.surface_projection_passes = 0;
  const RegistrationResult kept = registerClouds(views.source, views.target, params, views.step);
  params.reject_border_matches = true;
  const RegistrationResult dropped = registerClouds(views.source, views.target, params, views.step);
  EXPECT_EQ(dropped.status, RegistrationStatus::Ok);
  EXPECT_LT(truth::translationError(dropped.transform, views.step), 0.01);
  EXPECT_LT(truth::translationError(dropped.transform, views.step), 0.5 * truth::translationError(kept.transform, views.step));
}

TEST(Merge, SurfacesThinnedOntoTheirPlanesHoldTheStepToTheNext) {
  // The same two views, border matches kept: with the reduced points projected onto their
  // neighbours' planes (the default) the registration stays within 1.5 mm of the true step
  // where it slides 18 mm without.
  test::ScratchDir dir;
  const NeighbourViews views = neighbourViews(dir);
  RegistrationParams params;
  const RegistrationResult thinned = registerClouds(views.source, views.target, params, views.step);
  params.surface_projection_passes = 0;
  const RegistrationResult noisy = registerClouds(views.source, views.target, params, views.step);
  EXPECT_EQ(thinned.status, RegistrationStatus::Ok);
  EXPECT_LT(truth::translationError(thinned.transform, views.step), 0.002);
  EXPECT_LT(truth::translationError(thinned.transform, views.step), 0.2 * truth::translationError(noisy.transform, views.step));
}

TEST(Merge, ARegistrationWithoutPoseThatSlidAlongTheRowIsPutBackByWhatTheSensorsSaw) {
  // Scans 3 and 2 of this row, registered without a pose: the global start and ICP slide scan 3
  // 94 mm along the row, where the overlap is as large. There it puts knobs and the row's end
  // where scan 2's sensor saw beyond them; the slide search finds the pose that contradicts
  // neither view, within a few millimetres of the true step.
  test::ScratchDir dir;
  const NeighbourViews views = viewsOfRow(dir, 2, 3, 2);
  RegistrationParams params;
  const RegistrationResult searched = registerClouds(views.source, views.target, params, std::nullopt, true);
  const RegistrationResult slid = registerClouds(views.source, views.target, params);  // no sensor origin known: no search
  EXPECT_EQ(searched.status, RegistrationStatus::Ok);
  EXPECT_LT(truth::translationError(searched.transform, views.step), 0.015);
  EXPECT_GT(truth::translationError(slid.transform, views.step), 0.05);
}

// The first `views` of eight along seed 31's row, where scan 3 overlaps scans 2 and 1 too little
// to register onto them, and the ground truth.
SimulatedViews startOfSeed31sRow(const test::ScratchDir& dir, bool hide_poses, std::size_t views) {
  SimulatedViews row = simulateViews(dir, 320, 240, hide_poses, {}, 8, 31);
  row.session.scans.resize(views);
  return row;
}

TEST(Merge, AStepDrawnTowardsMoreOverlapSettlesWhereBothViewsAgree) {
  // Scans 1 and 0 of this row, registered from the true step in their sensor frames: ICP's
  // matches onto the end of scan 0's view draw scan 1 25 mm back along the row, where the
  // views overlap more. Settled where the points each sensor saw of the other lie nearest to
  // it (with ICP's matches onto the border dropped, as they are where the pose settles), the
  // step is 4 mm off.
  test::ScratchDir dir;
  const NeighbourViews views = viewsOfRow(dir, 5, 1, 0);
  RegistrationParams params;
  const RegistrationResult settled = registerClouds(views.source, views.target, params, views.step, true);
  params.settle_reach_in_voxels = 0;
  const RegistrationResult drawn = registerClouds(views.source, views.target, params, views.step, true);
  EXPECT_EQ(settled.status, RegistrationStatus::Ok);
  EXPECT_GT(truth::translationError(drawn.transform, views.step), 0.015);
  EXPECT_LT(truth::translationError(settled.transform, views.step), 0.01);
}

TEST(Merge, AScanWhoseRegistrationContradictsWhatTheSensorsSawIsLeftOut) {
  // The first four views of a row of like units, poses unknown. At a least fitness of 0.3
  // scan 3 overlaps scans 2 and 1 too little to be registered onto them; onto scan 0 it
  // registers with enough overlap, but metres along the row, where the sensors of scans 0-2 saw
  // beyond what it puts there. That registration is failed, so scan 3 is left out rather than
  // merged wrongly. (At the default least without poses, 0.2, it registers onto scan 2, right.)
  test::ScratchDir dir;
  const auto [session, truth] = startOfSeed31sRow(dir, true, 4);
  MergeParams params;
  params.min_fitness_without_poses = 0.3;
  const MergeResult checked = mergeSession(session, params);
  ASSERT_EQ(checked.scans.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(checked.scans[i].status, RegistrationStatus::Ok) << i;
    EXPECT_LT(translationOffTruth(checked, truth, i), 0.05) << i;
  }
  EXPECT_NE(checked.scans[3].status, RegistrationStatus::Ok);
  EXPECT_NE(checked.scans[3].why.find("sensor saw"), std::string::npos) << checked.scans[3].why;
  params.max_seen_through = 1;  // what the sensors saw not asked
  const MergeResult unchecked = mergeSession(session, params);
  EXPECT_EQ(unchecked.scans[3].status, RegistrationStatus::Ok);
  EXPECT_GT(translationOffTruth(unchecked, truth, 3), 0.5);
  const MergeResult by_default = mergeSession(session, MergeParams{});
  EXPECT_EQ(by_default.scans[3].status, RegistrationStatus::Ok);
  EXPECT_LT(translationOffTruth(by_default, truth, 3), 0.05);
}

TEST(Merge, AScanThatOverlapsItsPredecessorsTooLittleIsJoinedByTheScanAfterIt) {
  // Sensor poses known. Scan 3 of this row registers onto scans 2 and 1 below the least fitness;
  // scan 4 registers onto scan 3, lying at its sensor pose, and so joins it to the model. Before,
  // scan 3 was left out and scan 4, too far from scans 1 and 2, with it.
  test::ScratchDir dir;
  const auto [session, truth] = startOfSeed31sRow(dir, false, 5);
  const MergeResult r = mergeSession(session, MergeParams{});
  ASSERT_EQ(r.scans.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(r.scans[i].status, RegistrationStatus::Ok) << i;
    EXPECT_LT(translationOffTruth(r, truth, i), 0.03) << i;
  }
}

// The worst disagreement between two scans of `r` that see a common front, in metres: how far
// apart their poses put the centre of that front (of those both sensors are within 3 m of).
double worstDisagreementOnFronts(const MergeResult& r, const nlohmann::json& truth) {
  std::vector<Eigen::Vector3d> centres;
  for (const auto& f : truth["fronts"]) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& corner : f["corners"]) c += Eigen::Vector3d(corner[0], corner[1], corner[2]) / 4;
    centres.push_back(c);
  }
  // Each scan's placement error: model frame -> true world.
  std::vector<Eigen::Isometry3d> error, truth_poses;
  for (std::size_t i = 0; i < r.scans.size(); ++i) {
    truth_poses.push_back(poseFromJson(truth["scans"][i]["pose"], "truth"));
    error.push_back(truth_poses[i] * r.scans[i].pose.inverse());
  }
  double worst = 0;
  for (std::size_t i = 0; i < error.size(); ++i)
    for (std::size_t j = i + 1; j < error.size(); ++j)
      for (const Eigen::Vector3d& c : centres)
        if ((truth_poses[i].translation() - c).norm() < 3 && (truth_poses[j].translation() - c).norm() < 3)
          worst = std::max(worst, (error[i] * error[j].inverse() * c - c).norm());
  return worst;
}

TEST(Merge, EdgesRegisteredAgainFinelyBringFarScansOfTheRowTogether) {
  // Eight views along the row, sensor poses known. Each pairwise registration is a few
  // millimetres off, mostly in one sense, and along the path the errors add up: scans far apart
  // put one front centimetres apart. Registered again from the graph's poses, on more points of
  // a finer reduction without matches onto the views' borders, the edges bring them together.
  test::ScratchDir dir;
  const auto [session, truth] = simulateViews(dir, 320, 240, false, {}, 8, 2);
  MergeParams params;
  const double coarse = worstDisagreementOnFronts(mergeSession(session, params), truth);
  params.edge_refinement.model_points = 60000;
  const double refined = worstDisagreementOnFronts(mergeSession(session, params), truth);
  EXPECT_LT(refined, 0.6 * coarse);
  EXPECT_LT(refined, 0.015);
}

TEST(Merge, TheOpenStatePassIsPlacedWhereThePathBeganAgain) {
  // The first open-state scan's predecessors are the last closed ones, at the far end of the row:
  // it is registered from its sensor pose against the closed scans it overlaps.
  test::ScratchDir dir;
  const MergeResult r = mergeSession(simulateViews(dir, 160, 120, false, {0}, 8).session, MergeParams{});
  ASSERT_EQ(r.scans.size(), 16u);
  for (const MergedScan& s : r.scans) {
    EXPECT_EQ(s.status, RegistrationStatus::Ok) << s.entry.file;
    EXPECT_LT((s.pose.translation() - s.entry.sensor_pose->translation()).norm(), 0.10) << s.entry.file;  // 2 prior sigmas
  }
  EXPECT_TRUE(r.open_model.has_value());
}

TEST(Merge, TheClosedStatesPosesDoNotDependOnTheOpenStatesScans) {
  // The open-state scans see fronts that moved; they are placed against the closed state's scans
  // without bending them, so the closed model comes out as it would without them.
  test::ScratchDir dir;
  const Session both = simulateViews(dir, 160, 120, false, {0}, 4).session;
  Session closed = both;
  closed.scans.erase(std::remove_if(closed.scans.begin(), closed.scans.end(),
                                    [](const ScanEntry& e) { return e.state == FrontState::Open; }),
                     closed.scans.end());
  ASSERT_EQ(closed.scans.size(), 4u);
  const MergeResult with_open = mergeSession(both, MergeParams{}), alone = mergeSession(closed, MergeParams{});
  ASSERT_EQ(with_open.scans.size(), 8u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(with_open.scans[i].pose.isApprox(alone.scans[i].pose, 1e-9)) << i;
  for (std::size_t i = 4; i < 8; ++i) {
    EXPECT_EQ(with_open.scans[i].status, RegistrationStatus::Ok) << i;
    EXPECT_LT((with_open.scans[i].pose.translation() - with_open.scans[i].entry.sensor_pose->translation()).norm(), 0.10) << i;
  }
}

// Six views a state with the first front opened, poses unknown, merged with `params`: every
// open-state scan is placed within 5 cm of the truth.
void expectTheOpenPassPlaced(const MergeParams& params) {
  test::ScratchDir dir;
  const auto [session, truth] = simulateViews(dir, 240, 180, true, {0}, 6);
  const MergeResult r = mergeSession(session, params);
  ASSERT_EQ(r.scans.size(), 12u);
  for (std::size_t i = 6; i < 12; ++i) {
    EXPECT_EQ(r.scans[i].status, RegistrationStatus::Ok) << i;
    EXPECT_LT(translationOffTruth(r, truth, i), 0.05) << i;
  }
}

TEST(Merge, WithoutPosesTheOpenStatePassIsRegisteredWhereThePathBegan) {
  // The first open-state scan, taken where the path began again, is registered against the
  // first closed scans, and the open pass follows it, near the truth.
  expectTheOpenPassPlaced(MergeParams{});
}

TEST(Merge, APassBegunWithoutPoseIsNotPlacedByALowFitOntoTheOtherState) {
  // The same session, with any fit let through between scans of one state: let through onto
  // the last closed scans too, at the far end of a row of like units, the first open-state scan
  // registers somewhere along the row, and the closed scans cannot refute that (their fronts are
  // shut). Across states the least fitness stays min_fitness, and the pass is placed right.
  MergeParams params;
  params.min_fitness_without_poses = 0.01;
  expectTheOpenPassPlaced(params);
}

TEST(Merge, TrustedPosesFuseEachFrontStateIntoItsOwnModel) {
  test::ScratchDir dir;
  const Session session = simulateViews(dir, 160, 120, false, {0}).session;
  MergeParams params;
  params.trust_poses = true;
  const MergeResult r = mergeSession(session, params);
  ASSERT_EQ(r.scans.size(), 6u);
  for (const MergedScan& s : r.scans) EXPECT_TRUE(s.pose.isApprox(*s.entry.sensor_pose));
  EXPECT_EQ(r.edges, 0u);
  ASSERT_TRUE(r.open_model.has_value());
  EXPECT_GT(r.model.size(), 10000u);
  EXPECT_GT(r.open_model->size(), 10000u);
  // Normals face the sensors: from every point of the closed model, the first sensor is on the
  // side its normal points to, for most points (the first scan's own points at least).
  const Eigen::Vector3f sensor = session.scans[0].sensor_pose->translation().cast<float>();
  std::size_t facing = 0, total = 0;
  for (const Point& p : r.model.cloud) {
    const Eigen::Vector3f to_sensor = sensor - p.getVector3fMap();
    if (!p.getNormalVector3fMap().allFinite() || std::abs(p.getNormalVector3fMap().dot(to_sensor.normalized())) < 0.3) continue;
    ++total;
    facing += p.getNormalVector3fMap().dot(to_sensor) > 0;
  }
  EXPECT_GT(double(facing) / double(total), 0.9);
  writeMerge(dir.file("out"), r);
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/model_open.pcd")));
}

}  // namespace
}  // namespace kitchenmap
