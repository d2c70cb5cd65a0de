#pragma once
// Classifiers over feature vectors, behind one interface so that they can be compared on the same
// split (Rusu et al. compare an SVM with other learners): a libsvm SVM (RBF kernel, C and gamma
// chosen by a grid search with k-fold cross-validation over groups, probability outputs), k nearest
// neighbours, and Gaussian naive Bayes. Features are scaled to [0, 1] from the training set first
// (the scaling is part of the model): each one on its own, but the bins of a histogram together.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace kitchenmap {

struct LabelledSet {
  std::vector<std::vector<double>> features;
  std::vector<int> labels;            // indices into classes
  std::vector<int> groups;            // samples of one group (one mesh) are never split across folds
  std::vector<std::string> classes;
  // Ranges [begin, end) of the feature dimensions that are the bins of one histogram. They are
  // scaled by one factor, which keeps their proportions: scaled each on its own, a bin that is
  // rarely filled would weigh as much as a common one, and a few hundred such bins drown the
  // handful of features (an object's height, say) that tell most classes apart.
  std::vector<std::pair<std::size_t, std::size_t>> histograms;
};

struct SvmParams {
  std::vector<double> c_grid = {1, 4, 16, 64, 256};
  std::vector<double> gamma_grid = {0.0005, 0.002, 0.008, 0.032, 0.128};  // RBF width on features scaled to [0, 1]
  int folds = 5;  // cross-validation over groups (meshes) that picks C and gamma from the grids
  std::uint64_t seed = 1;
};

class Classifier {
 public:
  virtual ~Classifier() = default;
  virtual std::string name() const = 0;
  virtual void train(const LabelledSet& set) = 0;
  // The class names, in the order of the probabilities.
  virtual const std::vector<std::string>& classes() const = 0;
  // One probability per class of the training set, summing to 1.
  virtual std::vector<double> probabilities(const std::vector<double>& features) const = 0;
  // Everything needed to classify again (see readClassifier).
  virtual nlohmann::json toJson() const = 0;
  // Figures of the training (e.g. the cross-validated accuracy of the chosen parameters).
  virtual nlohmann::json trainingReport() const = 0;
};

std::unique_ptr<Classifier> makeSvmClassifier(const SvmParams& params = {});
std::unique_ptr<Classifier> makeKnnClassifier(int k = 5);
std::unique_ptr<Classifier> makeNaiveBayesClassifier();

// A classifier as toJson() wrote it. InputError naming `source` when malformed.
std::unique_ptr<Classifier> readClassifier(const nlohmann::json& j, const std::string& source);

// The index of the largest probability.
int argmax(const std::vector<double>& probabilities);

struct Confusion {
  std::vector<std::string> classes;
  std::vector<std::vector<int>> counts;  // [true class][predicted class]
  double accuracy() const;
  nlohmann::json toJson() const;
};

// k-fold cross-validation over groups (group g in fold g % folds), each fold trained afresh by
// `make()`, predictions pooled.
Confusion crossValidate(const LabelledSet& set, int folds, const std::function<std::unique_ptr<Classifier>()>& make);

// The predictions of a trained classifier on a labelled set.
Confusion confusionOf(const Classifier& classifier, const LabelledSet& set);

}  // namespace kitchenmap
