// Object classification: trained only on procedural meshes, tested on partial views of the real
// meshes in ../shared/data/meshes/; SVM beside k-NN and naive Bayes on the same split; feature
// timing beside PCL's PFH and FPFH on the same points.
//
// Usage: kUsage below, which --help prints.
//
// Training: `make-meshes` shapes (per-class meshes per class), sampled as `train` samples them.
// Test: for each real mesh, `views` partial views from random viewpoints above the horizon with
// 1 mm range noise, whole and cut off at the top (the latter also against an SVM trained on views
// cut off alike). Also: cross-validated accuracy (folds over meshes) when the real meshes are
// added to training; and the OSD scenes' objects classified by the shipped model (--osd-only: that
// part alone). --known-objects: each real mesh as a known object, tested against new views of
// itself and of the others (the Mahalanobis test of classification/known_object.h).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include <pcl/features/fpfh_omp.h>
#include <pcl/features/pfh.h>
#include <pcl/search/kdtree.h>

#include "bench/timing.h"
#include "bench/usage.h"
#include "classification/known_object.h"
#include "classification/model_file.h"
#include "classification/training.h"
#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/normals.h"
#include "segmentation/environment.h"
#include "segmentation/support_surfaces.h"
#include "simulation/kitchenware.h"

namespace {
constexpr const char* kUsage =
    "build/bench/bench_classification [--per-class 20] [--views 10] [--threads 2] [--outlier-stddev D]\n"
    "                                  [--resample-step S] [--osd-only [--model MODEL]]\n"
    "build/bench/bench_classification --known-objects [--views 10]\n";

using namespace kitchenmap;
namespace fs = std::filesystem;

void printConfusion(const char* label, const Confusion& c) {
  std::printf("  %s: accuracy %.3f\n  %10s", label, c.accuracy(), "");
  for (const auto& name : c.classes) std::printf(" %7.7s", name.c_str());
  std::printf("\n");
  for (std::size_t t = 0; t < c.classes.size(); ++t) {
    std::printf("  %10.10s", c.classes[t].c_str());
    for (int n : c.counts[t]) std::printf(" %7d", n);
    std::printf("\n");
  }
}

// Partial views of each real mesh, labelled with their folder's class; below a `min_kept_share`
// of 1 each view's upper edge cuts the object off, keeping a share of its height drawn from
// [min_kept_share, 1].
LabelledSet realViews(const std::vector<MeshFile>& meshes, const std::vector<std::string>& classes, int views,
                      const FeatureParams& features, std::vector<Cloud>* clouds, double min_kept_share = 1) {
  LabelledSet set;
  set.classes = classes;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const sim::TriangleMesh mesh = sim::readMeshStanding(meshes[m].path);
    Random random(77, m);
    ViewParams view;
    view.noise = 0.001;
    for (int v = 0; v < views; ++v) {
      view.kept_share = keptShareBetween(min_kept_share, 1, random);
      const Cloud cloud = partialView(mesh, view, random);
      set.features.push_back(objectFeatures(cloud, features));
      set.labels.push_back(int(std::find(classes.begin(), classes.end(), meshes[m].cls) - classes.begin()));
      set.groups.push_back(int(m));
      if (clouds) clouds->push_back(cloud);
    }
  }
  return set;
}

// Our histogram of one object against PCL's PFH (all points, 5 subdivisions) and FPFH (OMP).
void compareFeatureTimes(const std::vector<Cloud>& clouds, const FeatureParams& features, const Classifier& svm, int threads) {
  double ours = 0, pfh = 0, fpfh = 0;
  std::size_t points = 0;
  for (const Cloud& c : clouds) {
    points += c.size();
    ours += bench::secondsOf([&] { svm.probabilities(objectFeatures(c, features)); });
    Cloud::Ptr cloud(new Cloud(c));
    NormalParams normals;
    normals.radius = features.normal_radius;
    estimateNormals(*cloud, normals);
    pcl::PointCloud<pcl::PFHSignature125> pfh_out;
    pcl::PFHEstimation<Point, Point, pcl::PFHSignature125> pfh_est;
    pfh_est.setInputCloud(cloud);
    pfh_est.setInputNormals(cloud);
    pfh_est.setSearchMethod(pcl::search::KdTree<Point>::Ptr(new pcl::search::KdTree<Point>));
    pfh_est.setRadiusSearch(0.02);
    pfh += bench::secondsOf([&] { pfh_est.compute(pfh_out); });
    pcl::PointCloud<pcl::FPFHSignature33> fpfh_out;
    pcl::FPFHEstimationOMP<Point, Point, pcl::FPFHSignature33> fpfh_est(threads);
    fpfh_est.setInputCloud(cloud);
    fpfh_est.setInputNormals(cloud);
    fpfh_est.setSearchMethod(pcl::search::KdTree<Point>::Ptr(new pcl::search::KdTree<Point>));
    fpfh_est.setRadiusSearch(0.02);
    fpfh += bench::secondsOf([&] { fpfh_est.compute(fpfh_out); });
  }
  const double n = double(clouds.size());
  std::printf("  per object (%.0f points on average): our normals + histograms + SVM %.1f ms; PCL PFHEstimation (r = 2 cm, "
              "every point) %.1f ms, FPFHEstimationOMP %.1f ms (normals given): ratios %.2f and %.2f\n",
              double(points) / n, 1000 * ours / n, 1000 * pfh / n, 1000 * fpfh / n, ours / pfh, ours / fpfh);
}

// OSD scenes 0-24 hold only boxes and 33-44 only cylindrical objects: each object of those scenes
// turned upright (the table's normal as z) and classified by the default model as box vs
// can/bottle. The objects are the ground-truth segments (label >= 10), then the ones our own
// table-top segmentation finds (which merges touching objects).
void classifyOsdSegments(const std::string& model_path) {
  const ObjectModel model = readObjectModel(model_path);
  std::printf("OSD objects classified by %s (box vs can/bottle):\n", model_path.c_str());
  int right[2] = {0, 0}, total[2] = {0, 0};
  for (const int scene : {0, 5, 17, 20, 33, 40}) {
    CloudData data = readCloud(KITCHENMAP_SHARED_DATA "/real/osd/learn" + std::to_string(scene) + ".pcd");
    const Eigen::Vector3d up = dominantPlaneNormal(data.cloud, 1);
    const Eigen::Matrix3f to_upright = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix().cast<float>();
    std::map<std::uint32_t, std::vector<std::uint32_t>> segments;
    for (std::size_t i = 0; i < data.size(); ++i)
      if (data.label[i] >= 10) segments[data.label[i]].push_back(std::uint32_t(i));
    std::vector<std::vector<std::uint32_t>> sets[2];  // ground truth, ours
    for (auto& [label, points] : segments) sets[0].push_back(std::move(points));
    estimateNormals(data.cloud, NormalParams{});
    EnvironmentParams tabletop;
    tabletop.tabletop = true;
    for (const ObjectCandidate& o : modelEnvironment(data, tabletop).objects) sets[1].push_back(o.points);
    const bool boxes = scene <= 24;
    std::printf("  learn%d (%s):", scene, boxes ? "boxes" : "cylinders");
    for (int source = 0; source < 2; ++source) {
      std::printf(source == 0 ? " truth:" : "  ours:");
      for (const auto& points : sets[source]) {
        Cloud upright;
        for (std::uint32_t i : points) {
          Point p = data.cloud[i];
          p.getVector3fMap() = to_upright * p.getVector3fMap();
          upright.push_back(p);
        }
        const std::string cls = classifyPoints(model, upright).best();
        const bool ok = boxes ? cls == "box" : (cls == "can" || cls == "bottle");
        right[source] += ok, ++total[source];
        std::printf(" %s%s", cls.c_str(), ok ? "" : "(x)");
      }
    }
    std::printf("\n");
  }
  std::printf("  ground-truth segments: accuracy %.3f (%d of %d); our segmentation's objects: %.3f (%d of %d)\n",
              total[0] ? double(right[0]) / total[0] : 0.0, right[0], total[0], total[1] ? double(right[1]) / total[1] : 0.0,
              right[1], total[1]);
}

// Each real mesh learnt as a known object; `views` new partial views of every mesh (1 mm noise,
// turned and moved) tested against it. Rows: the known object; columns: whose views; cells: how
// many were accepted as the known object.
void testKnownObjects(const std::vector<MeshFile>& meshes, int views) {
  const KnownObjectParams params;
  std::vector<sim::TriangleMesh> shapes;
  for (const MeshFile& m : meshes) shapes.push_back(sim::readMeshStanding(m.path));
  std::vector<std::vector<Cloud>> observations(shapes.size());
  for (std::size_t m = 0; m < shapes.size(); ++m)
    for (int v = 0; v < views; ++v) {
      Random random(7, m * 1000 + std::size_t(v));
      ViewParams view = params.view;
      Cloud cloud = partialView(shapes[m], view, random);
      const Eigen::Affine3f t = Eigen::Translation3f(float(random.uniform()), float(random.uniform()), 0.9f) *
                                Eigen::AngleAxisf(float(6.3 * random.uniform()), Eigen::Vector3f::UnitZ());
      for (Point& p : cloud) p.getVector3fMap() = t * p.getVector3fMap();
      observations[m].push_back(cloud);
    }
  std::printf("known-object test: views accepted as the known object (rows: known object, columns: whose views, %d each)\n%10s", views, "");
  for (const MeshFile& m : meshes) std::printf(" %8.8s", m.cls.c_str());
  std::printf("   learn s  test ms\n");
  int same_accepted = 0, other_accepted = 0, same_total = 0, other_total = 0;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    KnownObject known;
    const double learn = bench::secondsOf([&] { known = learnKnownObject(shapes[k], params); });
    std::printf("%10.10s", meshes[k].cls.c_str());
    double test_seconds = 0;
    for (std::size_t m = 0; m < shapes.size(); ++m) {
      int accepted = 0;
      for (const Cloud& o : observations[m]) {
        ObservationTest t;
        test_seconds += bench::secondsOf([&] { t = testObservation(known, o, params); });
        accepted += t.same_object;
      }
      std::printf(" %8d", accepted);
      (m == k ? same_accepted : other_accepted) += accepted;
      (m == k ? same_total : other_total) += views;
    }
    std::printf("   %7.2f  %7.1f\n", learn, 1000 * test_seconds / double(shapes.size() * std::size_t(views)));
  }
  std::printf("  same object accepted %d of %d (%.3f); another object accepted %d of %d (%.3f)\n", same_accepted, same_total,
              double(same_accepted) / same_total, other_accepted, other_total, double(other_accepted) / other_total);
}

}  // namespace

int main(int argc, char** argv) {
  if (kitchenmap::bench::printedUsage(argc, argv, kUsage)) return 0;
  int per_class = 20, views = 10, threads = 2;
  bool osd_only = false, known_objects = false;
  std::string osd_model = KITCHENMAP_DATA_DIR "/object_model.json";
  FeatureParams features;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--osd-only")) osd_only = true;
    else if (!std::strcmp(argv[i], "--known-objects")) known_objects = true;
    else if (i + 1 < argc && !std::strcmp(argv[i], "--per-class")) per_class = std::atoi(argv[++i]);
    else if (i + 1 < argc && !std::strcmp(argv[i], "--views")) views = std::atoi(argv[++i]);
    else if (i + 1 < argc && !std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[++i]);
    else if (i + 1 < argc && !std::strcmp(argv[i], "--model")) osd_model = argv[++i];
    else if (i + 1 < argc && !std::strcmp(argv[i], "--outlier-stddev")) features.outlier_stddev = std::atof(argv[++i]);
    else if (i + 1 < argc && !std::strcmp(argv[i], "--resample-step")) features.resample_step = std::atof(argv[++i]);
  }
  if (osd_only) {
    classifyOsdSegments(osd_model);
    return 0;
  }
  if (known_objects) {
    testKnownObjects(findTrainingMeshes({KITCHENMAP_SHARED_DATA "/meshes"}), views);
    return 0;
  }
  const std::string root = (fs::temp_directory_path() / "kitchenmap_bench_classification").string();
  const std::vector<std::string>& classes = sim::defaultClasses();
  for (std::size_t c = 0; c < classes.size(); ++c) {
    ensureDirectory(root + "/" + classes[c]);
    for (int k = 0; k < per_class; ++k) {
      Random random(1, c * 100000 + std::size_t(k));
      sim::writePlyMesh(root + "/" + classes[c] + "/" + std::to_string(k) + ".ply", sim::makeKitchenware(classes[c], random));
    }
  }
  const SampleParams sampling;
  const LabelledSet procedural = trainingSet(findTrainingMeshes({root}), sampling, features, threads);
  const std::vector<MeshFile> real_meshes = findTrainingMeshes({KITCHENMAP_SHARED_DATA "/meshes"});
  std::vector<Cloud> clouds;
  const LabelledSet real = realViews(real_meshes, procedural.classes, views, features, &clouds);
  std::printf("trained on %zu samples of %d procedural meshes per class; tested on %zu partial views of %zu real meshes\n",
              procedural.features.size(), per_class, real.features.size(), real_meshes.size());
  std::unique_ptr<Classifier> svm;
  for (auto make : {+[] { return makeSvmClassifier(); }, +[] { return makeKnnClassifier(); }, +[] { return makeNaiveBayesClassifier(); }}) {
    std::unique_ptr<Classifier> c = make();
    const double seconds = bench::secondsOf([&] { c->train(procedural); });
    std::printf("%s (trained in %.1f s) %s\n", c->name().c_str(), seconds, c->trainingReport().dump().c_str());
    printConfusion("real meshes, partial views", confusionOf(*c, real));
    if (c->name() == "svm") svm = std::move(c);
  }
  // Objects whose top no sensor saw: the real meshes' views cut off at the top, classified by the
  // SVM above and by one trained on the procedural meshes' views cut off alike (as `train`'s
  // second classifier).
  const double min_kept_share = 0.4;
  const LabelledSet real_cut = realViews(real_meshes, procedural.classes, views, features, nullptr, min_kept_share);
  std::unique_ptr<Classifier> cut_svm = makeSvmClassifier();
  cut_svm->train(trainingSet(findTrainingMeshes({root}), cutOffViews(sampling, sampling.views, min_kept_share), features, threads));
  std::printf("views cut off at the top (40-100%% of the height kept):\n");
  printConfusion("svm of whole views", confusionOf(*svm, real_cut));
  printConfusion("svm of views cut off alike", confusionOf(*cut_svm, real_cut));
  // What it costs where an object seen whole is taken for cut off (nothing behind it in range).
  printConfusion("svm of views cut off, on the whole views", confusionOf(*cut_svm, real));
  // The real meshes' own samples added to training: cross-validated over meshes.
  LabelledSet both = trainingSet(findTrainingMeshes({root, KITCHENMAP_SHARED_DATA "/meshes"}), sampling, features, threads);
  SvmParams chosen;
  chosen.c_grid = {svm->trainingReport().at("c").get<double>()};
  chosen.gamma_grid = {svm->trainingReport().at("gamma").get<double>()};
  printConfusion("svm, procedural + real meshes, 5-fold cross-validation over meshes",
                 crossValidate(both, 5, [&] { return makeSvmClassifier(chosen); }));
  compareFeatureTimes(clouds, features, *svm, threads);
  classifyOsdSegments(osd_model);
  fs::remove_all(root);
  return 0;
}
