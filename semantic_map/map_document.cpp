#include "semantic_map/map_document.h"

#include <ctime>
#include <optional>

#include "core/pose_json.h"

namespace kitchenmap {
namespace {

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

nlohmann::json planeJson(const Eigen::Vector4d& p) { return {p[0], p[1], p[2], p[3]}; }

nlohmann::json surfaceJson(const SupportSurface& s, const std::string& id, bool shelf) {
  nlohmann::json polygon = nlohmann::json::array();
  // The top's concave hull where there is one, as the paper describes it.
  for (const auto& p : s.boundary.size() >= 3 ? s.boundary : s.polygon) polygon.push_back(vectorToJson(p));
  nlohmann::json j = {{"id", id}, {"class", shelf ? "shelf" : "table"}, {"height", s.height},
                      {"polygon", polygon}, {"plane", planeJson(s.plane)}, {"area", s.area}};
  if (!shelf) j["kind"] = s.kind;
  return j;
}

nlohmann::json articulationJson(const Articulation& a) {
  nlohmann::json j = {{"type", a.type}, {"axis", vectorToJson(a.axis)}, {"limits", {a.limits[0], a.limits[1]}},
                      {"observed", a.observed}};
  if (a.type == "revolute") j["origin"] = vectorToJson(a.origin);
  if (a.observed) j["opening"] = a.opening;
  return j;
}

nlohmann::json frontJson(const DetectedFront& f, const Articulation& articulation, const std::string& id) {
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& c : f.corners) corners.push_back(vectorToJson(c));
  nlohmann::json j = {{"id", id}, {"class", f.cls}, {"front", {{"corners", corners}, {"normal", vectorToJson(f.normal)}}},
                      {"state", "closed"}, {"articulation", articulationJson(articulation)}, {"support", f.support}};
  if (f.handle) j["handle"] = {{"position", vectorToJson(f.handle->position)}, {"kind", f.handle->kind}};
  if (f.depth) {
    // The body frame of formats.md: x along the width, z up, y into the furniture, origin at the
    // box's centre; dimensions [width, height, depth].
    Eigen::Matrix3d axes;
    axes.col(0) = (f.corners[1] - f.corners[0]).normalized();
    axes.col(2) = (f.corners[3] - f.corners[0]).normalized();
    axes.col(1) = axes.col(2).cross(axes.col(0));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = axes;
    pose.translation() = (f.corners[0] + f.corners[2]) / 2 - f.normal * (*f.depth / 2);
    j["dimensions"] = {f.width(), f.height(), *f.depth};
    j["pose"] = poseToJson(pose);
  }
  return j;
}

nlohmann::json obstacleJson(const Obstacle& o, const std::string& id) {
  return {{"id", id}, {"class", "obstacle"}, {"pose", poseToJson(o.pose)},
          {"dimensions", vectorToJson(o.dimensions)}, {"bbox", boxToJson(o.bbox)}, {"points", o.points.size()}};
}

// The region's main axes: along its largest wall and across it, horizontal (else along the first
// front row); none when neither was seen.
nlohmann::json regionAxes(const EnvironmentModel& m) {
  const Eigen::Vector3d up = m.up.normalized();
  std::optional<Eigen::Vector3d> across;
  std::size_t largest = 0;
  for (const Wall& w : m.walls)
    if (w.points.size() > largest) largest = w.points.size(), across = w.plane.head<3>();
  if (!across && !m.fronts.empty()) across = m.fronts.front().normal;
  if (!across) return nlohmann::json::array();
  const Eigen::Vector3d y = (*across - up * up.dot(*across)).normalized(), x = y.cross(up);
  return {vectorToJson(x), vectorToJson(y)};
}

nlohmann::json objectJson(const ObjectCandidate& c, std::size_t k, const std::vector<SupportSurface>& tables) {
  // Its pose: origin at the centre of its base, on the table's plane.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d up = tables[c.surface].plane.head<3>();
  pose.translation() = c.centroid - up * (up.dot(c.centroid) + tables[c.surface].plane[3]);
  return {{"id", "o" + std::to_string(k)}, {"class", "unknown"}, {"confidence", 0.0},
          {"ranking", nlohmann::json::array()}, {"centroid", vectorToJson(c.centroid)}, {"bbox", boxToJson(c.bbox)},
          {"pose", poseToJson(pose)}, {"on", "f" + std::to_string(c.surface)}, {"points", c.points.size()}};
}

}  // namespace

nlohmann::json environmentDocument(const EnvironmentModel& m, const MapProvenance& provenance) {
  nlohmann::json furniture = nlohmann::json::array(), objects = nlohmann::json::array();
  nlohmann::json furniture_ids = nlohmann::json::array(), object_ids = nlohmann::json::array();
  const auto add = [&](nlohmann::json item) {
    furniture_ids.push_back(item["id"]);
    furniture.push_back(std::move(item));
  };
  const auto next_id = [&] { return "f" + std::to_string(furniture.size()); };
  for (const SupportSurface& t : m.tables) add(surfaceJson(t, next_id(), false));
  for (const SupportSurface& s : m.shelves) add(surfaceJson(s, next_id(), true));
  for (std::size_t k = 0; k < m.fronts.size(); ++k) add(frontJson(m.fronts[k], m.articulations[k], next_id()));
  for (const Obstacle& o : m.obstacles) add(obstacleJson(o, next_id()));
  for (std::size_t k = 0; k < m.objects.size(); ++k) {
    objects.push_back(objectJson(m.objects[k], k, m.tables));
    object_ids.push_back(objects.back()["id"]);
  }
  const nlohmann::json region = {{"id", "r0"}, {"class", "kitchen"}, {"bbox", boxToJson(m.bounds)}, {"axes", regionAxes(m)},
                                 {"gateways", nlohmann::json::array()}, {"furniture", furniture_ids}, {"objects", object_ids}};
  return {{"format", "kitchenmap-semantic-map/1"}, {"units", "m"}, {"frame", "world"},
          {"provenance", {{"version", KITCHENMAP_VERSION}, {"created", utcNow()}, {"seed", provenance.seed},
                          {"session", provenance.session}, {"config", provenance.config}}},
          {"ground_plane", m.ground ? planeJson(*m.ground) : nlohmann::json(nullptr)},
          {"scans", nlohmann::json::array()},
          {"regions", {region}},
          {"gateways", nlohmann::json::array()},
          {"furniture", furniture},
          {"objects", objects}};
}

}  // namespace kitchenmap
