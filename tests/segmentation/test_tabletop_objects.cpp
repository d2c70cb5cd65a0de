// Objects on a table, seen as a sensor sees them: open vessels, mugs with handles and bottles
// stay whole (rims are convex, handles and necks too thin to be objects), objects standing apart
// stay apart, and touching objects (a box on a box, two cans side by side) are cut where their
// surfaces fold inward.
#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/normals.h"
#include "core/random.h"
#include "segmentation/tabletop_objects.h"
#include "simulation/kitchenware.h"
#include "simulation/raycaster.h"

namespace kitchenmap {
namespace {

struct TableView {
  Cloud cloud;
  std::vector<int> part;  // per point: the mesh part it hit (0 the table, objects from 1)
  std::vector<ObjectCandidate> objects;
};

// How the table is seen: by default by a sensor 1 m in front of it and 0.7 m above it, looking at
// its middle, rays 1.2 milliradians apart (about 1.3 mm at the objects), 1 mm range noise.
struct ViewOptions {
  double outline_front = -0.3;  // y: the table's outline, as found, from here back
  Eigen::Vector3d eye = Eigen::Vector3d(0, -1.0, 1.45);
  double range_noise = 0.001;   // metres
  double normal_radius = 0.01;  // metres
  int ray_stride = 1;           // every this many rays across and down
  int lowest_row = 250;         // rays further down than this many steps from the middle are out of view
  int highest_row = -250;       // and rays further up than this
  bool sensor_known = false;    // the object stage is told where the sensor was (line_of_sight.h)
  bool back_wall = false;       // a wall stands 0.5 m behind the table
};

// The point the sensor looks at, and the radians between its rays.
const Eigen::Vector3d kViewTarget(0, 0, 0.8);
constexpr double kRayAngle = 0.0012;

// How many rays from the middle of the view of a sensor at `eye` the ray through `p` is.
int raysFromMiddle(const Eigen::Vector3d& eye, const Eigen::Vector3d& p) {
  return int(std::acos((kViewTarget - eye).normalized().dot((p - eye).normalized())) / kRayAngle);
}

// A 60 x 60 cm table top at 0.75 m under the given objects, seen as `options` say, and the
// objects found on it.
TableView viewOfTable(const std::vector<std::pair<sim::TriangleMesh, Eigen::Vector3d>>& objects, Random& random,
                      const ViewOptions& options = {}) {
  sim::TriangleMesh scene;
  scene.append(sim::makeBox({0.6, 0.6, 0.02}), Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.74)), 0);
  if (options.back_wall) scene.append(sim::makeBox({3.0, 0.1, 3.0}), Eigen::Isometry3d(Eigen::Translation3d(0, 0.85, 1.5)), -1);
  for (std::size_t k = 0; k < objects.size(); ++k)
    scene.append(objects[k].first, Eigen::Isometry3d(Eigen::Translation3d(objects[k].second)), int(k) + 1);
  const Eigen::Vector3d eye = options.eye;
  const Eigen::Vector3d forward = (kViewTarget - eye).normalized(), right = forward.cross(Eigen::Vector3d::UnitZ()).normalized(),
                        down = forward.cross(right);
  const sim::Raycaster caster(scene);
  TableView view;
  for (int j = options.highest_row; j <= options.lowest_row; j += options.ray_stride)
    for (int i = -350; i <= 350; i += options.ray_stride) {
      const Eigen::Vector3d ray = (forward + right * (i * kRayAngle) + down * (j * kRayAngle)).normalized();
      const auto hit = caster.cast(eye, ray, 3.0);
      if (!hit) continue;
      Point q;
      q.getVector3fMap() = (eye + (hit->range + options.range_noise * random.gaussian()) * ray).cast<float>();
      view.cloud.push_back(q);
      view.part.push_back(scene.face_part[hit->face]);
    }
  NormalParams normals;
  normals.radius = options.normal_radius;
  normals.viewpoint = eye.cast<float>();
  estimateNormals(view.cloud, normals);
  SupportSurface table;
  for (std::uint32_t i = 0; i < view.cloud.size(); ++i)
    if (view.part[i] == 0 && std::abs(view.cloud[i].z - 0.75) < 2.5 * options.range_noise + 0.0075) table.points.push_back(i);
  table.plane = Eigen::Vector4d(0, 0, 1, -0.75);
  const double front = options.outline_front;
  table.polygon = {{-0.3, front, 0.75}, {0.3, front, 0.75}, {0.3, 0.3, 0.75}, {-0.3, 0.3, 0.75}};
  const std::vector<std::uint64_t> views(options.sensor_known ? view.cloud.size() : 0, 1);
  const std::vector<Viewpoint> sensor = {{eye, 1}};
  view.objects = findObjectsOn(view.cloud, {table}, ObjectParams{}, 0, {}, views, options.sensor_known ? sensor : std::vector<Viewpoint>{});
  return view;
}

// Every object found is one of the objects placed, each of them found once: at least 95% of an
// object's points hit one placed object, and no two objects are mostly the same one.
void expectOneObjectPerPlacedObject(const TableView& view, std::size_t placed) {
  ASSERT_EQ(view.objects.size(), placed);
  std::vector<int> found;
  for (const ObjectCandidate& o : view.objects) {
    std::map<int, std::size_t> hits;
    for (std::uint32_t i : o.points) ++hits[view.part[i]];
    const auto most = std::max_element(hits.begin(), hits.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    EXPECT_GE(double(most->second), 0.95 * double(o.points.size())) << "object of placed object " << most->first;
    EXPECT_GE(most->first, 1);
    found.push_back(most->first);
  }
  std::sort(found.begin(), found.end());
  EXPECT_TRUE(std::adjacent_find(found.begin(), found.end()) == found.end());
}

TEST(TabletopObjects, ABowlAMugAndABoxOnATableAreThreeObjects) {
  Random random(11, 0);
  std::vector<std::pair<sim::TriangleMesh, Eigen::Vector3d>> objects;
  const char* classes[] = {"bowl", "mug", "box"};
  for (int k = 0; k < 3; ++k) objects.emplace_back(sim::makeKitchenware(classes[k], random), Eigen::Vector3d(-0.2 + 0.2 * k, 0, 0.75));
  const TableView view = viewOfTable(objects, random);
  expectOneObjectPerPlacedObject(view, 3);
  std::vector<double> x;
  for (const ObjectCandidate& o : view.objects) {
    EXPECT_NEAR(o.centroid.y(), 0, 0.06);
    x.push_back(o.centroid.x());
  }
  std::sort(x.begin(), x.end());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[k], -0.2 + 0.2 * k, 0.06);
}

// A mug's handle and a bottle's neck meet the rest in folds, but are too thin to be objects.
TEST(TabletopObjects, MugsWithHandlesAndBottlesStayWhole) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Random random(seed, 0);
    std::vector<std::pair<sim::TriangleMesh, Eigen::Vector3d>> objects;
    for (const char* cls : {"mug", "bottle", "mug"})
      objects.emplace_back(sim::makeKitchenware(cls, random), Eigen::Vector3d(-0.2 + 0.2 * double(objects.size()), 0, 0.75));
    expectOneObjectPerPlacedObject(viewOfTable(objects, random), 3);
  }
}

// Objects begin where the table's noise allows, 1.5 cm up on a table as smooth as this one (1 mm
// noise), not at a fixed 3 cm: a plate 1.5-2.5 cm tall is found, and a can keeps its foot.
TEST(TabletopObjects, APlateIsFoundAndACanKeepsItsFoot) {
  Random random(15, 0);
  const TableView view = viewOfTable({{sim::makeKitchenware("plate", random), {-0.1, 0, 0.75}},
                                      {sim::makeKitchenware("can", random), {0.15, 0, 0.75}}}, random);
  expectOneObjectPerPlacedObject(view, 2);
  for (const ObjectCandidate& o : view.objects) EXPECT_LT(o.bbox.min().z(), 0.75 + 0.016);
}

TEST(TabletopObjects, ABoxStackedOnABoxIsTwoObjects) {
  Random random(12, 0);
  const TableView view = viewOfTable({{sim::makeBox({0.24, 0.18, 0.08}), {0, 0, 0.79}},
                                      {sim::makeBox({0.14, 0.12, 0.06}), {0.02, 0.01, 0.86}}}, random);
  expectOneObjectPerPlacedObject(view, 2);
}

TEST(TabletopObjects, TouchingCansAreTwoObjects) {
  Random random(13, 0);
  const double radius = 0.035;
  const TableView view = viewOfTable({{sim::makeCylinder(radius, 0.12), {-radius, 0, 0.75}},
                                      {sim::makeCylinder(radius, 0.10), {radius, 0, 0.75}}}, random);
  expectOneObjectPerPlacedObject(view, 2);
}

TEST(TabletopObjects, TouchingBoxesSideBySideAreTwoObjects) {
  Random random(14, 0);
  // The right box stands 4 cm further forward, so the sensor sees its left side meet the other's front.
  const TableView view = viewOfTable({{sim::makeBox({0.12, 0.10, 0.20}), {0.04, 0, 0.85}},
                                      {sim::makeBox({0.12, 0.12, 0.14}), {0.16, -0.03, 0.82}}}, random);
  expectOneObjectPerPlacedObject(view, 2);
}

// A book 1 cm thick ends below where objects begin (1.5 cm here); it is found by its top, and the
// foot of the can touching it, whose side faces sideways, does not join it.
TEST(TabletopObjects, AFlatBookBesideACanIsItsOwnObject) {
  Random random(16, 0);
  const TableView view = viewOfTable({{sim::makeBox({0.16, 0.22, 0.01}), {-0.08, 0, 0.755}},
                                      {sim::makeCylinder(0.035, 0.12), {0.035, 0, 0.75}}}, random);
  expectOneObjectPerPlacedObject(view, 2);
}

// A flat part that holds the whole of an object standing on it is what that object stands on.
// (The mug stands at the back, so that the book's top is seen in one piece: a top cut in two by
// what stands on it comes out as two flat objects.)
TEST(TabletopObjects, AMugOnABookIsTwoObjects) {
  Random random(17, 0);
  const TableView view = viewOfTable({{sim::makeBox({0.16, 0.22, 0.012}), {0, 0, 0.756}},
                                      {sim::makeKitchenware("mug", random), {0.0, 0.06, 0.762}}}, random);
  expectOneObjectPerPlacedObject(view, 2);
}

// In 1 cm of range noise the table's points spread as far as a 2 cm disc stands out of it, so
// no height alone tells them apart; their means over 2 cm do. A board 6 mm thick, as high as
// two scans of the table fused apart might leave a piece of it, stays part of the table.
TEST(TabletopObjects, AFlatDiscInNoiseAsWideAsItIsTallIsFoundOnAveragedHeights) {
  Random random(21, 0);
  ViewOptions noisy;
  noisy.range_noise = 0.010;
  noisy.normal_radius = 0.03;
  noisy.ray_stride = 4;
  const TableView view = viewOfTable({{sim::makeCylinder(0.11, 0.02), {0.1, 0, 0.75}},
                                      {sim::makeBox({0.2, 0.2, 0.006}), {-0.15, 0.1, 0.753}}}, random, noisy);
  expectOneObjectPerPlacedObject(view, 1);
  EXPECT_LT((view.objects[0].centroid.head<2>() - Eigen::Vector2d(0.1, 0)).norm(), 0.02);
}

// A sensor looking across a table often misses its front strip, and the table's outline ends
// short of what stands there. A mug there is still an object; a chair's back rising past the
// table's edge, which goes on below the table top, is not.
TEST(TabletopObjects, AMugBeyondTheOutlineIsAnObjectAChairBackIsNot) {
  Random random(19, 0);
  const TableView view = viewOfTable({{sim::makeKitchenware("mug", random), {0.1, -0.24, 0.75}},
                                      {sim::makeBox({0.4, 0.02, 0.45}), {-0.1, -0.315, 0.625}}}, random, {-0.22});
  ASSERT_EQ(view.objects.size(), 1u);
  std::size_t of_mug = 0;
  for (std::uint32_t i : view.objects[0].points) of_mug += view.part[i] == 1;
  EXPECT_GE(double(of_mug), 0.95 * double(view.objects[0].points.size()));
  EXPECT_NEAR(view.objects[0].centroid.y(), -0.24, 0.01);
}

// A sensor right above a box sees its top and none of its sides, nor the table under it: the top
// floats 24 cm over the table, and is still a box standing there. A board that does float 20 cm
// over the table leaves the table under it seen from the side, and is no object on it; nor is
// one floating beyond the table's outline, where no surface could be seen under it.
TEST(TabletopObjects, ABoxSeenOnlyFromAboveStandsOnTheTableABoardAboveItFloats) {
  Random random(20, 0);
  const TableView from_above = viewOfTable({{sim::makeBox({0.14, 0.21, 0.24}), {0, 0, 0.87}}}, random, {-0.3, {0, -0.02, 1.65}});
  ASSERT_EQ(from_above.objects.size(), 1u);
  EXPECT_NEAR(from_above.objects[0].centroid.z(), 0.87, 0.01);
  EXPECT_NEAR(from_above.objects[0].bbox.min().z(), 0.75, 0.01);
  const TableView boards = viewOfTable({{sim::makeBox({0.20, 0.15, 0.01}), {0, 0, 0.955}},
                                        {sim::makeBox({0.20, 0.05, 0.01}), {0.15, -0.26, 0.955}}}, random, {-0.22});
  EXPECT_TRUE(boards.objects.empty());
}

// The sensor sees the front of a can and the top and front of a box. Each object's centre is the
// middle of the whole (a can's axis), halfway up, where the mean of its points seen lies a
// centimetre or more towards the sensor; the can's box reaches round its circle.
TEST(TabletopObjects, AnObjectsCentreIsTheMiddleOfTheWholeNotOfWhatIsSeen) {
  Random random(18, 0);
  const Eigen::Vector3d can(0.15, 0.05, 0.75), box(-0.05, 0.0, 0.80);
  const TableView view = viewOfTable({{sim::makeCylinder(0.035, 0.12), can}, {sim::makeBox({0.12, 0.08, 0.10}), box}}, random);
  expectOneObjectPerPlacedObject(view, 2);
  for (const ObjectCandidate& o : view.objects) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t i : o.points) mean += view.cloud[i].getVector3fMap().cast<double>() / double(o.points.size());
    const bool is_can = view.part[o.points.front()] == 1;
    const Eigen::Vector3d truth = is_can ? Eigen::Vector3d(can + Eigen::Vector3d(0, 0, 0.06)) : box;
    EXPECT_GT((mean - truth).head<2>().norm(), 0.01) << (is_can ? "can" : "box");
    EXPECT_LT((o.centroid - truth).head<2>().norm(), is_can ? 0.004 : 0.01) << (is_can ? "can" : "box");
    EXPECT_NEAR(o.centroid.z(), truth.z(), 0.005);
    if (is_can) {
      EXPECT_NEAR(o.bbox.sizes().x(), 0.07, 0.006);
    }
  }
}

// A long box turned 30 degrees shows the sensor two faces meeting at a corner, and their points
// lie close to a circle wider than the box, about a centre 13 cm off the box's. Their normals do
// not point away from that centre, as a round object's would, so the box keeps the middle of its
// footprint (0.24 x 0.10 m turned 30 degrees: 0.258 m along x).
TEST(TabletopObjects, ABoxSeenAtACornerIsNotTakenForARoundObject) {
  Random random(19, 0);
  sim::TriangleMesh turned;
  turned.append(sim::makeBox({0.24, 0.10, 0.24}), Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ())), 0);
  const Eigen::Vector3d box(0.0, 0.05, 0.87);
  const TableView view = viewOfTable({{turned, box}}, random);
  expectOneObjectPerPlacedObject(view, 1);
  EXPECT_LT((view.objects[0].centroid - box).head<2>().norm(), 0.01);
  EXPECT_NEAR(view.objects[0].bbox.sizes().x(), 0.258, 0.01);
}

// A sensor close to the table looks down at it steeply, and the table's front strip lies below
// its field of view: the outline found begins 2 cm behind the middle. A bottle standing on the
// strip shows only its upper part, from 12 cm up, which is more than an object beyond the outline
// may float. Told where the sensor was, the object stage finds that no ray looked below the
// bottle, and it stands; a board floating as high above the strip, with the table seen through
// the space below it, still floats.
TEST(TabletopObjects, ABottleWhoseFootIsOutOfViewStandsABoardSeenThroughBelowFloats) {
  Random random(20, 0);
  ViewOptions cut;
  cut.eye = Eigen::Vector3d(0, -0.45, 1.6);
  cut.outline_front = 0.02;
  cut.lowest_row = raysFromMiddle(cut.eye, Eigen::Vector3d(0, cut.outline_front, 0.75));
  const std::vector<std::pair<sim::TriangleMesh, Eigen::Vector3d>> bottle = {{sim::makeCylinder(0.03, 0.28), {0.1, -0.05, 0.75}}};
  const TableView unknown = viewOfTable(bottle, random, cut);
  EXPECT_TRUE(unknown.objects.empty());
  cut.sensor_known = true;
  const TableView known = viewOfTable(bottle, random, cut);
  ASSERT_EQ(known.objects.size(), 1u);
  EXPECT_NEAR(known.objects[0].centroid.z(), 0.75 + 0.14, 0.01);
  ViewOptions seen = cut;
  seen.lowest_row = 250;
  const TableView board = viewOfTable({{sim::makeBox({0.20, 0.06, 0.01}), {0.1, -0.05, 0.89}}}, random, seen);
  EXPECT_TRUE(board.objects.empty());
}

// A sensor in front of a table, pitched down, misses a strip of it 45 cm deep, and sees a bottle
// standing 20 cm in front of what it saw of the table only from its middle up. Told where
// the sensor was, the object stage knows the table under the bottle lay out of view, and the
// bottle stands there. A box as far beyond the back edge, where the sensor saw the space under
// it, stands on nothing.
TEST(TabletopObjects, ABottleOnTheStripOfTheTableOutOfViewStandsABoxBeyondItsBackEdgeDoesNot) {
  Random random(22, 0);
  ViewOptions strip;
  strip.outline_front = 0.15;
  strip.lowest_row = raysFromMiddle(strip.eye, Eigen::Vector3d(0, strip.outline_front, 0.75));
  const std::vector<std::pair<sim::TriangleMesh, Eigen::Vector3d>> scene = {
      {sim::makeCylinder(0.03, 0.28), {0.1, -0.05, 0.75}}, {sim::makeBox({0.1, 0.1, 0.2}), {-0.1, 0.55, 0.85}}};
  const TableView unknown = viewOfTable(scene, random, strip);
  EXPECT_TRUE(unknown.objects.empty());  // both beyond the 10 cm margin
  strip.sensor_known = true;
  const TableView known = viewOfTable(scene, random, strip);
  ASSERT_EQ(known.objects.size(), 1u);
  EXPECT_NEAR(known.objects[0].centroid.y(), -0.05, 0.01);
  EXPECT_NEAR(known.objects[0].centroid.z(), 0.75 + 0.14, 0.01);
  for (std::uint32_t i : known.objects[0].points) ASSERT_EQ(known.part[i], 1);
}

// A bottle whose top lies above the sensor's field of view may be taller than seen; one seen
// whole, with the wall behind it seen above it, or seen by a sensor not known, is not marked.
TEST(TabletopObjects, ABottleWhoseTopIsOutOfViewIsMarkedSo) {
  Random random(21, 0);
  ViewOptions whole;
  whole.sensor_known = true;
  whole.back_wall = true;
  ViewOptions cut = whole;
  cut.highest_row = -raysFromMiddle(whole.eye, Eigen::Vector3d(0.1, -0.05, 0.75 + 0.14));
  const std::vector<std::pair<sim::TriangleMesh, Eigen::Vector3d>> bottle = {{sim::makeCylinder(0.03, 0.28), {0.1, -0.05, 0.75}}};
  for (const auto& [options, out_of_view] : {std::pair{whole, false}, std::pair{cut, true}}) {
    const TableView view = viewOfTable(bottle, random, options);
    ASSERT_EQ(view.objects.size(), 1u);
    EXPECT_EQ(view.objects[0].top_out_of_view, out_of_view);
    if (out_of_view) EXPECT_LT(view.objects[0].bbox.max().z(), 0.75 + 0.24);  // its top was cut off
    else EXPECT_GT(view.objects[0].bbox.max().z(), 0.75 + 0.26);
  }
  cut.sensor_known = false;
  const TableView unknown = viewOfTable(bottle, random, cut);
  ASSERT_EQ(unknown.objects.size(), 1u);
  EXPECT_FALSE(unknown.objects[0].top_out_of_view);
}

}  // namespace
}  // namespace kitchenmap
