#include "simulation/simulated_session.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/pose_json.h"
#include "core/progress.h"
#include "core/random.h"
#include "simulation/raycaster.h"

namespace kitchenmap::sim {
namespace fs = std::filesystem;
namespace {

nlohmann::json frontJson(const Front& f) {
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& c : f.corners) corners.push_back(vectorToJson(c));
  nlohmann::json j = {{"part", f.part}, {"class", f.cls}, {"corners", corners}, {"normal", vectorToJson(f.normal)},
                      {"state", f.open ? "open" : "closed"},
                      {"articulation", {{"type", f.articulation}, {"axis", vectorToJson(f.axis)}, {"limits", f.limits}}}};
  if (f.articulation == "revolute") j["articulation"]["origin"] = vectorToJson(f.origin);
  if (f.handle) j["handle"] = {{"position", vectorToJson(*f.handle)}, {"kind", f.handle_kind}};
  return j;
}

nlohmann::json surfaceJson(const Surface& s) {
  nlohmann::json polygon = nlohmann::json::array();
  for (const auto& p : s.polygon) polygon.push_back(vectorToJson(p));
  return {{"part", s.part}, {"class", s.cls}, {"kind", s.kind}, {"height", s.height}, {"polygon", polygon},
          {"plane", {0, 0, 1, -s.height}}};
}

// An obstacle part (a chair, the table's legs): the box around its triangles.
nlohmann::json obstacleJson(const Kitchen& kitchen, const Part& part) {
  Eigen::AlignedBox3d box;
  for (std::size_t f = 0; f < kitchen.mesh.faces.size(); ++f)
    if (kitchen.mesh.face_part[f] == part.id)
      for (int k = 0; k < 3; ++k) box.extend(kitchen.mesh.vertices[kitchen.mesh.faces[f][k]]);
  return {{"part", part.id}, {"name", part.name}, {"bbox", boxToJson(box)}};
}

nlohmann::json objectJson(const PlacedObject& o) {
  return {{"part", o.part}, {"class", o.cls}, {"pose", poseToJson(o.pose)}, {"on", o.on},
          {"centroid", vectorToJson(o.bbox.center())}, {"bbox", boxToJson(o.bbox)}};
}

std::string scanName(std::size_t i, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof name, "scan_%03zu%s", i, extension);
  return name;
}

void writeLabels(const std::string& path, const std::vector<int>& labels) {
  writeFileAtomically(path, [&](std::ostream& out) {
    for (int l : labels) out << l << '\n';
  });
}

}  // namespace

std::vector<Eigen::Isometry3d> sensorPath(const Kitchen& kitchen, int views, std::uint64_t seed) {
  std::vector<Eigen::Isometry3d> poses;
  Random random(seed, 7777);
  // Along the room, at most kMaxStep apart so that consecutive views overlap well over half
  // (a 58 degree camera 2 m from the fronts sees 2.2 m of them).
  constexpr double kMaxStep = 0.6;
  const double room_x0 = kitchen.room.min().x() + 0.8, room_x1 = kitchen.room.max().x() - 0.8;
  const double span = std::min(room_x1 - room_x0, kMaxStep * std::max(0, views - 1));
  const double x0 = (room_x0 + room_x1 - span) / 2, x1 = x0 + span;
  for (int k = 0; k < views; ++k) {
    const double s = views > 1 ? double(k) / (views - 1) : 0.5;
    const double yaw = (s - 0.5) * 0.5 + 0.1 * (random.uniform() - 0.5);   // turned towards the row's middle
    const double pitch = (25 + 10 * random.uniform()) * M_PI / 180;        // looking down
    const Eigen::Vector3d forward(-std::sin(yaw) * std::cos(pitch), std::cos(yaw) * std::cos(pitch), -std::sin(pitch));
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = right;
    pose.linear().col(1) = forward.cross(right);
    pose.linear().col(2) = forward;
    const double height = 1.2 + 0.4 * random.uniform();  // drawn before the distance, as the data was made
    const double farther = 0.2 * random.uniform();
    pose.translation() = Eigen::Vector3d(x0 + s * (x1 - x0), kitchen.cabinet_front_y - 2.0 - farther, height);
    poses.push_back(pose);
  }
  return poses;
}

nlohmann::json groundTruthJson(const Kitchen& kitchen, const std::vector<std::string>& files,
                               const std::vector<Eigen::Isometry3d>& poses, const std::vector<std::string>& states) {
  nlohmann::json parts = nlohmann::json::array(), fronts = nlohmann::json::array(), tables = nlohmann::json::array(),
                 shelves = nlohmann::json::array(), objects = nlohmann::json::array(), scans = nlohmann::json::array(),
                 obstacles = nlohmann::json::array();
  for (const Part& p : kitchen.parts) {
    parts.push_back({{"id", p.id}, {"kind", p.kind}, {"name", p.name}});
    if (p.kind == "obstacle") obstacles.push_back(obstacleJson(kitchen, p));
  }
  for (const Front& f : kitchen.fronts) fronts.push_back(frontJson(f));
  for (const Surface& s : kitchen.surfaces) (s.cls == "shelf" ? shelves : tables).push_back(surfaceJson(s));
  for (const PlacedObject& o : kitchen.objects) objects.push_back(objectJson(o));
  for (std::size_t i = 0; i < files.size(); ++i)
    scans.push_back({{"file", files[i]}, {"pose", poseToJson(poses[i])}, {"state", states[i]}});
  return {{"format", "kitchenmap-ground-truth/1"}, {"units", "m"}, {"frame", "world"},
          {"ground_plane", {0, 0, 1, 0}},
          {"room", boxToJson(kitchen.room)},
          {"parts", parts}, {"fronts", fronts}, {"tables", tables}, {"shelves", shelves}, {"objects", objects},
          {"obstacles", obstacles}, {"scans", scans}};
}

// Which cells (2 cm) of each closed front's rectangle the closed-state scans saw.
class FrontVisibility {
 public:
  explicit FrontVisibility(const Kitchen& kitchen) : kitchen_(kitchen), seen_(kitchen.fronts.size()) {
    for (std::size_t f = 0; f < kitchen.fronts.size(); ++f) {
      by_part_[kitchen.fronts[f].part] = f;
      seen_[f].assign(std::size_t(columns(f)) * std::size_t(rows(f)), false);
    }
  }
  void add(const SimulatedView& view, const Eigen::Isometry3d& pose) {
    for (std::size_t i = 0; i < view.cloud.size(); ++i) {
      const auto it = by_part_.find(view.labels[i]);
      if (it == by_part_.end()) continue;
      const Front& f = kitchen_.fronts[it->second];
      const Eigen::Vector3d q = pose * view.cloud[i].getVector3fMap().cast<double>() - f.corners[0];
      const int u = int(q.dot((f.corners[1] - f.corners[0]).normalized()) / kCell);
      const int v = int(q.dot((f.corners[3] - f.corners[0]).normalized()) / kCell);
      if (u >= 0 && v >= 0 && u < columns(it->second) && v < rows(it->second)) seen_[it->second][v * columns(it->second) + u] = true;
    }
  }
  double share(std::size_t f) const {
    return seen_[f].empty() ? 0 : double(std::count(seen_[f].begin(), seen_[f].end(), true)) / double(seen_[f].size());
  }

 private:
  static constexpr double kCell = 0.02;
  int columns(std::size_t f) const { return std::max(1, int((kitchen_.fronts[f].corners[1] - kitchen_.fronts[f].corners[0]).norm() / kCell)); }
  int rows(std::size_t f) const { return std::max(1, int((kitchen_.fronts[f].corners[3] - kitchen_.fronts[f].corners[0]).norm() / kCell)); }
  const Kitchen& kitchen_;
  std::map<int, std::size_t> by_part_;
  std::vector<std::vector<bool>> seen_;
};

SimulationSummary simulateSession(const SimulationParams& params, const std::string& out_dir) {
  const auto begin = std::chrono::steady_clock::now();
  ensureDirectory(out_dir);
  KitchenParams closed = params.kitchen;
  closed.open_fronts.clear();
  std::vector<Kitchen> states = {buildKitchen(closed)};
  if (!params.kitchen.open_fronts.empty()) states.push_back(buildKitchen(params.kitchen));
  const std::vector<Eigen::Isometry3d> path = sensorPath(states[0], params.views, params.seed);
  std::vector<std::string> files, state_names;
  std::vector<Eigen::Isometry3d> poses;
  nlohmann::json scans = nlohmann::json::array();
  SimulationSummary summary;
  Progress progress("simulate", path.size() * states.size());
  FrontVisibility visibility(states[0]);
  std::map<int, std::size_t> seen_points;  // closed-state scan points per part
  for (std::size_t s = 0; s < states.size(); ++s) {
    const Raycaster caster(states[s].mesh);
    for (const Eigen::Isometry3d& pose : path) {
      const std::size_t i = files.size();
      const SimulatedView view = simulateView(caster, states[s], pose, params.sensor, params.seed, i);
      CloudData data = fromCloud(view.cloud);
      data.fields.color = params.sensor.color;
      writeCloud((fs::path(out_dir) / scanName(i, ".pcd")).string(), data);
      writeLabels((fs::path(out_dir) / scanName(i, ".labels")).string(), view.labels);
      const std::string state = s == 0 ? "closed" : "open";
      files.push_back(scanName(i, ".pcd"));
      state_names.push_back(state);
      poses.push_back(pose);
      scans.push_back({{"file", files.back()}, {"sensor_pose", params.hide_poses ? nlohmann::json(nullptr) : poseToJson(pose)},
                       {"state", state}, {"labels", scanName(i, ".labels")}});
      if (s == 0) {
        visibility.add(view, pose);
        for (int label : view.labels) ++seen_points[label];
      }
      summary.points += view.cloud.size();
      progress.advance();
    }
  }
  const nlohmann::json session = {{"format", "kitchenmap-session/1"}, {"units", "m"}, {"scans", scans},
                                  {"ground_plane", {0, 0, 1, 0}}};
  // The ground truth describes the closed kitchen, with each front's state in the open scans.
  nlohmann::json truth = groundTruthJson(states[0], files, poses, state_names);
  if (states.size() > 1)
    for (std::size_t f = 0; f < states[1].fronts.size(); ++f) truth["fronts"][f]["open_in_state_open"] = states[1].fronts[f].open;
  for (std::size_t f = 0; f < states[0].fronts.size(); ++f) truth["fronts"][f]["visible_share"] = visibility.share(f);
  for (const char* kind : {"obstacles", "objects"})
    for (auto& o : truth[kind]) o["seen_points"] = seen_points[o["part"].get<int>()];
  writeFileAtomically((fs::path(out_dir) / "ground_truth.json").string(), [&](std::ostream& o) { o << truth.dump(1) << '\n'; });
  writeFileAtomically((fs::path(out_dir) / "session.json").string(), [&](std::ostream& o) { o << session.dump(2) << '\n'; });
  summary.views = files.size();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  summary.seconds_per_view = summary.views ? summary.seconds / double(summary.views) : 0;
  return summary;
}

}  // namespace kitchenmap::sim
