#include "simulation/evaluate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>

#include <Eigen/Geometry>

#include "core/errors.h"
#include "core/polygon.h"
#include "core/pose_json.h"

namespace kitchenmap::sim {
namespace {

using Corners = std::array<Eigen::Vector3d, 4>;

struct FrontRecord {
  Corners corners;
  Eigen::Vector3d normal;
  std::string cls;
  std::string articulation;  // empty when the map does not say
  bool seen = true;          // truth: enough of it was in the scans to be found
  bool opened = false;       // truth: open in the session's open-state scans
};


std::vector<FrontRecord> readFronts(const nlohmann::json& list, bool map_side, double min_visible_share = 0) {
  std::vector<FrontRecord> out;
  for (const auto& f : list) {
    const std::string cls = f.value("class", "");
    if (cls != "cabinet" && cls != "drawer") continue;
    const nlohmann::json& front = map_side ? f.at("front") : f;
    FrontRecord r;
    for (int k = 0; k < 4; ++k) r.corners[k] = vectorFromJson(front.at("corners").at(k));
    r.normal = vectorFromJson(front.at("normal")).normalized();
    r.cls = cls;
    if (f.contains("articulation") && f["articulation"].is_object()) r.articulation = f["articulation"].value("type", "");
    r.seen = f.value("visible_share", 1.0) >= min_visible_share;
    r.opened = f.value("open_in_state_open", false);
    out.push_back(r);
  }
  return out;
}

FrontRecord moved(const FrontRecord& f, const Eigen::Isometry3d& t) {
  FrontRecord m = f;
  for (auto& c : m.corners) c = t * c;
  m.normal = t.linear() * f.normal;
  return m;
}

// IoU of the map front's rectangle with the true one, in the true front's plane; 0 when they
// face different ways or lie in different planes.
double frontIou(const FrontRecord& truth, const FrontRecord& map, const EvaluationParams& p) {
  if (truth.normal.dot(map.normal) < std::cos(p.max_normal_angle_deg * M_PI / 180)) return 0;
  const Eigen::Vector3d origin = truth.corners[0];
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : map.corners) centre += c / 4;
  if (std::abs((centre - origin).dot(truth.normal)) > p.max_plane_distance) return 0;
  const Eigen::Vector3d u = (truth.corners[1] - origin).normalized(), v = (truth.corners[3] - origin).normalized();
  const double w = (truth.corners[1] - origin).norm(), h = (truth.corners[3] - origin).norm();
  double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
  for (const auto& c : map.corners) {
    u0 = std::min(u0, (c - origin).dot(u)), u1 = std::max(u1, (c - origin).dot(u));
    v0 = std::min(v0, (c - origin).dot(v)), v1 = std::max(v1, (c - origin).dot(v));
  }
  const double iw = std::max(0.0, std::min(w, u1) - std::max(0.0, u0)), ih = std::max(0.0, std::min(h, v1) - std::max(0.0, v0));
  const double inter = iw * ih, uni = w * h + (u1 - u0) * (v1 - v0) - inter;
  return uni > 0 ? inter / uni : 0;
}

// Greedy one-to-one matching by falling IoU: pairs (truth index, map index).
std::vector<std::pair<std::size_t, std::size_t>> matchFronts(const std::vector<FrontRecord>& truth,
                                                             const std::vector<FrontRecord>& map, const EvaluationParams& p) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t t = 0; t < truth.size(); ++t)
    for (std::size_t m = 0; m < map.size(); ++m) {
      const double iou = frontIou(truth[t], map[m], p);
      if (iou >= p.min_front_iou) candidates.push_back({iou, t, m});
    }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<char> used_t(truth.size(), 0), used_m(map.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& [iou, t, m] : candidates) {
    if (used_t[t] || used_m[m]) continue;
    used_t[t] = used_m[m] = 1;
    pairs.push_back({t, m});
  }
  return pairs;
}

Eigen::Isometry3d rigidFromCorners(const Corners& from, const Corners& to) {
  Eigen::Matrix<double, 3, 4> a, b;
  for (int k = 0; k < 4; ++k) a.col(k) = from[k], b.col(k) = to[k];
  return Eigen::Isometry3d(Eigen::umeyama(a, b, false));
}

std::vector<FrontRecord> movedAll(const std::vector<FrontRecord>& fronts, const Eigen::Isometry3d& t) {
  std::vector<FrontRecord> out;
  for (const auto& f : fronts) out.push_back(moved(f, t));
  return out;
}

// The map -> world transform that matches the most fronts, tried from every pairing of a map
// front with a true one (the map's frame is unknown, not its scale).
Eigen::Isometry3d alignByFronts(const std::vector<FrontRecord>& truth, const std::vector<FrontRecord>& map,
                                const EvaluationParams& p) {
  Eigen::Isometry3d best = Eigen::Isometry3d::Identity();
  std::size_t best_matches = 0;
  for (const auto& m : map)
    for (const auto& t : truth) {
      const Eigen::Isometry3d candidate = rigidFromCorners(m.corners, t.corners);
      const std::size_t matches = matchFronts(truth, movedAll(map, candidate), p).size();
      if (matches > best_matches) best_matches = matches, best = candidate;
    }
  return best;
}

double share(std::size_t part, std::size_t whole) { return whole ? double(part) / double(whole) : 0.0; }

// The centroid of a horizontal polygon's area (a concave outline has many vertices along its
// bays, which would pull a mean of the vertices), at its vertices' mean height.
Eigen::Vector3d polygonCentroid(const nlohmann::json& polygon) {
  std::vector<Eigen::Vector2d> xy;
  double z = 0;
  for (const auto& p : polygon) {
    const Eigen::Vector3d v = vectorFromJson(p);
    xy.emplace_back(v.x(), v.y());
    z += v.z();
  }
  if (xy.empty()) return Eigen::Vector3d::Zero();
  const Eigen::Vector2d c = areaCentroid(xy);
  return {c.x(), c.y(), z / double(xy.size())};
}

// The true surfaces against the map's furniture of class `cls`: each matched by the nearest map
// surface whose polygon centre lies within the distance (horizontally, or in 3D for stacked
// shelf boards); the figures are recall, mean height error and the share with the right kind.
struct SurfaceScores {
  std::size_t truths = 0, matched = 0, same_kind = 0;
  double height_error = 0;
};

SurfaceScores scoreSurfaces(const nlohmann::json& truths, const nlohmann::json& furniture, const std::string& cls,
                            const Eigen::Isometry3d& t, double max_distance, bool in_3d) {
  SurfaceScores s;
  s.truths = truths.size();
  for (const auto& g : truths) {
    const Eigen::Vector3d gc = polygonCentroid(g.at("polygon"));
    const nlohmann::json* best = nullptr;
    double best_distance = max_distance;
    for (const auto& f : furniture) {
      if (f.value("class", "") != cls || !f.contains("polygon")) continue;
      const Eigen::Vector3d offset = t * polygonCentroid(f["polygon"]) - gc;
      const double d = in_3d ? offset.norm() : offset.head<2>().norm();
      if (d <= best_distance) best_distance = d, best = &f;
    }
    if (!best) continue;
    ++s.matched;
    const Eigen::Vector3d mc = t * polygonCentroid((*best)["polygon"]);
    s.height_error += std::abs(best->value("height", mc.z()) - g.at("height").get<double>());
    s.same_kind += best->value("kind", "") == g.value("kind", "");
  }
  return s;
}

nlohmann::json scoreTables(const nlohmann::json& truth, const nlohmann::json& furniture, const Eigen::Isometry3d& t,
                           const EvaluationParams& p) {
  const SurfaceScores tables = scoreSurfaces(truth.at("tables"), furniture, "table", t, p.max_table_distance, false);
  const SurfaceScores shelves = scoreSurfaces(truth.value("shelves", nlohmann::json::array()), furniture, "shelf", t,
                                              p.max_shelf_distance, true);
  const auto mean = [](double sum, std::size_t n) { return n ? nlohmann::json(sum / double(n)) : nlohmann::json(nullptr); };
  return {{"table_recall", share(tables.matched, tables.truths)},
          {"table_height_error", mean(tables.height_error, tables.matched)},
          {"table_kind_accuracy", share(tables.same_kind, tables.matched)},
          {"shelf_recall", share(shelves.matched, shelves.truths)},
          {"shelf_height_error", mean(shelves.height_error, shelves.matched)}};
}

nlohmann::json scoreObjects(const nlohmann::json& truth, const nlohmann::json& objects, const Eigen::Isometry3d& t,
                            const EvaluationParams& p) {
  std::size_t matched = 0, correct = 0, seen = 0, matched_seen = 0;
  std::vector<char> used(objects.size(), 0);
  nlohmann::json per_object = nlohmann::json::array();
  for (const auto& g : truth.at("objects")) {
    // Ground truths written before objects had a count of the points seen on them count all.
    const bool is_seen = g.value("seen_points", p.min_object_points) >= p.min_object_points;
    seen += is_seen;
    const Eigen::Vector3d gc = vectorFromJson(g.at("centroid"));
    std::optional<std::size_t> best;
    double best_distance = p.max_object_distance;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (used[i] || !objects[i].contains("centroid")) continue;
      const double d = (t * vectorFromJson(objects[i]["centroid"]) - gc).norm();
      if (d <= best_distance) best_distance = d, best = i;
    }
    nlohmann::json result = {{"class", g.at("class")}, {"seen", is_seen}, {"mapped_class", nullptr}, {"distance", nullptr}};
    if (best) {
      used[*best] = 1;
      ++matched;
      matched_seen += is_seen;
      result["mapped_class"] = objects[*best].value("class", "");
      result["distance"] = best_distance;
      correct += result["mapped_class"] == g.at("class");
    }
    per_object.push_back(result);
  }
  return {{"objects", per_object},
          {"objects_seen", seen},
          {"objects_mapped", objects.size()},
          {"object_recall", share(matched_seen, seen)},
          {"object_precision", share(matched, objects.size())},
          {"object_class_accuracy", share(correct, matched)}};
}

// The true obstacles (chairs, table legs) against the map's: a map obstacle hits a true one when
// its box's centre lies in the true box grown by the margin. Recall counts the true obstacles
// that the closed-state scans hit often enough; precision all map obstacles.
nlohmann::json scoreObstacles(const nlohmann::json& truth, const nlohmann::json& furniture, const Eigen::Isometry3d& t,
                              const EvaluationParams& p) {
  std::vector<Eigen::AlignedBox3d> boxes;
  std::vector<char> seen, hit;
  for (const auto& g : truth.value("obstacles", nlohmann::json::array())) {
    Eigen::AlignedBox3d box(vectorFromJson(g.at("bbox").at("min")), vectorFromJson(g.at("bbox").at("max")));
    box.extend(box.min() - Eigen::Vector3d::Constant(p.obstacle_margin)).extend(box.max() + Eigen::Vector3d::Constant(p.obstacle_margin));
    boxes.push_back(box);
    seen.push_back(g.value("seen_points", 0) >= p.min_obstacle_points);
    hit.push_back(0);
  }
  std::size_t mapped = 0, right = 0;
  for (const auto& f : furniture) {
    if (f.value("class", "") != "obstacle" || !f.contains("pose")) continue;
    ++mapped;
    const Eigen::Vector3d centre = t * vectorFromJson(f["pose"].at("translation"));
    bool any = false;
    for (std::size_t k = 0; k < boxes.size(); ++k)
      if (boxes[k].contains(centre)) hit[k] = 1, any = true;
    right += any;
  }
  std::size_t seen_count = 0, found = 0;
  for (std::size_t k = 0; k < boxes.size(); ++k) seen_count += seen[k], found += seen[k] && hit[k];
  return {{"obstacles_seen", seen_count}, {"obstacles_mapped", mapped}, {"obstacle_recall", share(found, seen_count)},
          {"obstacle_precision", share(right, mapped)}};
}

// The map -> world transform that puts the map's first scan (by file name) at its true pose:
// the map frame of a session without poses is anchored on scan 0 (formats.md section 1).
std::optional<Eigen::Isometry3d> alignByFirstScan(const nlohmann::json& truth, const nlohmann::json& map, const std::string& map_name) {
  if (!map.contains("scans") || !map["scans"].is_array() || map["scans"].empty()) return std::nullopt;
  const auto& first = map["scans"][0];
  for (const auto& s : truth.at("scans"))
    if (s.at("file") == first.value("file", "") && first.contains("pose"))
      return poseFromJson(s.at("pose"), "ground truth scans") * poseFromJson(first["pose"], map_name + ": scans").inverse();
  return std::nullopt;
}

nlohmann::json scoreScans(const nlohmann::json& truth, const nlohmann::json& map, const Eigen::Isometry3d& t,
                          const std::string& map_name) {
  nlohmann::json per_scan = nlohmann::json::array();
  if (!map.contains("scans")) return per_scan;
  std::map<std::string, Eigen::Isometry3d> true_poses;
  for (const auto& s : truth.at("scans")) true_poses[s.at("file").get<std::string>()] = poseFromJson(s.at("pose"), "ground truth scans");
  for (const auto& s : map["scans"]) {
    const std::string file = s.value("file", "");
    const auto it = true_poses.find(file);
    if (it == true_poses.end() || !s.contains("pose")) continue;
    const Eigen::Isometry3d estimate = t * poseFromJson(s["pose"], map_name + ": scans");
    const Eigen::Isometry3d error = it->second.inverse() * estimate;
    per_scan.push_back({{"file", file}, {"status", s.value("status", "")},
                        {"rotation_deg", Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI},
                        {"translation_mm", error.translation().norm() * 1000}});
  }
  return per_scan;
}

}  // namespace

nlohmann::json evaluateMap(const nlohmann::json& truth, const nlohmann::json& map, const std::string& map_name,
                           const EvaluationParams& p) {
  if (!map.is_object() || !map.contains("furniture") || !map["furniture"].is_array())
    throw InputError(map_name, "not a semantic map or segments.json (no \"furniture\" list)");
  const nlohmann::json objects = map.value("objects", nlohmann::json::array());
  std::vector<FrontRecord> true_fronts, map_fronts;
  try {
    true_fronts = readFronts(truth.at("fronts"), false, p.min_visible_share);
    map_fronts = readFronts(map["furniture"], true);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(map_name, std::string("malformed front: ") + e.what());
  }
  const bool aligned = map.value("frame", "world") != "world";
  const std::optional<Eigen::Isometry3d> by_scan = aligned ? alignByFirstScan(truth, map, map_name) : std::nullopt;
  const Eigen::Isometry3d t = !aligned ? Eigen::Isometry3d::Identity() : by_scan ? *by_scan : alignByFronts(true_fronts, map_fronts, p);
  const std::vector<FrontRecord> placed = movedAll(map_fronts, t);
  const auto pairs = matchFronts(true_fronts, placed, p);
  std::size_t same_class = 0, same_articulation = 0, matched_seen = 0, matched_opened = 0, same_opened_articulation = 0;
  double corner_error = 0;
  for (const auto& [ti, mi] : pairs) {
    const FrontRecord& truth_front = true_fronts[ti];
    same_class += truth_front.cls == placed[mi].cls;
    const bool articulation_right = !placed[mi].articulation.empty() &&
                                    placed[mi].articulation == (truth_front.cls == "drawer" ? "prismatic" : "revolute");
    same_articulation += articulation_right;
    matched_seen += truth_front.seen;
    matched_opened += truth_front.opened;
    same_opened_articulation += truth_front.opened && articulation_right;
    for (int k = 0; k < 4; ++k) corner_error += (truth_front.corners[k] - placed[mi].corners[k]).norm() / 4;
  }
  const auto seen = std::count_if(true_fronts.begin(), true_fronts.end(), [](const FrontRecord& f) { return f.seen; });
  const auto opened = std::count_if(true_fronts.begin(), true_fronts.end(), [](const FrontRecord& f) { return f.opened; });
  nlohmann::json scores = {
      {"format", "kitchenmap-evaluation/1"},
      {"aligned_from_fronts", aligned && !by_scan},
      {"aligned_from_first_scan", by_scan.has_value()},
      {"fronts_true", true_fronts.size()},
      {"fronts_mapped", map_fronts.size()},
      {"fronts_seen", seen},
      {"fronts_opened", opened},
      {"fronts_matched", pairs.size()},
      {"front_recall", share(matched_seen, std::size_t(seen))},
      {"front_precision", share(pairs.size(), map_fronts.size())},
      {"door_drawer_accuracy", share(same_class, pairs.size())},
      {"articulation_accuracy", share(same_articulation, pairs.size())},
      {"opened_matched", matched_opened},
      {"opened_articulation_accuracy", share(same_opened_articulation, matched_opened)},
      {"corner_error", pairs.empty() ? nlohmann::json(nullptr) : nlohmann::json(corner_error / double(pairs.size()))}};
  scores.update(scoreTables(truth, map["furniture"], t, p));
  scores.update(scoreObjects(truth, objects, t, p));
  scores.update(scoreObstacles(truth, map["furniture"], t, p));
  scores["scans"] = scoreScans(truth, map, t, map_name);
  const double overall = (scores["front_recall"].get<double>() + scores["front_precision"].get<double>() +
                          scores["door_drawer_accuracy"].get<double>() + scores["table_recall"].get<double>() +
                          scores["object_recall"].get<double>()) / 5;
  scores["score"] = overall;
  return scores;
}

}  // namespace kitchenmap::sim
