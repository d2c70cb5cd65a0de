#include "semantic_map/map_reader.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "core/errors.h"
#include "core/json_file.h"
#include "core/pose_json.h"

namespace kitchenmap {
namespace {

// Checks one document, naming the path of what it looks at in its errors.
class MapChecker {
 public:
  explicit MapChecker(std::string source) : source_(std::move(source)) {}

  void document(const nlohmann::json& m) {
    object(m, "");
    if (m.value("format", "") != "kitchenmap-semantic-map/1") fail("format", "must be \"kitchenmap-semantic-map/1\"");
    if (m.value("units", "") != "m") fail("units", "must be \"m\"");
    string(m, "frame", "");
    field(m, "provenance", "");
    for (const char* key : {"version", "created", "seed", "session", "config"}) field(m["provenance"], key, "provenance");
    field(m, "ground_plane", "");
    if (!m["ground_plane"].is_null()) numbers(m["ground_plane"], 4, "ground_plane");
    for (const char* key : {"scans", "regions", "gateways", "furniture", "objects"}) array(m, key, "");
    for (std::size_t i = 0; i < m["scans"].size(); ++i) scan(m["scans"][i], "scans[" + std::to_string(i) + "]");
    for (std::size_t i = 0; i < m["furniture"].size(); ++i) furniture(m["furniture"][i], "furniture[" + std::to_string(i) + "]");
    for (std::size_t i = 0; i < m["objects"].size(); ++i) objectOf(m["objects"][i], "objects[" + std::to_string(i) + "]");
    for (std::size_t i = 0; i < m["regions"].size(); ++i) region(m["regions"][i], "regions[" + std::to_string(i) + "]");
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw InputError(source_, (where.empty() ? std::string("the document") : where) + " " + problem);
  }
  static std::string at(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }
  void object(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_object()) fail(where, "must be an object");
  }
  void field(const nlohmann::json& j, const char* key, const std::string& where) const {
    object(j, where);
    if (!j.contains(key)) fail(at(where, key), "is missing");
  }
  void string(const nlohmann::json& j, const char* key, const std::string& where) const {
    field(j, key, where);
    if (!j[key].is_string()) fail(at(where, key), "must be a string");
  }
  void array(const nlohmann::json& j, const char* key, const std::string& where) const {
    field(j, key, where);
    if (!j[key].is_array()) fail(at(where, key), "must be an array");
  }
  void number(const nlohmann::json& j, const char* key, const std::string& where) const {
    field(j, key, where);
    if (!j[key].is_number() || !std::isfinite(j[key].get<double>())) fail(at(where, key), "must be a finite number");
  }
  void numbers(const nlohmann::json& j, std::size_t n, const std::string& where) const {
    if (!j.is_array() || j.size() != n) fail(where, "must be " + std::to_string(n) + " numbers");
    for (const auto& e : j)
      if (!e.is_number() || !std::isfinite(e.get<double>())) fail(where, "must hold finite numbers only");
  }
  void oneOf(const nlohmann::json& j, const char* key, const std::set<std::string>& allowed, const std::string& where) const {
    string(j, key, where);
    if (!allowed.count(j[key].get<std::string>())) fail(at(where, key), "has an unknown value \"" + j[key].get<std::string>() + "\"");
  }
  void pose(const nlohmann::json& j, const std::string& where) const {
    try {
      poseFromJson(j, where);
    } catch (const InputError&) {
      fail(where, "is not a pose");
    }
  }

  void scan(const nlohmann::json& s, const std::string& where) const {
    string(s, "file", where);
    field(s, "pose", where);
    pose(s["pose"], at(where, "pose"));
    oneOf(s, "status", {"ok", "low_overlap", "not_converged", "failed"}, where);
  }

  void furniture(const nlohmann::json& f, const std::string& where) {
    string(f, "id", where);
    if (!ids_.insert(f["id"].get<std::string>()).second) fail(at(where, "id"), "repeats another furniture id");
    oneOf(f, "class", {"cabinet", "drawer", "shelf", "table", "obstacle"}, where);
    const std::string cls = f["class"].get<std::string>();
    if (cls == "cabinet" || cls == "drawer") {
      field(f, "front", where);
      array(f["front"], "corners", at(where, "front"));
      if (f["front"]["corners"].size() != 4) fail(at(where, "front.corners"), "must hold 4 corners");
      for (const auto& c : f["front"]["corners"]) numbers(c, 3, at(where, "front.corners"));
      field(f["front"], "normal", at(where, "front"));
      numbers(f["front"]["normal"], 3, at(where, "front.normal"));
      oneOf(f, "state", {"closed", "open", "unknown"}, where);
    }
    if (cls == "table" || cls == "shelf") {
      number(f, "height", where);
      array(f, "polygon", where);
      if (f["polygon"].size() < 3) fail(at(where, "polygon"), "must hold at least 3 points");
      for (const auto& p : f["polygon"]) numbers(p, 3, at(where, "polygon"));
      field(f, "plane", where);
      numbers(f["plane"], 4, at(where, "plane"));
    }
    if (cls == "obstacle") {
      field(f, "pose", where);
      pose(f["pose"], at(where, "pose"));
      field(f, "dimensions", where);
      numbers(f["dimensions"], 3, at(where, "dimensions"));
    }
    if (f.contains("articulation")) {
      const std::string a = at(where, "articulation");
      oneOf(f["articulation"], "type", {"revolute", "prismatic"}, a);
      field(f["articulation"], "axis", a);
      numbers(f["articulation"]["axis"], 3, at(a, "axis"));
      field(f["articulation"], "limits", a);
      numbers(f["articulation"]["limits"], 2, at(a, "limits"));
      if (f["articulation"]["type"] == "revolute") {
        field(f["articulation"], "origin", a);
        numbers(f["articulation"]["origin"], 3, at(a, "origin"));
      }
    }
  }

  void objectOf(const nlohmann::json& o, const std::string& where) const {
    string(o, "id", where);
    string(o, "class", where);
    number(o, "confidence", where);
    if (o["confidence"].get<double>() < 0 || o["confidence"].get<double>() > 1) fail(at(where, "confidence"), "must lie in [0, 1]");
    array(o, "ranking", where);
    for (const auto& r : o["ranking"])
      if (!r.is_array() || r.size() != 2 || !r[0].is_string() || !r[1].is_number()) fail(at(where, "ranking"), "must hold [class, probability] pairs");
    field(o, "centroid", where);
    numbers(o["centroid"], 3, at(where, "centroid"));
    field(o, "bbox", where);
    for (const char* key : {"min", "max"}) {
      field(o["bbox"], key, at(where, "bbox"));
      numbers(o["bbox"][key], 3, at(where, std::string("bbox.") + key));
    }
    field(o, "pose", where);
    pose(o["pose"], at(where, "pose"));
    string(o, "on", where);
    if (!ids_.count(o["on"].get<std::string>())) fail(at(where, "on"), "names no furniture of the map");
  }

  void region(const nlohmann::json& r, const std::string& where) const {
    string(r, "id", where);
    string(r, "class", where);
    for (const char* key : {"gateways", "furniture", "objects"}) array(r, key, where);
    for (const auto& id : r["furniture"])
      if (!id.is_string() || !ids_.count(id.get<std::string>())) fail(at(where, "furniture"), "names furniture the map does not hold");
  }

  std::string source_;
  std::set<std::string> ids_;
};

}  // namespace

void checkSemanticMap(const nlohmann::json& map, const std::string& source) { MapChecker(source).document(map); }

void requireValidMap(const nlohmann::json& map, const std::string& name) {
  try {
    checkSemanticMap(map, name);
  } catch (const InputError& e) {
    throw std::logic_error(std::string("the map breaks its own contract: ") + e.what());
  }
}

nlohmann::json readSemanticMap(const std::string& path) {
  nlohmann::json map = readJsonObject(path);
  checkSemanticMap(map, path);
  return map;
}

}  // namespace kitchenmap
