#include "classification/model_file.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_file.h"

namespace kitchenmap {
namespace {
constexpr const char* kFormat = "kitchenmap-classifier/1";

std::vector<std::string> roundClassesFromJson(const nlohmann::json& j, const std::string& path) {
  std::vector<std::string> out;
  if (!j.contains("round_classes")) return out;
  const nlohmann::json& round = j["round_classes"];
  if (!round.is_array() || !std::all_of(round.begin(), round.end(), [](const nlohmann::json& c) { return c.is_string(); }))
    throw InputError(path, "round_classes is not a list of class names");
  for (const auto& c : round) out.push_back(c.get<std::string>());
  return out;
}

std::map<std::string, std::vector<double>> classHeightsFromJson(const nlohmann::json& j, const std::string& path) {
  std::map<std::string, std::vector<double>> out;
  if (!j.contains("class_heights")) return out;
  const nlohmann::json& heights = j["class_heights"];
  const auto positive = [](const nlohmann::json& h) { return h.is_number() && h.get<double>() > 0; };
  const auto heightList = [&](const nlohmann::json& l) { return l.is_array() && std::all_of(l.begin(), l.end(), positive); };
  if (!heights.is_object() || !std::all_of(heights.begin(), heights.end(), heightList))
    throw InputError(path, "class_heights is not a list of positive heights per class");
  for (const auto& [cls, list] : heights.items()) {
    std::vector<double>& h = out[cls] = list.get<std::vector<double>>();
    std::sort(h.begin(), h.end());
  }
  return out;
}
}  // namespace

void writeObjectModel(const std::string& path, const ObjectModel& model) {
  nlohmann::json j = {{"format", kFormat}, {"features", toJson(model.features)}, {"classifier", model.classifier->toJson()},
                      {"round_classes", model.round_classes}, {"class_heights", model.class_heights},
                      {"training", model.training}};
  if (model.top_out_of_view_classifier) j["top_out_of_view_classifier"] = model.top_out_of_view_classifier->toJson();
  writeFileAtomically(path, [&](std::ostream& out) { out << j.dump() << '\n'; });
}

ObjectModel readObjectModel(const std::string& path) {
  const nlohmann::json j = readJsonObject(path);
  if (j.value("format", "") != kFormat) throw InputError(path, std::string("not a classifier model (format ") + kFormat + ")");
  if (!j.contains("features") || !j.contains("classifier")) throw InputError(path, "model without features or classifier");
  ObjectModel m;
  m.features = featureParamsFromJson(j["features"], path);
  m.classifier = readClassifier(j["classifier"], path);
  if (j.contains("top_out_of_view_classifier")) {
    m.top_out_of_view_classifier = readClassifier(j["top_out_of_view_classifier"], path);
    if (m.top_out_of_view_classifier->classes() != m.classifier->classes())
      throw InputError(path, "top_out_of_view_classifier has other classes than classifier");
  }
  m.round_classes = roundClassesFromJson(j, path);
  m.class_heights = classHeightsFromJson(j, path);
  m.training = j.value("training", nlohmann::json::object());
  return m;
}

Ranking classifyPoints(const ObjectModel& model, const Cloud& points, const ObjectSighting& sighting) {
  const Classifier& classifier =
      sighting.top_out_of_view && model.top_out_of_view_classifier ? *model.top_out_of_view_classifier : *model.classifier;
  const std::vector<double> p = classifier.probabilities(objectFeatures(points, model.features, sighting.support_z));
  const std::vector<std::string>& classes = classifier.classes();
  Ranking r;
  for (std::size_t k = 0; k < p.size(); ++k) r.classes.push_back({classes[k], p[k]});
  std::stable_sort(r.classes.begin(), r.classes.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  return r;
}

std::optional<double> likelyHeight(const ObjectModel& model, const std::string& cls, double seen) {
  const auto heights = model.class_heights.find(cls);
  if (heights == model.class_heights.end()) return std::nullopt;
  const std::vector<double>& h = heights->second;
  const auto taller = std::upper_bound(h.begin(), h.end(), seen);
  if (taller == h.end()) return std::nullopt;
  const std::size_t n = std::size_t(h.end() - taller);
  return (taller[(n - 1) / 2] + taller[n / 2]) / 2;
}

}  // namespace kitchenmap
