// Object classification (formats.md section 3): make-meshes (procedural training meshes), train
// (a classifier from DIR/<class>/ meshes) and classify (one object's points); same-object (is an
// observation a known object, by registration and the Mahalanobis distance of the residuals).
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "classification/known_object.h"
#include "classification/model_file.h"
#include "classification/training.h"
#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/errors.h"
#include "core/progress.h"
#include "simulation/kitchenware.h"

namespace kitchenmap::app {
namespace {
namespace fs = std::filesystem;

struct MakeMeshesOptions {
  std::string out;
  int per_class = 20;
  bool json = false;
  CommonOptions common;
};

// How mesh files are turned into upright metres: --up and --scale.
struct MeshUnits {
  std::string up = "auto";
  double scale = 0;

  void addOptions(CLI::App& sub, const std::string& whose) {
    sub.add_option("--up", up, "Up axis of " + whose + ": auto, y or z")->capture_default_str();
    sub.add_option("--scale", scale, "Metres per mesh unit (0: guessed from the size)")->capture_default_str();
  }

  sim::MeshNormalisation normalisation() const {
    sim::MeshNormalisation n;
    if (up == "y") n.up = sim::MeshNormalisation::Up::Y;
    else if (up == "z") n.up = sim::MeshNormalisation::Up::Z;
    else if (up != "auto") throw InputError("--up", "expected auto, y or z");
    n.scale = scale;
    return n;
  }
};

struct TrainOptions {
  std::vector<std::string> dirs;
  std::string out, classifier = "svm";
  MeshUnits units;
  int folds = 5;
  bool json = false;
  SampleParams sampling;
  int cut_views = 3;             // views cut off at the top per mesh and noise level; 0: no classifier for them
  double min_kept_share = 0.4;   // of the height, from the foot, that a cut-off view keeps at least
  FeatureParams features;
  CommonOptions common;
};

struct SameObjectOptions {
  std::string mesh, cloud;
  MeshUnits units;
  bool json = false;
  KnownObjectParams known;
  CommonOptions common;
};


struct ClassifyOptions {
  std::string model, cloud;
  bool json = false, top_out_of_view = false;
  CommonOptions common;
};

std::unique_ptr<Classifier> makeClassifier(const std::string& kind, const SvmParams& svm) {
  if (kind == "svm") return makeSvmClassifier(svm);
  if (kind == "knn") return makeKnnClassifier();
  if (kind == "naive_bayes") return makeNaiveBayesClassifier();
  throw InputError("--classifier", "unknown classifier '" + kind + "' (svm, knn, naive_bayes)");
}

void printConfusion(const Confusion& c) {
  std::fprintf(stderr, "confusion matrix (rows: true class, columns: predicted), accuracy %.3f\n%12s", c.accuracy(), "");
  for (const std::string& name : c.classes) std::fprintf(stderr, " %8.8s", name.c_str());
  std::fprintf(stderr, "\n");
  for (std::size_t t = 0; t < c.classes.size(); ++t) {
    std::fprintf(stderr, "%12.12s", c.classes[t].c_str());
    for (int n : c.counts[t]) std::fprintf(stderr, " %8d", n);
    std::fprintf(stderr, "\n");
  }
}

// The classifier with the parameters `trained` chose, for the cross-validation folds.
std::function<std::unique_ptr<Classifier>()> sameKind(const std::string& kind, const Classifier& trained, std::uint64_t seed) {
  SvmParams chosen;
  chosen.seed = seed;
  if (kind == "svm") {
    chosen.c_grid = {trained.trainingReport().at("c").get<double>()};
    chosen.gamma_grid = {trained.trainingReport().at("gamma").get<double>()};
  }
  return [kind, chosen] { return makeClassifier(kind, chosen); };
}

struct TrainedClassifier {
  std::unique_ptr<Classifier> classifier;
  Confusion confusion;  // of cross-validation over meshes, with the parameters it chose
};

TrainedClassifier trainedOn(const LabelledSet& set, const TrainOptions& o, const std::string& what) {
  SvmParams svm;
  svm.seed = o.common.seed;
  svm.folds = o.folds;
  TrainedClassifier out{makeClassifier(o.classifier, svm), {}};
  {
    Progress progress("train " + o.classifier + what, 1);
    out.classifier->train(set);
  }
  Progress progress("cross-validation over meshes" + what, 1);
  out.confusion = crossValidate(set, o.folds, sameKind(o.classifier, *out.classifier, o.common.seed));
  return out;
}

int train(TrainOptions& o) {
  o.sampling.seed = o.features.seed = o.common.seed;
  o.sampling.normalisation = o.units.normalisation();
  const std::vector<MeshFile> meshes = findTrainingMeshes(o.dirs);
  const LabelledSet set = trainingSet(meshes, o.sampling, o.features, o.common.threads);
  TrainedClassifier whole = trainedOn(set, o, "");
  ObjectModel model;
  model.features = o.features;
  model.classifier = std::move(whole.classifier);
  model.round_classes = roundClasses(meshes, o.sampling.normalisation);
  model.class_heights = classHeights(meshes, o.sampling.normalisation);
  model.training = {{"meshes", meshes.size()}, {"samples", set.features.size()}, {"classes", set.classes},
                    {"directories", o.dirs}, {"classifier", model.classifier->trainingReport()},
                    {"cross_validation_over_meshes", whole.confusion.toJson()}};
  nlohmann::json figures = {{"meshes", meshes.size()}, {"samples", set.features.size()}, {"classes", set.classes},
                            {"round_classes", model.round_classes}, {"accuracy", whole.confusion.accuracy()},
                            {"classifier", model.classifier->trainingReport()}};
  if (o.cut_views > 0) {
    const LabelledSet cut_set = trainingSet(meshes, cutOffViews(o.sampling, o.cut_views, o.min_kept_share), o.features, o.common.threads);
    TrainedClassifier cut = trainedOn(cut_set, o, ", views cut off at the top");
    model.top_out_of_view_classifier = std::move(cut.classifier);
    model.training["top_out_of_view"] = {{"samples", cut_set.features.size()}, {"min_kept_share", o.min_kept_share},
                                         {"classifier", model.top_out_of_view_classifier->trainingReport()},
                                         {"cross_validation_over_meshes", cut.confusion.toJson()}};
    figures["top_out_of_view"] = {{"samples", cut_set.features.size()}, {"accuracy", cut.confusion.accuracy()},
                                  {"classifier", model.top_out_of_view_classifier->trainingReport()}};
  }
  writeObjectModel(o.out, model);
  if (!o.common.quiet) printConfusion(whole.confusion);
  printFigures(figures, o.json);
  return kSuccess;
}

}  // namespace

void addMakeMeshesCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<MakeMeshesOptions>();
  CLI::App* sub = app.add_subcommand("make-meshes", "Procedural training meshes of the default classes, as DIR/<class>/*.ply");
  sub->add_option("-o,--out", o->out, "Directory to write")->required();
  sub->add_option("--per-class", o->per_class, "Meshes per class")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    std::size_t written = 0;
    Progress progress("make-meshes", sim::defaultClasses().size() * std::size_t(o->per_class));
    for (std::size_t c = 0; c < sim::defaultClasses().size(); ++c) {
      const std::string& cls = sim::defaultClasses()[c];
      const fs::path dir = fs::path(o->out) / cls;
      ensureDirectory(dir.string());
      for (int k = 0; k < o->per_class; ++k) {
        Random random(o->common.seed, c * 100000 + std::size_t(k));
        char name[32];
        std::snprintf(name, sizeof name, "%s_%03d.ply", cls.c_str(), k);
        sim::writePlyMesh((dir / name).string(), sim::makeKitchenware(cls, random));
        ++written;
        progress.advance();
      }
    }
    printFigures({{"classes", sim::defaultClasses()}, {"meshes", written}}, o->json);
    return static_cast<int>(kSuccess);
  });
}

void addTrainCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* sub = app.add_subcommand("train", "Trains the object classifier from MESH_DIR/<class>/*.{obj,ply,off,stl}");
  sub->add_option("MESH_DIR", o->dirs, "Directories of class folders (classes merged by folder name)")->required();
  sub->add_option("-o,--out", o->out, "Model file to write")->required();
  sub->add_option("--classifier", o->classifier, "svm, knn or naive_bayes")->capture_default_str();
  sub->add_option("--views", o->sampling.views, "Partial views per mesh and noise level")->capture_default_str();
  sub->add_option("--cut-views", o->cut_views,
                  "Views per mesh and noise level cut off at the top, for a second classifier of the objects whose top no sensor saw (0: none)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--min-kept-share", o->min_kept_share, "Least share of the height, from the foot, that a cut-off view keeps")
      ->capture_default_str()->check(CLI::Range(0.1, 1.0));
  sub->add_option("--step", o->sampling.step, "Metres between sampled points")->capture_default_str();
  sub->add_option("--noise", o->sampling.noise, "Gaussian noise sigmas in metres, one sample set each")->capture_default_str();
  o->units.addOptions(*sub, "the meshes");
  sub->add_option("--folds", o->folds, "Cross-validation folds (over meshes for the confusion matrix)")->capture_default_str();
  sub->add_option("--pairs", o->features.pairs, "Point pairs per object histogram")->capture_default_str();
  sub->add_option("--outlier-stddev", o->features.outlier_stddev, "Statistical outlier removal of every sample and object first (d; 0: off)")->capture_default_str();
  sub->add_option("--resample-step", o->features.resample_step, "RMLS resampling of every sample and object at this step, metres (0: off)")->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] { return train(*o); });
}

void addClassifyCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<ClassifyOptions>();
  CLI::App* sub = app.add_subcommand("classify", "Classifies one object's points (z up, metres) with a trained model");
  sub->add_option("MODEL", o->model, "Model file from train")->required();
  sub->add_option("CLOUD", o->cloud, "The object's points")->required();
  sub->add_flag("--json", o->json, "Print {class, probability, ranking} on stdout");
  sub->add_flag("--top-out-of-view", o->top_out_of_view,
                "The object's top was not seen: classify it with the model's classifier for views cut off at the top, where it has one");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    const ObjectModel model = readObjectModel(o->model);
    const CloudData data = readCloud(o->cloud);
    if (data.size() < 10) throw InputError(o->cloud, "fewer than 10 points: nothing to classify");
    ObjectSighting sighting;
    sighting.top_out_of_view = o->top_out_of_view;
    const Ranking r = classifyPoints(model, data.cloud, sighting);
    nlohmann::json ranking = nlohmann::json::array();
    for (const auto& [cls, p] : r.classes) ranking.push_back({cls, p});
    if (o->json) {
      std::printf("%s\n", nlohmann::json({{"class", r.best()}, {"probability", r.probability()}, {"ranking", ranking}}).dump().c_str());
    } else {
      std::printf("%s\n", r.best().c_str());
      std::printf("probability: %.4f\n", r.probability());
      if (r.classes.size() > 1) std::printf("runner-up: %s %.4f\n", r.classes[1].first.c_str(), r.classes[1].second);
    }
    return static_cast<int>(kSuccess);
  });
}

void addSameObjectCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<SameObjectOptions>();
  CLI::App* sub = app.add_subcommand("same-object", "Tells whether an object's points (z up, metres) are the object of a mesh");
  sub->add_option("MESH", o->mesh, "The known object's mesh (.obj, .ply, .off, .stl)")->required();
  sub->add_option("CLOUD", o->cloud, "The observed object's points")->required();
  o->units.addOptions(*sub, "the mesh");
  sub->add_option("--views", o->known.training_views, "Views of the mesh that set the residual statistics")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--noise", o->known.view.noise, "Range noise of those views, metres")->capture_default_str();
  sub->add_option("--sigmas", o->known.threshold_sigmas, "Accept scores up to the views' mean + this many sd")->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    o->known.seed = o->common.seed;
    const sim::TriangleMesh mesh = sim::readMeshStanding(o->mesh, o->units.normalisation());
    const CloudData data = readCloud(o->cloud);
    if (data.size() < 10) throw InputError(o->cloud, "fewer than 10 points: nothing to compare");
    KnownObject known;
    try {
      Progress progress("learn the known object", 1);
      known = learnKnownObject(mesh, o->known);
    } catch (const InputError& e) {
      throw InputError(o->mesh, e.what());  // name the file whose mesh could not be learnt
    }
    const ObservationTest t = testObservation(known, data.cloud, o->known);
    printFigures({{"same_object", t.same_object}, {"score", t.score}, {"threshold", t.threshold},
                  {"matched_share", t.matched_share}, {"observation_to_mesh", matrixJson(t.observation_to_model)}},
                 o->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
