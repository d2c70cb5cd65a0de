// Object classification: the pair features against PCL's, invariance of the object features,
// object meshes, the scaling of histogram features, and a small training run end to end.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "classification/model_file.h"
#include "classification/object_mesh.h"
#include "classification/pair_features.h"
#include "classification/training.h"
#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/errors.h"
#include "simulation/kitchenware.h"
#include "simulation/mesh.h"
#include "simulation/mesh_surface.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

TEST(PairFeatures, EqualPclsComputePairFeaturesOnTheBunny) {
  // ../shared/data/README.md: PCL's unit test values for points 0 and 12 of bun0.pcd, in PCL's
  // order (angle, v.n2, u.d/|d|, |d|).
  const CloudData bunny = readCloud(test::sharedData("pcl-oracles/bun0.pcd"));
  ASSERT_TRUE(bunny.fields.normals);
  const auto f = pairFeatures(bunny.cloud[0].getVector3fMap().cast<double>(), bunny.cloud[0].getNormalVector3fMap().cast<double>(),
                              bunny.cloud[12].getVector3fMap().cast<double>(), bunny.cloud[12].getNormalVector3fMap().cast<double>());
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR((*f)[0], 0.006130, 1e-4);   // f1 = |d|
  EXPECT_NEAR((*f)[1], -0.040221, 1e-4);  // f2 = v . n2
  EXPECT_NEAR((*f)[2], -0.072575, 1e-4);  // f3 = the angle
  EXPECT_NEAR((*f)[3], 0.068133, 1e-4);   // f4 = u . d / |d|
}

TEST(PairFeatures, DoNotDependOnThePairsOrder) {
  const Eigen::Vector3d p1(0, 0, 0), n1 = Eigen::Vector3d(0.1, 0.2, 1).normalized();
  const Eigen::Vector3d p2(0.03, 0.01, 0.005), n2 = Eigen::Vector3d(-0.3, 0.1, 1).normalized();
  const auto a = pairFeatures(p1, n1, p2, n2), b = pairFeatures(p2, n2, p1, n1);
  ASSERT_TRUE(a && b);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR((*a)[k], (*b)[k], 1e-12) << k;
}

TEST(ObjectFeatures, AreTheSameForTheObjectTurnedAndMoved) {
  Random random(5, 0);
  const sim::TriangleMesh mug = sim::makeKitchenware("mug", random);
  const Cloud points = sampleSurface(mug, 0.004, 0.0, random);
  Cloud moved = points;
  const Eigen::Isometry3d motion = Eigen::Translation3d(1.5, -0.3, 0.9) * Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ());
  for (Point& p : moved) p.getVector3fMap() = (motion * p.getVector3fMap().cast<double>()).cast<float>();
  const FeatureParams params;
  const std::vector<double> a = objectFeatures(points, params), b = objectFeatures(moved, params);
  ASSERT_EQ(a.size(), params.size());
  double difference = 0, total = 0;
  for (std::size_t k = 0; k < a.size(); ++k) difference += std::abs(a[k] - b[k]), total += std::abs(a[k]);
  EXPECT_LT(difference / total, 0.02);
}

TEST(ObjectFeatures, AnObjectsHeightCountsFromTheSurfaceItStandsOn) {
  // A box whose lowest 2 cm the table's noise took, as in a scan: from its points alone it is
  // 2 cm short; from the table under it, whole.
  Random random(6, 0);
  const sim::TriangleMesh box = sim::makeKitchenware("box", random);
  const Cloud whole = sampleSurface(box, 0.004, 0.0, random);
  double bottom = INFINITY, top = -INFINITY;
  for (const Point& q : whole) bottom = std::min(bottom, double(q.z)), top = std::max(top, double(q.z));
  Cloud footless;
  for (const Point& q : whole)
    if (q.z >= bottom + 0.02) footless.push_back(q);
  const FeatureParams params;
  const std::size_t height = params.histograms().back().second;  // the upright size follows the histograms
  EXPECT_NEAR(objectFeatures(whole, params)[height], 10 * (top - bottom), 0.01);
  EXPECT_NEAR(objectFeatures(footless, params)[height], 10 * (top - bottom - 0.02), 0.01);
  EXPECT_NEAR(objectFeatures(footless, params, bottom)[height], 10 * (top - bottom), 0.01);
}

double l1(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d += std::abs(a[i] - b[i]);
  return d;
}

TEST(ObjectFeatures, PreprocessingBringsADisturbedViewBackTowardsTheCleanOne) {
  Random random(21, 0);
  const sim::TriangleMesh bowl = sim::makeKitchenware("bowl", random);
  ViewParams view;
  const Cloud clean = partialView(bowl, view, random);
  // Sparse outliers around the object: outlier removal takes them out before the histograms.
  Cloud sparse = clean;
  for (int k = 0; k < int(clean.size() / 20); ++k) {
    Point p = clean[random.next() % clean.size()];
    p.getVector3fMap() += Eigen::Vector3f(float(random.gaussian()), float(random.gaussian()), float(random.gaussian())) * 0.03f;
    sparse.push_back(p);
  }
  FeatureParams plain, filtered;
  filtered.outlier_stddev = 1.0;
  EXPECT_LT(l1(objectFeatures(sparse, filtered), objectFeatures(clean, filtered)),
            0.7 * l1(objectFeatures(sparse, plain), objectFeatures(clean, plain)));
  // Range noise of 3 mm: RMLS smooths it out of the normals and curvatures.
  view.noise = 0.003;
  Random same_view(21, 1);
  Random same_view_again(21, 1);
  const Cloud noisy = partialView(bowl, view, same_view);
  view.noise = 0;
  const Cloud exact = partialView(bowl, view, same_view_again);
  FeatureParams resampled;
  resampled.resample_step = 0.004;
  EXPECT_LT(l1(objectFeatures(noisy, resampled), objectFeatures(exact, resampled)),
            0.8 * l1(objectFeatures(noisy, plain), objectFeatures(exact, plain)));
  // The model file keeps the preprocessing.
  const FeatureParams back = featureParamsFromJson(toJson(resampled), "test");
  EXPECT_EQ(back.resample_step, 0.004);
  EXPECT_EQ(back.outlier_stddev, 0.0);
}

TEST(ObjectFeatures, TellALiddedCanFromAnOpenMugSeenFromAbove) {
  Random random(3, 0);
  ViewParams above;
  above.min_elevation_deg = 40;
  above.max_elevation_deg = 60;
  const FeatureParams p;
  // The last three entries: the share of points over the footprint's middle, the share of those
  // at the top, and their mean depth below it (relative to the height).
  const auto top = [&](const sim::TriangleMesh& mesh) {
    const std::vector<double> f = objectFeatures(partialView(mesh, above, random), p);
    return std::vector<double>(f.end() - 3, f.end());
  };
  const std::vector<double> can = top(sim::makeCylinder(0.035, 0.10));
  const std::vector<double> mug = top(sim::makeKitchenware("mug", random));
  EXPECT_GT(can[1], 0.9);
  EXPECT_LT(can[2], 0.1);
  EXPECT_LT(mug[1], 0.5);
  EXPECT_GT(mug[2], 0.2);
}

TEST(ObjectMesh, AdvancingFrontRebuildsASampledSphere) {
  Cloud points;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {  // a Fibonacci sphere of radius 5 cm
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = i * M_PI * (3 - std::sqrt(5.0));
    Point p;
    p.getVector3fMap() = 0.05f * Eigen::Vector3f(float(r * std::cos(a)), float(r * std::sin(a)), float(z));
    points.push_back(p);
  }
  const sim::TriangleMesh mesh = reconstructSurface(points);
  EXPECT_EQ(mesh.vertices.size(), points.size());
  EXPECT_GT(mesh.faces.size(), std::size_t(1.9 * n));
  EXPECT_NEAR(sim::makeMeshSurface(mesh, "rebuilt sphere")->area(), 4 * M_PI * 0.05 * 0.05, 0.05 * 4 * M_PI * 0.05 * 0.05);
  EXPECT_TRUE(reconstructSurface(Cloud()).faces.empty());
}

// Two classes told apart by one feature alone, beside a histogram of a few common bins and many
// rare ones that carry nothing (as the point-pair histogram's 500 bins are mostly rare).
LabelledSet oneFeatureBesideARaggedHistogram(std::size_t samples, Random& random) {
  LabelledSet set;
  set.classes = {"low", "high"};
  set.histograms = {{1, 205}};
  for (std::size_t i = 0; i < samples; ++i) {
    const int label = int(i % 2);
    std::vector<double> f(205, 0.0);
    f[0] = (label ? 0.9 : 0.0) + 0.1 * random.uniform();
    for (std::size_t b = 1; b < 5; ++b) f[b] = 0.2 + 0.02 * random.uniform();
    for (std::size_t b = 5; b < 205; ++b) f[b] = random.uniform() < 0.1 ? 0.002 : 0.0;
    set.features.push_back(f);
    set.labels.push_back(label);
  }
  return set;
}

TEST(Classifiers, AHistogramsRareBinsDoNotDrownTheFeatureThatTellsTheClasses) {
  Random random(5, 0);
  LabelledSet train = oneFeatureBesideARaggedHistogram(200, random);
  const LabelledSet test = oneFeatureBesideARaggedHistogram(100, random);
  const auto accuracy = [&](const LabelledSet& set) {
    const std::unique_ptr<Classifier> knn = makeKnnClassifier(5);
    knn->train(set);
    return confusionOf(*knn, test).accuracy();
  };
  EXPECT_GT(accuracy(train), 0.95);
  train.histograms.clear();  // every bin stretched to [0, 1] on its own
  EXPECT_LT(accuracy(train), 0.8);
}

// Groups of near copies, as the samples of one mesh are; the class is x0 > 0.5 except in one
// group of four, whose copies carry the other class.
LabelledSet groupsOfCopies(int groups, int copies, Random& random) {
  LabelledSet set;
  set.classes = {"left", "right"};
  for (int g = 0; g < groups; ++g) {
    const double x0 = random.uniform(), x1 = random.uniform();
    const int label = (x0 > 0.5) != (g % 4 == 3);
    for (int k = 0; k < copies; ++k) {
      set.features.push_back({x0 + 0.002 * random.gaussian(), x1 + 0.002 * random.gaussian()});
      set.labels.push_back(label);
      set.groups.push_back(g);
    }
  }
  return set;
}

// Cross-validation that split a group's copies across folds would reward the narrowest kernel,
// which remembers every group and guesses new ones by their nearest neighbours; over groups, the
// smooth boundary at x0 = 0.5 wins and holds on groups never seen.
TEST(Classifiers, TheSvmsParametersAreChosenOnGroupsItDidNotSee) {
  Random random(6, 0);
  const LabelledSet train = groupsOfCopies(80, 6, random), test = groupsOfCopies(200, 1, random);
  SvmParams params;
  params.c_grid = {1, 16, 256};
  params.gamma_grid = {0.5, 2, 8, 128, 2048};
  const std::unique_ptr<Classifier> svm = makeSvmClassifier(params);
  svm->train(train);
  EXPECT_LE(svm->trainingReport()["gamma"].get<double>(), 8.0);
  EXPECT_GT(confusionOf(*svm, test).accuracy(), 0.68);  // three of four groups follow x0
}

// `per_class` procedural meshes of each class as DIR/<class>/<k>.ply, as train reads them.
void writeMeshes(const test::ScratchDir& dir, const std::vector<std::string>& classes, int per_class, std::uint64_t seed) {
  for (std::size_t c = 0; c < classes.size(); ++c)
    for (int k = 0; k < per_class; ++k) {
      Random random(seed, std::uint64_t(k) + 100 * c);
      ensureDirectory(dir.file(classes[c]));
      sim::writePlyMesh(dir.file(classes[c] + "/" + std::to_string(k) + ".ply"), sim::makeKitchenware(classes[c], random));
    }
}

// Quick training sets: one noise level, `views` views per mesh and its whole surface, 3000 pairs.
SampleParams fewSamples(int views) {
  SampleParams sampling;
  sampling.noise = {0.001};
  sampling.views = views;
  return sampling;
}

FeatureParams fewPairs() {
  FeatureParams features;
  features.pairs = 3000;
  return features;
}

TEST(Training, ASmallSvmTellsPlatesFromBottlesAndSurvivesItsModelFile) {
  test::ScratchDir dir;
  writeMeshes(dir, {"bottle", "plate"}, 4, 9);
  const SampleParams sampling = fewSamples(2);
  const FeatureParams features = fewPairs();
  const LabelledSet set = trainingSet(findTrainingMeshes({dir.path()}), sampling, features, 2);
  ASSERT_EQ(set.features.size(), 8u * 3u);
  SvmParams svm;
  svm.c_grid = {16};
  svm.gamma_grid = {0.01, 0.05};
  ObjectModel model;
  model.features = features;
  model.classifier = makeSvmClassifier(svm);
  model.classifier->train(set);
  model.round_classes = roundClasses(findTrainingMeshes({dir.path()}), sampling.normalisation);
  model.class_heights = classHeights(findTrainingMeshes({dir.path()}), sampling.normalisation);
  writeObjectModel(dir.file("model.json"), model);
  const ObjectModel loaded = readObjectModel(dir.file("model.json"));
  EXPECT_EQ(loaded.round_classes, model.round_classes);
  EXPECT_EQ(loaded.class_heights, model.class_heights);
  // Unseen shapes, seen from one side.
  for (const char* cls : {"plate", "bottle"}) {
    Random random(1234, cls[0]);
    const Cloud view = partialView(sim::makeKitchenware(cls, random), ViewParams{}, random);
    const Ranking r = classifyPoints(loaded, view);
    EXPECT_EQ(r.best(), cls);
    EXPECT_GT(r.probability(), 0.5);
    EXPECT_EQ(r.classes.size(), 2u);
  }
  test::writeText(dir.file("other.json"), "{\"format\": \"something-else\"}");
  EXPECT_THROW(readObjectModel(dir.file("other.json")), InputError);
  std::string text = test::readText(dir.file("model.json"));
  text.replace(text.find("\"round_classes\":["), 17, "\"round_classes\":7,\"unused\":[");
  test::writeText(dir.file("bad.json"), text);
  EXPECT_THROW(readObjectModel(dir.file("bad.json")), InputError);
  nlohmann::json negative = nlohmann::json::parse(test::readText(dir.file("model.json")));
  negative["class_heights"]["plate"] = {0.02, -0.01};
  test::writeText(dir.file("negative.json"), negative.dump());
  EXPECT_THROW(readObjectModel(dir.file("negative.json")), InputError);
}

// The heights recorded are the meshes' own, standing; an object whose top was out of view is
// taken as tall as the median of the class's meshes taller than its part seen.
TEST(Training, AnObjectSeenCutOffIsAsTallAsTheMedianOfItsClassTallerThanSeen) {
  test::ScratchDir dir;
  writeMeshes(dir, {"bottle"}, 3, 5);
  const std::vector<MeshFile> meshes = findTrainingMeshes({dir.path()});
  const auto heights = classHeights(meshes, sim::MeshNormalisation{});
  ASSERT_EQ(heights.size(), 1u);
  std::vector<double> expected;
  for (const MeshFile& m : meshes) expected.push_back(sim::bounds(sim::readMesh(m.path)).sizes().z());
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(heights.at("bottle").size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(heights.at("bottle")[k], expected[k], 1e-9);

  ObjectModel model;
  model.class_heights = {{"bottle", {0.10, 0.20, 0.30, 0.40}}};
  EXPECT_DOUBLE_EQ(*likelyHeight(model, "bottle", 0.05), 0.25);
  EXPECT_DOUBLE_EQ(*likelyHeight(model, "bottle", 0.15), 0.30);
  EXPECT_DOUBLE_EQ(*likelyHeight(model, "bottle", 0.35), 0.40);
  EXPECT_FALSE(likelyHeight(model, "bottle", 0.40));  // as tall as the tallest: the part seen is all
  EXPECT_FALSE(likelyHeight(model, "plate", 0.01));   // no heights for the class
}

// A view whose upper edge cuts a tall can off keeps its lower part.
TEST(MeshSampling, AViewCutOffAtTheTopKeepsTheLowerPart) {
  Random random(4, 0);
  const sim::TriangleMesh can = sim::makeCylinder(0.03, 0.20);
  ViewParams cut;
  cut.kept_share = 0.5;
  const Cloud whole = partialView(can, ViewParams{}, random), lower = partialView(can, cut, random);
  const auto highest = [](const Cloud& c) {
    return std::max_element(c.begin(), c.end(), [](const Point& a, const Point& b) { return a.z < b.z; })->z;
  };
  EXPECT_GT(highest(whole), 0.195);
  EXPECT_LT(highest(lower), 0.15);
  EXPECT_GT(highest(lower), 0.05);
}

// The lower half of a bottle looks like a can. A model with a classifier trained on views cut
// off at the top gives it to the objects whose top no sensor saw, and that one tells the bottles.
TEST(Training, ACutOffBottleIsTakenForABottleWhereItsTopWasOutOfView) {
  test::ScratchDir dir;
  writeMeshes(dir, {"bottle", "can"}, 5, 11);
  const SampleParams sampling = fewSamples(3);
  const FeatureParams features = fewPairs();
  const std::vector<MeshFile> meshes = findTrainingMeshes({dir.path()});
  SvmParams svm;
  svm.c_grid = {16};
  svm.gamma_grid = {0.03};
  ObjectModel model;
  model.features = features;
  model.classifier = makeSvmClassifier(svm);
  model.classifier->train(trainingSet(meshes, sampling, features, 2));
  const LabelledSet cut = trainingSet(meshes, cutOffViews(sampling, 4, 0.4), features, 2);
  ASSERT_EQ(cut.features.size(), 10u * 4u);  // no whole surfaces
  model.top_out_of_view_classifier = makeSvmClassifier(svm);
  model.top_out_of_view_classifier->train(cut);
  writeObjectModel(dir.file("model.json"), model);
  const ObjectModel loaded = readObjectModel(dir.file("model.json"));
  ASSERT_TRUE(loaded.top_out_of_view_classifier);
  ObjectSighting top_out_of_view;
  top_out_of_view.top_out_of_view = true;
  int bottles_whole = 0, bottles_cut = 0;
  ViewParams half;
  half.kept_share = 0.5;
  for (int k = 0; k < 8; ++k) {  // unseen bottles
    Random random(77, std::uint64_t(k));
    const Cloud lower = partialView(sim::makeKitchenware("bottle", random), half, random);
    bottles_whole += classifyPoints(loaded, lower).best() == "bottle";
    bottles_cut += classifyPoints(loaded, lower, top_out_of_view).best() == "bottle";
  }
  EXPECT_GE(bottles_cut, 6);
  EXPECT_GT(bottles_cut, bottles_whole + 2);
  nlohmann::json other = nlohmann::json::parse(test::readText(dir.file("model.json")));
  other["top_out_of_view_classifier"]["classes"] = {"bottle", "plate"};
  test::writeText(dir.file("other_classes.json"), other.dump());
  EXPECT_THROW(readObjectModel(dir.file("other_classes.json")), InputError);
}

// Round as the object stage takes it (core/round_outline.h): the sides lie round one upright
// axis. Cans are; bowls mostly (20 drawn: 20 cans and 18 bowls round); no box is. The real soup
// can and bowl are; the cracker box and the mustard bottle (flattened) are not.
TEST(Training, CansAndBowlsAreRoundBoxesAreNot) {
  int cans = 0, bowls = 0, boxes = 0;
  for (int k = 0; k < 20; ++k) {
    Random random(5, std::uint64_t(k));
    cans += isRoundMesh(sim::makeKitchenware("can", random));
    bowls += isRoundMesh(sim::makeKitchenware("bowl", random));
    boxes += isRoundMesh(sim::makeKitchenware("box", random));
  }
  EXPECT_EQ(cans, 20);
  EXPECT_GE(bowls, 16);
  EXPECT_EQ(boxes, 0);
  const auto real = [](const std::string& file) { return isRoundMesh(sim::readMeshStanding(test::sharedData("meshes/" + file))); };
  EXPECT_TRUE(real("can/005_tomato_soup_can.obj"));
  EXPECT_TRUE(real("bowl/evo_bowl.obj"));
  EXPECT_FALSE(real("box/003_cracker_box.obj"));
  EXPECT_FALSE(real("bottle/006_mustard_bottle.obj"));
}

}  // namespace
}  // namespace kitchenmap
