// Line segments on known edges, and fronts with their motion (and the obstacles around them) on a
// simulated kitchen scored by the simulator's own scorer against its ground truth.
#include <algorithm>

#include <gtest/gtest.h>

#include "core/random.h"
#include "core/session.h"
#include "segmentation/fronts.h"
#include "registration/merge.h"
#include "semantic_map/map_document.h"
#include "simulation/evaluate.h"
#include "simulation/simulated_session.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(LineSegments, TheBorderOfARectangleAndASparseGapGiveTwoPerpendicularFamilies) {
  std::vector<Eigen::Vector2d> border, gap;
  for (int i = 0; i <= 80; ++i) border.emplace_back(0.01 * i, 0.0), border.emplace_back(0.01 * i, 0.5);
  for (int j = 1; j < 50; ++j) border.emplace_back(0.0, 0.01 * j), border.emplace_back(0.8, 0.01 * j);
  for (int j = 0; j < 8; ++j) gap.emplace_back(0.4, 0.03 + 0.065 * j);  // seen every 6.5 cm only
  std::vector<Segment2> segments = fitSegments(border, std::vector<double>(border.size(), 1.0), LineParams{});
  const std::vector<Segment2> sparse = fitSegments(gap, std::vector<double>(gap.size(), 1.0), sparseLines());
  ASSERT_EQ(sparse.size(), 1u);
  segments.insert(segments.end(), sparse.begin(), sparse.end());
  const std::vector<LineFamily> families = groupIntoLines(segments, LineParams{});
  ASSERT_EQ(families.size(), 2u);
  EXPECT_LT(std::abs(families[0].direction.dot(families[1].direction)), std::sin(1 * M_PI / 180));
  for (const LineFamily& f : families) {
    const bool vertical = std::abs(f.direction.y()) > 0.99;
    ASSERT_EQ(f.lines.size(), vertical ? 3u : 2u);
    const Line2& outer = f.lines.front();
    const double from = 0.0, to = vertical ? 0.5 : 0.8;
    const double sign = (vertical ? f.direction.y() : f.direction.x()) > 0 ? 1 : -1;
    EXPECT_GT(sign > 0 ? outer.coverage(from, to) : outer.coverage(-to, -from), 0.9);
  }
}

// A point of a row facing -y, its normal towards the sensors.
Point facingMinusY(double x, double y, double z) {
  Point q;
  q.x = float(x), q.y = float(y), q.z = float(z);
  q.normal_x = 0, q.normal_y = -1, q.normal_z = 0;
  return q;
}

// A row of fronts facing -y whose gaps no sensor saw: only the handles (bars 3 cm proud, hiding
// the plane behind them) tell where one front ends and the next begins. The row is `width` long.
Cloud frontRowWithHandles(const std::vector<Eigen::AlignedBox2d>& handles, double width = 1.2) {
  Cloud cloud;
  const auto add = [&](double x, double y, double z) { cloud.push_back(facingMinusY(x, y, z)); };
  const auto onHandle = [&](double x, double z) {
    return std::any_of(handles.begin(), handles.end(), [&](const auto& h) { return h.contains(Eigen::Vector2d(x, z)); });
  };
  for (double x = 0.0025; x < width; x += 0.005)
    for (double z = 0.1025; z < 0.86; z += 0.005) add(x, 0.0, z), onHandle(x, z) ? add(x, -0.03, z) : void();
  for (auto it = cloud.begin(); it != cloud.end();)  // the bars hide the plane behind them
    it = it->y == 0.0f && onHandle(it->x, it->z) ? cloud.erase(it) : it + 1;
  return cloud;
}

// The fronts found on a row facing -y, left to right and, in a column, bottom to top. `views`:
// the scans behind each point, where known.
std::vector<DetectedFront> frontsOfRow(const Cloud& cloud, const std::vector<std::uint64_t>& views = {}) {
  std::vector<DetectedFront> fronts = findFronts(cloud, findVerticalPieces(cloud, FrontParams{}), FrontParams{}, views);
  std::sort(fronts.begin(), fronts.end(), [](const auto& a, const auto& b) {
    return a.corners[0].x() + a.corners[0].z() < b.corners[0].x() + b.corners[0].z();
  });
  return fronts;
}

// The fronts are the rectangles {x0, z0, x1, z1}, each corner within 2 cm.
void expectRectangles(const std::vector<DetectedFront>& fronts, const std::vector<std::array<double, 4>>& expected) {
  ASSERT_EQ(fronts.size(), expected.size());
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    EXPECT_NEAR(fronts[k].corners[0].x(), expected[k][0], 0.02) << k;
    EXPECT_NEAR(fronts[k].corners[0].z(), expected[k][1], 0.02) << k;
    EXPECT_NEAR(fronts[k].corners[2].x(), expected[k][2], 0.02) << k;
    EXPECT_NEAR(fronts[k].corners[2].z(), expected[k][3], 0.02) << k;
  }
}

Eigen::AlignedBox2d box(double x0, double z0, double x1, double z1) {
  return Eigen::AlignedBox2d(Eigen::Vector2d(x0, z0), Eigen::Vector2d(x1, z1));
}

// A pair of doors (0-0.4, 0.4-0.8 m) with vertical bars at their shared edge, and three drawers
// stacked at 0.8-1.2 m (0.1-0.4, 0.4-0.65 and 0.65-0.86 m high) with horizontal bars in their
// middle, 5 cm below their tops: the bars, and (below) the fronts.
const std::vector<Eigen::AlignedBox2d> kDoorsAndDrawersBars = {box(0.35, 0.62, 0.37, 0.78), box(0.43, 0.62, 0.45, 0.78),
                                                              box(0.94, 0.80, 1.06, 0.82), box(0.94, 0.59, 1.06, 0.61),
                                                              box(0.94, 0.34, 1.06, 0.36)};

void expectDoorsAndDrawers(const std::vector<DetectedFront>& fronts) {
  const std::vector<std::array<double, 4>> expected = {{0.0, 0.1, 0.4, 0.86}, {0.4, 0.1, 0.8, 0.86},
                                                       {0.8, 0.1, 1.2, 0.4}, {0.8, 0.4, 1.2, 0.65}, {0.8, 0.65, 1.2, 0.86}};
  ASSERT_NO_FATAL_FAILURE(expectRectangles(fronts, expected));
}

// A row of kDoorsAndDrawersBars and something more standing in front of it.
Cloud doorsAndDrawersWith(const Eigen::AlignedBox2d& more) {
  std::vector<Eigen::AlignedBox2d> bars = kDoorsAndDrawersBars;
  bars.push_back(more);
  return frontRowWithHandles(bars);
}

TEST(Fronts, HandlesLayOutAFrontRowWhoseGapsAreInvisible) {
  const std::vector<DetectedFront> fronts = frontsOfRow(frontRowWithHandles(kDoorsAndDrawersBars));
  ASSERT_NO_FATAL_FAILURE(expectDoorsAndDrawers(fronts));
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    EXPECT_EQ(fronts[k].cls, k < 2 ? "cabinet" : "drawer") << k;
  }
}

TEST(Fronts, ABarSeenInTwoPiecesIsOneHandle) {
  // The row of the test above, its top drawer's bar seen only at its two ends (noise, or the
  // shadows of its posts, hid 3 cm of its middle: three empty cells of the plane image). Two
  // pieces side by side at one height would be the handles of two fronts, and the layout would
  // cut the drawer stack in two.
  const Cloud cloud = frontRowWithHandles({box(0.35, 0.62, 0.37, 0.78), box(0.43, 0.62, 0.45, 0.78),
                                           box(0.94, 0.80, 0.98, 0.82), box(1.01, 0.80, 1.06, 0.82),
                                           box(0.94, 0.59, 1.06, 0.61), box(0.94, 0.34, 1.06, 0.36)});
  const std::vector<DetectedFront> fronts = frontsOfRow(cloud);
  ASSERT_NO_FATAL_FAILURE(expectDoorsAndDrawers(fronts));
  ASSERT_TRUE(fronts[4].handle.has_value());
  EXPECT_EQ(fronts[4].handle->kind, "bar");
  EXPECT_NEAR(fronts[4].handle->position.x(), 1.0, 0.01);
}

TEST(Fronts, APanelsEdgeStandingInFrontOfTheRowIsNoHandle) {
  // The row of the tests above, and in front of its second door the edge of a panel 3 cm out
  // (2 cm wide, 25 cm tall) that hides the door for 4 cm beside it: proud cells with the plane on
  // three sides only. Read as a handle it would be a second bar on that door.
  Cloud cloud = doorsAndDrawersWith(box(0.60, 0.15, 0.62, 0.40));
  const Eigen::AlignedBox2d hidden = box(0.62, 0.15, 0.66, 0.40);
  for (auto it = cloud.begin(); it != cloud.end();)
    it = it->y == 0.0f && hidden.contains(Eigen::Vector2d(it->x, it->z)) ? cloud.erase(it) : it + 1;
  const std::vector<DetectedFront> fronts = frontsOfRow(cloud);
  ASSERT_NO_FATAL_FAILURE(expectDoorsAndDrawers(fronts));
  ASSERT_TRUE(fronts[1].handle.has_value());
  EXPECT_NEAR(fronts[1].handle->position.x(), 0.44, 0.01);
}

TEST(Fronts, AStripStandingFartherOutThanHandlesDoIsNoHandle) {
  // The row of the tests above, and on its first door a strip 2 cm wide and 14 cm tall standing
  // 6 cm out, the plane round it (the edge of a shelf's side panel beside a row's end panel, seen
  // through a gap): shaped as a bar, but no pull stands that far out. Read as a second handle on
  // that door it would split the door in two.
  const Eigen::AlignedBox2d strip = box(0.10, 0.30, 0.12, 0.44);
  Cloud cloud = doorsAndDrawersWith(strip);
  for (Point& q : cloud)
    if (q.y < 0 && strip.contains(Eigen::Vector2d(q.x, q.z))) q.y = -0.06f;
  const std::vector<DetectedFront> fronts = frontsOfRow(cloud);
  ASSERT_NO_FATAL_FAILURE(expectDoorsAndDrawers(fronts));
  ASSERT_TRUE(fronts[0].handle.has_value());
  EXPECT_NEAR(fronts[0].handle->position.z(), 0.70, 0.02);
}

// The row of the tests above seen by `scans` scans alike, and a cluster of dust `radius` around
// (x, z), 3 cm in front of the first door, that the first scan alone saw (as densely as its
// returns there): no handle. Read as a second handle on that door it would split the door in two.
void expectDustOneScanSawIsNoHandle(int scans, double radius, double x, double z) {
  Cloud cloud = frontRowWithHandles(kDoorsAndDrawersBars);
  std::vector<std::uint64_t> views(cloud.size());
  for (std::size_t i = 0; i < views.size(); ++i) views[i] = std::uint64_t(1) << (i % scans);
  for (double dx = -radius; dx <= radius; dx += 0.0025)
    for (double dz = -radius; dz <= radius; dz += 0.0025) {
      if (dx * dx + dz * dz > radius * radius) continue;
      cloud.push_back(facingMinusY(x + dx, -0.03, z + dz));
      views.push_back(1);
    }
  const std::vector<DetectedFront> fronts = frontsOfRow(cloud, views);
  ASSERT_NO_FATAL_FAILURE(expectDoorsAndDrawers(fronts));
  ASSERT_TRUE(fronts[0].handle.has_value());
  EXPECT_NEAR(fronts[0].handle->position.z(), 0.70, 0.02);
}

TEST(Fronts, WhatOnlyOneOfTheScansSawStandingOutIsNoHandle) {
  // A knob-sized cluster, 3 cm across, that one scan of four saw: the others see its plane behind it.
  expectDustOneScanSawIsNoHandle(4, 0.015, 0.20, 0.30);
}

TEST(Fronts, AClusterOfDustAsSmallAsAKnobThatOneOfTwoScansSawIsNoHandle) {
  // A cluster 1.6 cm across that one scan of two saw: four cells, as few as a small knob in a
  // camera's noise shows in. Its points are one scan's, which is half of the scans around.
  expectDustOneScanSawIsNoHandle(2, 0.008, 0.205, 0.305);
}

// Two doors (0-0.4 and 0.4-0.8 m) hinged at their shared edge, their vertical bars near the
// row's ends at different heights. Handles alone read them as one 0.8 m column of two stacked
// fronts (each bar near a side edge), which explains them as well with one cut fewer. A sensor
// sees the carcass edge through the 3 mm gap between the doors: the odd point along it there,
// lighter than the fronts (whose colour is noisy), which parts them.
Cloud twoDoorsWithTheirGapSeenInColour(double gap_sighting_share) {
  Cloud cloud = frontRowWithHandles({box(0.03, 0.48, 0.05, 0.62), box(0.75, 0.68, 0.77, 0.82)}, 0.8);
  Random random(3, 0);
  for (Point& q : cloud) {
    const bool through_gap = std::abs(q.x - 0.4f) < 0.003f && q.y == 0.0f && random.uniform() < gap_sighting_share;
    const Eigen::Vector3d base = through_gap ? Eigen::Vector3d(235, 232, 225) : Eigen::Vector3d(120, 150, 185);
    const Eigen::Vector3d rgb = base + 6 * Eigen::Vector3d(random.gaussian(), random.gaussian(), random.gaussian());  // the camera's colour noise
    const Eigen::Vector3d clamped = rgb.cwiseMax(0.0).cwiseMin(255.0);
    q.r = std::uint8_t(clamped.x()), q.g = std::uint8_t(clamped.y()), q.b = std::uint8_t(clamped.z());
  }
  return cloud;
}

TEST(Fronts, TheCarcassSeenInColourThroughAGapPartsFrontsTheHandlesLeaveTogether) {
  const std::vector<DetectedFront> apart = frontsOfRow(twoDoorsWithTheirGapSeenInColour(0.25));
  ASSERT_NO_FATAL_FAILURE(expectRectangles(apart, {{0.0, 0.1, 0.4, 0.86}, {0.4, 0.1, 0.8, 0.86}}));
  EXPECT_EQ(apart[0].cls, "cabinet");
  EXPECT_EQ(apart[1].cls, "cabinet");
  // Without the sightings the same row is one column, cut between the bars.
  const std::vector<DetectedFront> together = frontsOfRow(twoDoorsWithTheirGapSeenInColour(0.0));
  ASSERT_FALSE(together.empty());
  for (const DetectedFront& f : together) EXPECT_GT(f.width(), 0.75);
}

// How a range camera sees a base-unit row facing -y: the spacing of its points, and the knobs.
struct CameraRow {
  double spacing = 0.0025;       // metres: 16 points a square centimetre, seen from about 1.5 m
  double knob_radius = 0.02;
  double knob_height = 0.015;    // metres the knobs' faces stand out
};

// A base-unit row facing -y seen by a range camera: 8 mm of noise along the view, knobs (in
// noise, only some of their cells reach their height on average), the counter top's edge 1.8 cm
// proud above the fronts and the plinth 1.9 cm recessed below them, both within the band the
// noise widens the plane to.
Cloud noisyRowWithKnobs(const std::vector<Eigen::Vector2d>& knobs, const CameraRow& row = {}) {
  Cloud cloud;
  Random random(7, 0);
  const auto add = [&](double x, double y, double z) { cloud.push_back(facingMinusY(x, y + 0.008 * random.gaussian(), z)); };
  const auto onKnob = [&](double x, double z) {
    return std::any_of(knobs.begin(), knobs.end(), [&](const auto& k) { return (Eigen::Vector2d(x, z) - k).norm() < row.knob_radius; });
  };
  for (double x = row.spacing / 2; x < 1.6; x += row.spacing)
    for (double z = 0.06 + row.spacing / 2; z < 0.90; z += row.spacing) {
      const double y = z < 0.10 ? 0.019 : z > 0.87 ? -0.018 : onKnob(x, z) ? -row.knob_height : 0.0;
      add(x, y, z);
    }
  return cloud;
}

// Two doors (0-0.5, 0.5-1.0 m) with knobs 4 cm from their free edges, and a drawer over a door
// at 1.0-1.6 m, the drawer's knob in its middle, the door's near its free edge.
const std::vector<Eigen::Vector2d> kRowKnobs = {{0.46, 0.74}, {0.96, 0.74}, {1.30, 0.81}, {1.04, 0.58}};

void expectRowOfKnobbedFronts(const std::vector<DetectedFront>& fronts) {
  const std::vector<std::array<double, 4>> expected = {{0.0, 0.1, 0.5, 0.86}, {0.5, 0.1, 1.0, 0.86},
                                                       {1.0, 0.1, 1.6, 0.70}, {1.0, 0.70, 1.6, 0.86}};
  ASSERT_NO_FATAL_FAILURE(expectRectangles(fronts, expected));
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    ASSERT_TRUE(fronts[k].handle.has_value()) << k;
    EXPECT_EQ(fronts[k].handle->kind, "knob") << k;
    EXPECT_EQ(fronts[k].cls, k < 3 ? "cabinet" : "drawer") << k;
  }
}

TEST(Fronts, KnobsInCameraNoiseAndTheCounterEdgeAboveDoNotMisplaceTheFronts) {
  expectRowOfKnobbedFronts(frontsOfRow(noisyRowWithKnobs(kRowKnobs)));
}

TEST(Fronts, KnobsOnARowSeenSparselyShowInPooledCells) {
  // The end of a row that only the edge of one view saw: two points a cell, each 8 mm off, and
  // knobs 3 cm across standing 3 cm out. Few of their cells average a handle's height out
  // beyond the noise; nine cells' points together do.
  CameraRow sparse;
  sparse.spacing = 0.007, sparse.knob_radius = 0.015, sparse.knob_height = 0.03;
  expectRowOfKnobbedFronts(frontsOfRow(noisyRowWithKnobs(kRowKnobs, sparse)));
}

TEST(Fronts, SmallKnobsInCameraNoiseShowInFourCells) {
  // Knobs 2.4 cm across standing 3 cm out, in the camera's noise: the cells they half fill fall
  // short of a handle's height, and some show in four cells only.
  CameraRow small;
  small.knob_radius = 0.012, small.knob_height = 0.03;
  expectRowOfKnobbedFronts(frontsOfRow(noisyRowWithKnobs(kRowKnobs, small)));
}

// Two wall-cabinet doors facing -y (0-0.4 and 0.4-0.8 m, seen from 1.45 m up to 1.95 m) as a
// laser sees them from below and to the left: `returns` a square centimetre at random, 3 mm of
// noise along the view. Door 0 has a knob 3 cm across near its free edge, door 1 a vertical bar
// 1.2 cm wide whose foot is 2 cm above the doors' lower edge; both stand 3 cm out and hide the
// plane behind them (the bar's underside and sides, seen as well, double the returns there; the
// knob's, where `knob_sides_seen`). With `shadows`, the sensor's view past them hides the plane
// 2 cm above the knob and 1.8 cm to the right of the bar. With `ragged_top`, the views end
// between 1.75 and 1.95 m, fewer reaching higher: above 1.75 m the returns thin out to none at
// 1.95 m (as the square of the distance left to it).
Cloud wallDoorsSeenSparselyFromBelow(double returns, bool knob_sides_seen, bool shadows, bool ragged_top = false) {
  Cloud cloud;
  Random random(11, 0);
  const Eigen::Vector2d knob(0.36, 1.53);
  const Eigen::AlignedBox2d bar = box(0.434, 1.47, 0.446, 1.59), bar_shadow = box(0.446, 1.47, 0.464, 1.59);
  const auto onKnob = [&](const Eigen::Vector2d& q) { return (q - knob).norm() < 0.015; };
  const auto inKnobShadow = [&](const Eigen::Vector2d& q) {
    return std::abs(q.x() - knob.x()) < 0.015 && q.y() > knob.y() && q.y() < knob.y() + 0.02;
  };
  const auto add = [&](const Eigen::Vector2d& q, double out) {
    cloud.push_back(facingMinusY(q.x(), -out + 0.003 * random.gaussian(), q.y()));
  };
  for (int k = 0; k < int(returns * 80 * 50); ++k) {
    const Eigen::Vector2d q(0.8 * random.uniform(), 1.45 + 0.5 * random.uniform());
    if (ragged_top && q.y() > 1.75 && random.uniform() > std::pow((1.95 - q.y()) / 0.2, 2)) continue;
    if (bar.contains(q) || (knob_sides_seen && onKnob(q))) {
      add(q, 0.03), add(q, 0.03);
    } else if (onKnob(q)) {
      add(q, 0.03);
    } else if (!shadows || (!inKnobShadow(q) && !bar_shadow.contains(q))) {
      add(q, 0.0);
    }
  }
  return cloud;
}

// Door 0's knob near x = 0.36 m and door 1's vertical bar near x = 0.44 m.
void expectTheWallDoorsHandles(const std::vector<DetectedFront>& fronts) {
  ASSERT_EQ(fronts.size(), 2u);
  ASSERT_TRUE(fronts[0].handle.has_value());
  EXPECT_EQ(fronts[0].handle->kind, "knob");
  EXPECT_NEAR(fronts[0].handle->position.x(), 0.36, 0.01);
  ASSERT_TRUE(fronts[1].handle.has_value());
  EXPECT_TRUE(fronts[1].handle->vertical);
  EXPECT_NEAR(fronts[1].handle->position.x(), 0.44, 0.01);
}

TEST(Fronts, HandlesWhoseShadowsHideThePlaneOnOneSidePartWallDoors) {
  // Two returns a square centimetre. Each handle's shadow empties most cells beside it on one
  // side: the plane's share there is taken among the cells that hold a point. Taken among all of
  // them, the knob is no handle and door 0 no front.
  const std::vector<DetectedFront> fronts = frontsOfRow(wallDoorsSeenSparselyFromBelow(2.0, true, true));
  ASSERT_NO_FATAL_FAILURE(expectRectangles(fronts, {{0.0, 1.45, 0.4, 1.95}, {0.4, 1.45, 0.8, 1.95}}));
  expectTheWallDoorsHandles(fronts);
}

TEST(Fronts, AKnobWhoseCellsHoldAPointOrTwoShowsInPooledCells) {
  // 1.25 returns a square centimetre, the knob's face only: a third of its cells hold one point,
  // too few for a cell's own mean, and under two-thirds the two a cell needs. Its cells with one
  // point show it in their pooled neighbourhoods; without them the knob is no handle and door 0
  // no front. (The doors' tops, this sparse, are not asserted: the layout's columns are.)
  const std::vector<DetectedFront> fronts = frontsOfRow(wallDoorsSeenSparselyFromBelow(1.25, false, false));
  ASSERT_NO_FATAL_FAILURE(expectTheWallDoorsHandles(fronts));
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    EXPECT_NEAR(fronts[k].corners[0].x(), 0.4 * double(k), 0.02) << k;
    EXPECT_NEAR(fronts[k].corners[1].x(), 0.4 * double(k + 1), 0.02) << k;
  }
}

TEST(Fronts, WallDoorsAreNotCutDownToWhereTheirViewsBeginToThin) {
  // Where the views of the doors end raggedly, the border of what was seen shows lines across
  // them every 2 cm or so. The strip above the highest line is a sliver too thin for a front; cut
  // off as one, the strip above the next line down is one too, and so on: the doors ended at
  // 1.78 and 1.80 m. A strip is a sliver only where it is seen at least half as fully as the
  // rest of the front (a plinth, a reveal).
  const std::vector<DetectedFront> fronts = frontsOfRow(wallDoorsSeenSparselyFromBelow(2.0, true, false, true));
  ASSERT_NO_FATAL_FAILURE(expectTheWallDoorsHandles(fronts));
  for (const DetectedFront& f : fronts) EXPECT_GT(f.corners[2].z(), 1.85);
}

struct SimulatedModel {
  nlohmann::json truth;
  MergeResult merged;
};

SimulatedModel laserKitchen(const test::ScratchDir& dir) {
  sim::SimulationParams p;
  p.sensor = sim::laserSensor();
  p.views = 8;
  p.seed = p.kitchen.seed = 3;
  p.kitchen.open_fronts = {0, 1, 2, 5};
  sim::simulateSession(p, dir.path());
  MergeParams merge;
  merge.trust_poses = true;
  return {nlohmann::json::parse(test::readText(dir.file("ground_truth.json"))), mergeSession(readSession(dir.path()), merge)};
}

TEST(Fronts, ASimulatedKitchenRowIsFoundWithHowItsFrontsOpen) {
  test::ScratchDir dir;
  const SimulatedModel s = laserKitchen(dir);
  ASSERT_TRUE(s.merged.open_model.has_value());
  const EnvironmentModel m = modelEnvironment(s.merged.model, EnvironmentParams{}, &*s.merged.open_model);
  const nlohmann::json scores = sim::evaluateMap(s.truth, environmentDocument(m, {}), "segments");
  // The laser's sweep reaches the wall cabinets' tops (15 fronts, all seen; corner error 2.5 cm).
  EXPECT_GE(scores["front_recall"].get<double>(), 0.95) << scores.dump();
  EXPECT_GE(scores["front_precision"].get<double>(), 0.95) << scores.dump();
  EXPECT_GE(scores["door_drawer_accuracy"].get<double>(), 0.95) << scores.dump();
  EXPECT_LT(scores["corner_error"].get<double>(), 0.03) << scores.dump();
  EXPECT_EQ(scores["opened_matched"].get<int>(), 4) << scores.dump();
  EXPECT_EQ(scores["opened_articulation_accuracy"].get<double>(), 1.0) << scores.dump();
  EXPECT_LT(scores["table_height_error"].get<double>(), 0.01) << scores.dump();
  // The chairs and the table's legs are obstacles; so is the shelf unit's frame where the boards
  // that would explain it are missed (one of the 6 mapped here is no true obstacle).
  EXPECT_EQ(scores["obstacle_recall"].get<double>(), 1.0) << scores.dump();
  EXPECT_GE(scores["obstacle_precision"].get<double>(), 0.8) << scores.dump();
  // The carcasses stand 58 cm deep plus the 19 mm fronts against the back wall.
  for (const DetectedFront& f : m.fronts) {
    if (f.depth && f.corners[0].z() < 1.0) {
      EXPECT_NEAR(*f.depth, 0.599, 0.02);
    }
  }
  // The opened doors turned by about the simulator's 70 degrees, the drawers came out about 30 cm.
  for (const Articulation& a : m.articulations) {
    if (!a.observed) continue;
    if (a.type == "revolute") {
      EXPECT_NEAR(a.opening, 70 * M_PI / 180, 10 * M_PI / 180);
    }
    if (a.type == "prismatic") {
      EXPECT_NEAR(a.opening, 0.30, 0.04);
    }
  }
}

// A kitchen seen by the RGB-D camera at 448 x 336 rays from 8 views (as bench_map's sessions),
// fused at its true poses. The row's ends are seen sparsely, by the edge of one view or two.
class CameraKitchenFronts : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(CameraKitchenFronts, AreFoundWhereTheRowIsSeenSparsely) {
  test::ScratchDir dir;
  sim::SimulationParams p;
  p.sensor.columns = 448, p.sensor.rows = 336;
  p.views = 8;
  p.seed = p.kitchen.seed = GetParam();
  sim::simulateSession(p, dir.path());
  MergeParams merge;
  merge.trust_poses = true;
  const MergeResult merged = mergeSession(readSession(dir.path()), merge);
  const EnvironmentModel m = modelEnvironment(merged.model, EnvironmentParams{});
  const nlohmann::json truth = nlohmann::json::parse(test::readText(dir.file("ground_truth.json")));
  const nlohmann::json scores = sim::evaluateMap(truth, environmentDocument(m, {}), "segments");
  EXPECT_GE(scores["front_recall"].get<double>(), 0.9) << scores.dump();
  EXPECT_GE(scores["front_precision"].get<double>(), 0.9) << scores.dump();
  EXPECT_GE(scores["door_drawer_accuracy"].get<double>(), 0.95) << scores.dump();
}

// Seed 1: a drawer's knob at the height of the next door's bar; seed 5: knobs at the sparse end;
// seed 3: a door's bar whose proud cells noise scatters thinly over its extent; seed 9: a stack
// of drawers whose top bar shows in two pieces; seed 10: noise's tail standing out in a patch on
// a door (eleven points where a cell typically holds nine), which read as a bar split the door.
INSTANTIATE_TEST_SUITE_P(Seeds, CameraKitchenFronts, ::testing::Values(1u, 5u, 3u, 9u, 10u));

}  // namespace
}  // namespace kitchenmap
