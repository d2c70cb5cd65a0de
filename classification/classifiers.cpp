#include "classification/classifiers.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <tuple>
#include <utility>

#include <libsvm/svm.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace kitchenmap {
namespace {

// Min-max scaling to [0, 1], learnt from a training set: per dimension, except that the bins of
// a histogram share one range, from 0 to their largest value.
struct Scaling {
  std::vector<double> lo, hi;
  void fit(const LabelledSet& set) {
    const std::vector<std::vector<double>>& x = set.features;
    lo.assign(x.front().size(), 1e300), hi.assign(x.front().size(), -1e300);
    for (const auto& v : x)
      for (std::size_t d = 0; d < v.size(); ++d) lo[d] = std::min(lo[d], v[d]), hi[d] = std::max(hi[d], v[d]);
    for (const auto& [begin, end] : set.histograms) {
      const double top = *std::max_element(hi.begin() + long(begin), hi.begin() + long(std::min(end, hi.size())));
      for (std::size_t d = begin; d < end && d < hi.size(); ++d) lo[d] = 0, hi[d] = top;
    }
  }
  std::vector<double> apply(const std::vector<double>& v) const {
    std::vector<double> out(v.size(), 0.0);
    for (std::size_t d = 0; d < v.size() && d < lo.size(); ++d)
      out[d] = hi[d] > lo[d] ? std::clamp((v[d] - lo[d]) / (hi[d] - lo[d]), -1.0, 2.0) : 0.0;
    return out;
  }
  nlohmann::json toJson() const { return {{"min", lo}, {"max", hi}}; }
  static Scaling fromJson(const nlohmann::json& j) { return {j.at("min").get<std::vector<double>>(), j.at("max").get<std::vector<double>>()}; }
};

std::vector<std::vector<double>> scaledAll(const Scaling& s, const std::vector<std::vector<double>>& x) {
  std::vector<std::vector<double>> out;
  for (const auto& v : x) out.push_back(s.apply(v));
  return out;
}

// The rows of fold `fold` of k-fold cross-validation over groups (group g in fold g % folds) and
// the rest.
struct FoldRows {
  std::vector<std::size_t> train, test;
};
FoldRows foldRows(const LabelledSet& set, int folds, int fold) {
  FoldRows out;
  for (std::size_t i = 0; i < set.labels.size(); ++i) {
    const int group = set.groups.empty() ? int(i) : set.groups[i];
    (group % folds == fold ? out.test : out.train).push_back(i);
  }
  return out;
}

// ---- libsvm ----

// libsvm's sparse rows, kept alive with the problem.
struct SvmRows {
  std::vector<std::vector<svm_node>> nodes;
  std::vector<svm_node*> rows;
  std::vector<double> targets;
  svm_problem problem{};
  SvmRows(const std::vector<std::vector<double>>& x, const std::vector<int>& y) {
    for (const auto& v : x) nodes.push_back(toNodes(v));
    for (auto& n : nodes) rows.push_back(n.data());
    for (int label : y) targets.push_back(label);
    problem.l = int(rows.size());
    problem.y = targets.data();
    problem.x = rows.data();
  }
  static std::vector<svm_node> toNodes(const std::vector<double>& v) {
    std::vector<svm_node> n;
    for (std::size_t d = 0; d < v.size(); ++d)
      if (v[d] != 0) n.push_back({int(d) + 1, v[d]});
    n.push_back({-1, 0});
    return n;
  }
};

svm_parameter rbfParameters(double c, double gamma, bool probability) {
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = RBF;
  p.gamma = gamma;
  p.cache_size = 200;
  p.eps = 1e-3;
  p.C = c;
  p.shrinking = 1;
  p.probability = probability ? 1 : 0;
  return p;
}

void quiet(const char*) {}

// The accuracy of an SVM with parameters `p` in cross-validation over the set's groups (meshes):
// the samples of one mesh resemble each other, so folds that split them reward fitting the
// training meshes closely over telling new ones apart. `x`: the set's features, scaled.
double groupedAccuracy(const std::vector<std::vector<double>>& x, const LabelledSet& set, const svm_parameter& p, int folds) {
  std::size_t right = 0;
  for (int fold = 0; fold < folds; ++fold) {
    const auto [train, test] = foldRows(set, folds, fold);
    if (train.empty() || test.empty()) continue;
    std::vector<std::vector<double>> train_x;
    std::vector<int> train_y;
    for (std::size_t i : train) train_x.push_back(x[i]), train_y.push_back(set.labels[i]);
    const SvmRows rows(train_x, train_y);
    svm_model* model = svm_train(&rows.problem, &p);
    for (std::size_t i : test) right += int(svm_predict(model, SvmRows::toNodes(x[i]).data())) == set.labels[i];
    svm_free_and_destroy_model(&model);
  }
  return double(right) / double(x.size());
}

// libsvm writes and reads models as files only: through a temporary file of this process's own.
std::string temporaryModelPath() {
  static std::atomic<int> counter{0};
  return (std::filesystem::temp_directory_path() /
          ("kitchenmap_svm_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".txt")).string();
}

std::string modelText(const svm_model* model) {
  const std::string path = temporaryModelPath();
  if (svm_save_model(path.c_str(), model) != 0) throw OutputError(path, "cannot write the SVM model");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(path);
  return text.str();
}

svm_model* modelFromText(const std::string& text, const std::string& source) {
  const std::string path = temporaryModelPath();
  {
    std::ofstream out(path);
    out << text;
  }
  svm_model* model = svm_load_model(path.c_str());
  std::filesystem::remove(path);
  if (!model) throw InputError(source, "malformed SVM model");
  return model;
}

class SvmClassifier : public Classifier {
 public:
  explicit SvmClassifier(SvmParams p) : params_(std::move(p)) { svm_set_print_string_function(&quiet); }
  ~SvmClassifier() override {
    if (model_) svm_free_and_destroy_model(&model_);
  }
  std::string name() const override { return "svm"; }
  const std::vector<std::string>& classes() const override { return classes_; }

  void train(const LabelledSet& set) override {
    classes_ = set.classes;
    scaling_.fit(set);
    const std::vector<std::vector<double>> x = scaledAll(scaling_, set.features);
    const SvmRows rows(x, set.labels);
    best_accuracy_ = -1;
    c_ = params_.c_grid.front(), gamma_ = params_.gamma_grid.front();
    const bool search = params_.c_grid.size() * params_.gamma_grid.size() > 1;
    std::vector<std::pair<double, double>> grid;  // (C, gamma)
    for (double c : search ? params_.c_grid : std::vector<double>{})
      for (double gamma : params_.gamma_grid) grid.push_back({c, gamma});
    // libsvm trains without probabilities on no shared state, so the grid's points run in parallel.
    std::vector<double> accuracy(grid.size());
#pragma omp parallel for schedule(dynamic)
    for (long k = 0; k < long(grid.size()); ++k)
      accuracy[k] = groupedAccuracy(x, set, rbfParameters(grid[k].first, grid[k].second, false), params_.folds);
    // The grids ascend: of parameters that cross-validate equally well, the smallest C and gamma win.
    for (std::size_t k = 0; k < grid.size(); ++k)
      if (accuracy[k] > best_accuracy_) best_accuracy_ = accuracy[k], std::tie(c_, gamma_) = grid[k];
    std::srand(unsigned(params_.seed));  // libsvm's probability estimates shuffle with rand()
    const svm_parameter p = rbfParameters(c_, gamma_, true);
    svm_model* trained = svm_train(&rows.problem, &p);
    text_ = modelText(trained);  // the trained model points into `rows`; keep the loaded copy
    svm_free_and_destroy_model(&trained);
    model_ = modelFromText(text_, "svm");
  }

  std::vector<double> probabilities(const std::vector<double>& features) const override {
    const std::vector<svm_node> nodes = SvmRows::toNodes(scaling_.apply(features));
    std::vector<double> by_model_order(classes_.size(), 0.0), out(classes_.size(), 0.0);
    svm_predict_probability(model_, nodes.data(), by_model_order.data());
    std::vector<int> labels(classes_.size());
    svm_get_labels(model_, labels.data());
    for (int k = 0; k < svm_get_nr_class(model_); ++k) out[labels[k]] = by_model_order[k];
    return out;
  }

  nlohmann::json toJson() const override {
    return {{"kind", "svm"}, {"classes", classes_}, {"scaling", scaling_.toJson()}, {"c", c_}, {"gamma", gamma_},
            {"libsvm_model", text_}};
  }
  nlohmann::json trainingReport() const override {
    return {{"c", c_}, {"gamma", gamma_}, {"folds", params_.folds},
            {"cross_validated_accuracy", best_accuracy_ < 0 ? nlohmann::json(nullptr) : nlohmann::json(best_accuracy_)}};
  }

  void load(const nlohmann::json& j, const std::string& source) {
    classes_ = j.at("classes").get<std::vector<std::string>>();
    scaling_ = Scaling::fromJson(j.at("scaling"));
    c_ = j.at("c").get<double>();
    gamma_ = j.at("gamma").get<double>();
    text_ = j.at("libsvm_model").get<std::string>();
    model_ = modelFromText(text_, source);
    if (svm_check_probability_model(model_) == 0 || svm_get_nr_class(model_) != int(classes_.size()))
      throw InputError(source, "the SVM model has no probabilities or another number of classes");
  }

 private:
  SvmParams params_;
  std::vector<std::string> classes_;
  Scaling scaling_;
  double c_ = 1, gamma_ = 0.01, best_accuracy_ = 0;
  std::string text_;
  svm_model* model_ = nullptr;
};

// ---- k nearest neighbours ----

class KnnClassifier : public Classifier {
 public:
  explicit KnnClassifier(int k) : k_(k) {}
  std::string name() const override { return "knn"; }
  const std::vector<std::string>& classes() const override { return classes_; }
  void train(const LabelledSet& set) override {
    classes_ = set.classes;
    scaling_.fit(set);
    x_ = scaledAll(scaling_, set.features);
    y_ = set.labels;
  }
  // The share of each class among the k nearest training samples (L1 distance on the scaled features).
  std::vector<double> probabilities(const std::vector<double>& features) const override {
    const std::vector<double> q = scaling_.apply(features);
    std::vector<std::pair<double, int>> d;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      double s = 0;
      for (std::size_t k = 0; k < q.size(); ++k) s += std::abs(q[k] - x_[i][k]);
      d.push_back({s, y_[i]});
    }
    const std::size_t k = std::min<std::size_t>(std::size_t(k_), d.size());
    std::partial_sort(d.begin(), d.begin() + long(k), d.end());
    std::vector<double> p(classes_.size(), 0.0);
    for (std::size_t i = 0; i < k; ++i) p[d[i].second] += 1.0 / double(k);
    return p;
  }
  nlohmann::json toJson() const override {
    return {{"kind", "knn"}, {"k", k_}, {"classes", classes_}, {"scaling", scaling_.toJson()}, {"samples", x_}, {"labels", y_}};
  }
  nlohmann::json trainingReport() const override { return {{"k", k_}}; }
  void load(const nlohmann::json& j) {
    classes_ = j.at("classes").get<std::vector<std::string>>();
    scaling_ = Scaling::fromJson(j.at("scaling"));
    x_ = j.at("samples").get<std::vector<std::vector<double>>>();
    y_ = j.at("labels").get<std::vector<int>>();
  }

 private:
  int k_;
  std::vector<std::string> classes_;
  Scaling scaling_;
  std::vector<std::vector<double>> x_;
  std::vector<int> y_;
};

// ---- Gaussian naive Bayes ----

class NaiveBayesClassifier : public Classifier {
 public:
  std::string name() const override { return "naive_bayes"; }
  const std::vector<std::string>& classes() const override { return classes_; }
  void train(const LabelledSet& set) override {
    classes_ = set.classes;
    scaling_.fit(set);
    const std::size_t n = classes_.size(), dims = set.features.front().size();
    mean_.assign(n, std::vector<double>(dims, 0.0));
    var_.assign(n, std::vector<double>(dims, 0.0));
    prior_.assign(n, 0.0);
    const auto x = scaledAll(scaling_, set.features);
    for (std::size_t i = 0; i < x.size(); ++i) {
      prior_[set.labels[i]] += 1;
      for (std::size_t d = 0; d < dims; ++d) mean_[set.labels[i]][d] += x[i][d];
    }
    for (std::size_t c = 0; c < n; ++c)
      for (double& m : mean_[c]) m /= std::max(1.0, prior_[c]);
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t d = 0; d < dims; ++d) var_[set.labels[i]][d] += std::pow(x[i][d] - mean_[set.labels[i]][d], 2);
    for (std::size_t c = 0; c < n; ++c) {
      for (double& v : var_[c]) v = v / std::max(1.0, prior_[c]) + 1e-3;  // variance smoothing
      prior_[c] /= double(x.size());
    }
  }
  std::vector<double> probabilities(const std::vector<double>& features) const override {
    const std::vector<double> q = scaling_.apply(features);
    std::vector<double> log_p(classes_.size(), 0.0);
    for (std::size_t c = 0; c < classes_.size(); ++c) {
      log_p[c] = std::log(std::max(prior_[c], 1e-12));
      for (std::size_t d = 0; d < q.size(); ++d)
        log_p[c] -= 0.5 * (std::log(2 * M_PI * var_[c][d]) + std::pow(q[d] - mean_[c][d], 2) / var_[c][d]);
    }
    const double top = *std::max_element(log_p.begin(), log_p.end());
    double sum = 0;
    for (double& l : log_p) sum += (l = std::exp(l - top));
    for (double& l : log_p) l /= sum;
    return log_p;
  }
  nlohmann::json toJson() const override {
    return {{"kind", "naive_bayes"}, {"classes", classes_}, {"scaling", scaling_.toJson()}, {"mean", mean_}, {"variance", var_},
            {"prior", prior_}};
  }
  nlohmann::json trainingReport() const override { return nlohmann::json::object(); }
  void load(const nlohmann::json& j) {
    classes_ = j.at("classes").get<std::vector<std::string>>();
    scaling_ = Scaling::fromJson(j.at("scaling"));
    mean_ = j.at("mean").get<std::vector<std::vector<double>>>();
    var_ = j.at("variance").get<std::vector<std::vector<double>>>();
    prior_ = j.at("prior").get<std::vector<double>>();
  }

 private:
  std::vector<std::string> classes_;
  Scaling scaling_;
  std::vector<std::vector<double>> mean_, var_;
  std::vector<double> prior_;
};

}  // namespace

std::unique_ptr<Classifier> makeSvmClassifier(const SvmParams& params) { return std::make_unique<SvmClassifier>(params); }
std::unique_ptr<Classifier> makeKnnClassifier(int k) { return std::make_unique<KnnClassifier>(k); }
std::unique_ptr<Classifier> makeNaiveBayesClassifier() { return std::make_unique<NaiveBayesClassifier>(); }

std::unique_ptr<Classifier> readClassifier(const nlohmann::json& j, const std::string& source) {
  try {
    const std::string kind = j.at("kind").get<std::string>();
    if (kind == "svm") {
      auto c = std::make_unique<SvmClassifier>(SvmParams{});
      c->load(j, source);
      return c;
    }
    if (kind == "knn") {
      auto c = std::make_unique<KnnClassifier>(j.at("k").get<int>());
      c->load(j);
      return c;
    }
    if (kind == "naive_bayes") {
      auto c = std::make_unique<NaiveBayesClassifier>();
      c->load(j);
      return c;
    }
    throw InputError(source, "unknown classifier kind '" + kind + "'");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, std::string("malformed classifier: ") + e.what());
  }
}

double Confusion::accuracy() const {
  double right = 0, total = 0;
  for (std::size_t t = 0; t < counts.size(); ++t)
    for (std::size_t p = 0; p < counts[t].size(); ++p) total += counts[t][p], right += t == p ? counts[t][p] : 0;
  return total > 0 ? right / total : 0;
}

nlohmann::json Confusion::toJson() const { return {{"classes", classes}, {"counts", counts}, {"accuracy", accuracy()}}; }

namespace {

Confusion emptyConfusion(const std::vector<std::string>& classes) {
  return {classes, std::vector<std::vector<int>>(classes.size(), std::vector<int>(classes.size(), 0))};
}

LabelledSet subset(const LabelledSet& set, const std::vector<std::size_t>& rows) {
  LabelledSet out;
  out.classes = set.classes;
  out.histograms = set.histograms;
  for (std::size_t i : rows) {
    out.features.push_back(set.features[i]);
    out.labels.push_back(set.labels[i]);
    out.groups.push_back(set.groups.empty() ? int(i) : set.groups[i]);
  }
  return out;
}

}  // namespace

Confusion crossValidate(const LabelledSet& set, int folds, const std::function<std::unique_ptr<Classifier>()>& make) {
  Confusion confusion = emptyConfusion(set.classes);
  for (int fold = 0; fold < folds; ++fold) {
    const auto [train, test] = foldRows(set, folds, fold);
    if (train.empty() || test.empty()) continue;
    const std::unique_ptr<Classifier> c = make();
    c->train(subset(set, train));
    for (std::size_t i : test) ++confusion.counts[set.labels[i]][argmax(c->probabilities(set.features[i]))];
  }
  return confusion;
}

Confusion confusionOf(const Classifier& classifier, const LabelledSet& set) {
  Confusion confusion = emptyConfusion(classifier.classes());
  std::vector<int> to_model(set.classes.size(), -1);
  for (std::size_t k = 0; k < set.classes.size(); ++k) {
    const auto it = std::find(classifier.classes().begin(), classifier.classes().end(), set.classes[k]);
    if (it != classifier.classes().end()) to_model[k] = int(it - classifier.classes().begin());
  }
  for (std::size_t i = 0; i < set.labels.size(); ++i)
    if (to_model[set.labels[i]] >= 0) ++confusion.counts[to_model[set.labels[i]]][argmax(classifier.probabilities(set.features[i]))];
  return confusion;
}

int argmax(const std::vector<double>& probabilities) {
  return int(std::max_element(probabilities.begin(), probabilities.end()) - probabilities.begin());
}

}  // namespace kitchenmap
