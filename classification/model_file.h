#pragma once
// The classifier model file: everything needed to classify - format version, class names, the
// feature parameters, the feature scaling and the learnt classifier - plus how it was trained.
// JSON, written atomically.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "classification/classifiers.h"
#include "classification/object_features.h"

namespace kitchenmap {

struct ObjectModel {
  FeatureParams features;
  std::unique_ptr<Classifier> classifier;
  // For objects whose top no sensor saw (ObjectSighting): trained on views cut off at the top,
  // as a camera pitched down cuts off a bottle on a counter, whose lower part alone looks like a
  // can. Null in models trained without such views: the classifier above takes every object.
  std::unique_ptr<Classifier> top_out_of_view_classifier;
  // Classes whose training meshes are mostly round (training.h): their objects' axes are found
  // from the side seen. Empty in models written before they were recorded.
  std::vector<std::string> round_classes;
  // Each class's training mesh heights, metres, ascending: how tall an object may be whose top no
  // sensor saw (likelyHeight). Empty in models written before they were recorded.
  std::map<std::string, std::vector<double>> class_heights;
  nlohmann::json training = nlohmann::json::object();  // meshes, samples, figures, confusion matrix
};

struct Ranking {
  std::vector<std::pair<std::string, double>> classes;  // by falling probability
  const std::string& best() const { return classes.front().first; }
  double probability() const { return classes.front().second; }
};

void writeObjectModel(const std::string& path, const ObjectModel& model);
// InputError naming the file when it is missing, not a model, or of another format version.
ObjectModel readObjectModel(const std::string& path);

// What is known of how an object was seen, beyond its points.
struct ObjectSighting {
  std::optional<double> support_z;  // as objectFeatures takes it
  bool top_out_of_view = false;     // no sensor saw the space above its highest points
};

// The classes for an object's points, most probable first.
Ranking classifyPoints(const ObjectModel& model, const Cloud& points, const ObjectSighting& sighting = {});

// How tall an object of class `cls` likely is of which `seen` metres were seen, its top out of
// view: the median height of the class's training meshes taller than that. Nothing when the
// model has no heights for the class or none is taller: the part seen is then the best guess.
std::optional<double> likelyHeight(const ObjectModel& model, const std::string& cls, double seen);

}  // namespace kitchenmap
