#include "semantic_map/map_job.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include <Eigen/Geometry>
#include <unistd.h>

#include "classification/object_features.h"
#include "classification/object_mesh.h"
#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/errors.h"
#include "core/pose_json.h"
#include "resampling/rmls.h"
#include "semantic_map/detail/furniture_geometry.h"
#include "semantic_map/detail/polygon_mesh.h"
#include "semantic_map/exports.h"
#include "semantic_map/map_document.h"
#include "semantic_map/map_reader.h"
#include "semantic_map/plan.h"
#include "simulation/mesh_io.h"

namespace kitchenmap {
namespace fs = std::filesystem;
namespace {

// Formats.md section 2 class codes of model.pcd's `label`.
enum LabelCode { kUnassigned = 0, kFloor = 1, kWall = 2, kCabinet = 3, kDrawer = 4, kShelf = 5, kTable = 6, kObstacle = 7, kObject = 8 };

template <typename Work>
void timed(MapResult& r, const std::string& stage, Work work) {
  const auto begin = std::chrono::steady_clock::now();
  work();
  r.timings.push_back({stage, std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count()});
}

void transformCloud(Cloud& cloud, const Eigen::Isometry3d& t) {
  const Eigen::Matrix3f r = t.linear().cast<float>();
  const Eigen::Vector3f o = t.translation().cast<float>();
  for (Point& p : cloud) {
    p.getVector3fMap() = r * p.getVector3fMap() + o;
    p.getNormalVector3fMap() = r * p.getNormalVector3fMap();
  }
}

// The ground of a model in scan 0's sensor frame, where up is known only roughly: the sensor's
// -y, off by its unknown pitch and roll. The pieces up to kRoughTilt off it give a first ground;
// the floor is then fitted again with up along the last ground, at the usual tilt, until it
// turns less than kSettledDeg. A fit leans towards the up it is given: for a camera looking 28
// degrees down the first fit was 6 degrees off, the second 1, the third 0.13
// (MapJob.WithoutPosesTheMapIsLevelledOnTheFloor).
std::optional<Eigen::Vector4d> groundInSensorFrame(const Cloud& model, const MapParams& params) {
  constexpr double kRoughTilt = 45, kSettledDeg = 0.05;
  constexpr int kMaxFits = 4;
  SupportParams support = params.environment.support;
  support.up = -Eigen::Vector3d::UnitY();
  support.planes.max_tilt_deg = kRoughTilt;
  std::optional<Eigen::Vector4d> ground = findGround(model, support);
  support.planes.max_tilt_deg = params.environment.support.planes.max_tilt_deg;
  for (int fit = 0; ground && fit < kMaxFits; ++fit) {
    support.up = ground->head<3>();
    const std::optional<Eigen::Vector4d> again = findGround(model, support);
    if (!again) break;
    const double turned = std::acos(std::clamp(again->head<3>().dot(support.up), -1.0, 1.0)) * 180 / M_PI;
    ground = again;
    if (turned < kSettledDeg) break;
  }
  return ground;
}

// Without any known pose the model is in scan 0's sensor frame (x right, y down, z forward).
// Formats.md: the map frame is then scan 0's frame turned so that +z is up (the ground's normal)
// with its origin on the ground below scan 0's sensor.
Eigen::Isometry3d levelledFrame(const Cloud& model, const MapParams& params) {
  const std::optional<Eigen::Vector4d> ground = groundInSensorFrame(model, params);
  if (!ground) return Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));  // y down -> z up
  const Eigen::Vector3d n = ground->head<3>();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d below_sensor = -(*ground)[3] * n;  // the sensor (origin) projected onto the ground
  t.translation() = -(t.linear() * below_sensor);
  return t;
}

void level(MapResult& r, const MapParams& params) {
  const Eigen::Isometry3d t = levelledFrame(r.merged.model.cloud, params);
  transformCloud(r.merged.model.cloud, t);
  if (r.merged.open_model) transformCloud(r.merged.open_model->cloud, t);
  for (MergedScan& s : r.merged.scans) s.pose = t * s.pose;
}

nlohmann::json scansJson(const MergeResult& merged) {
  nlohmann::json scans = nlohmann::json::array();
  for (const MergedScan& s : merged.scans)
    scans.push_back({{"file", s.entry.file}, {"pose", poseToJson(s.pose)}, {"status", statusName(s.status)},
                     {"fitness", s.fitness}, {"rmse", s.rmse}, {"state", s.entry.state == FrontState::Open ? "open" : "closed"}});
  return scans;
}

CloudData resampled(const CloudData& cloud, double step, const MapParams& params) {
  RmlsParams rmls;
  rmls.step = step;
  rmls.seed = static_cast<unsigned>(params.seed);
  rmls.threads = params.threads;
  return resampleRmls(cloud, rmls).cloud;
}

// The fused models smoothed and evened out by RMLS, where configured.
void resampleModels(MergeResult& merged, const MapParams& params) {
  merged.model = resampled(merged.model, params.model_resample_step, params);
  if (merged.open_model) merged.open_model = resampled(*merged.open_model, params.model_resample_step, params);
}

Cloud pointsOf(const Cloud& model, const ObjectCandidate& object) {
  Cloud points;
  for (std::uint32_t i : object.points) points.push_back(model[i]);
  return points;
}

// A round class's object seen too noisily for its axis to show takes the axis from the side seen.
void placeRoundObject(const MapResult& r, const MapParams& params, ObjectCandidate& o) {
  const ObjectExtent extent = objectExtent(r.merged.model.cloud, o.points, r.environment.tables[o.surface].plane,
                                           params.environment.objects.extent, KnownShape::Round);
  o.centroid = extent.centre;
  o.bbox = extent.bbox;
}

// An object whose top no sensor saw reaches as high as its class's objects likely do
// (likelyHeight), not only as high as seen: a bottle on a counter whose neck lay above a camera's
// view would otherwise have its centre half the unseen part's length low.
void raiseCutOffTop(const Cloud& model_cloud, const Eigen::Vector4d& plane, const ObjectModel& model, const std::string& cls,
                    ObjectCandidate& o) {
  const Eigen::Vector3d up = plane.head<3>();
  double seen = 0;
  for (std::uint32_t i : o.points) seen = std::max(seen, up.dot(model_cloud[i].getVector3fMap().cast<double>()) + plane[3]);
  const std::optional<double> height = likelyHeight(model, cls, seen);
  if (!height) return;
  o.centroid += up * (*height - seen) / 2;
  o.bbox.extend(o.bbox.max() + up * (*height - seen));
}

void classifyObjects(MapResult& r, const MapParams& params) {
  if (params.object_model.empty()) return;
  const ObjectModel model = readObjectModel(params.object_model);
  const auto& round = model.round_classes;
  for (ObjectCandidate& o : r.environment.objects) {
    // The object's height from the surface under it, where up is the model's z.
    const Eigen::Vector4d& plane = r.environment.tables[o.surface].plane;  // n.p + d = 0
    ObjectSighting sighting;
    if (std::abs(plane.z()) > 0.9) sighting.support_z = -(plane.x() * o.centroid.x() + plane.y() * o.centroid.y() + plane[3]) / plane.z();
    sighting.top_out_of_view = o.top_out_of_view;
    r.object_classes.push_back(classifyPoints(model, pointsOf(r.merged.model.cloud, o), sighting));
    const std::string& cls = r.object_classes.back().best();
    if (std::find(round.begin(), round.end(), cls) != round.end()) placeRoundObject(r, params, o);
    if (o.top_out_of_view) raiseCutOffTop(r.merged.model.cloud, plane, model, cls, o);
  }
}

nlohmann::json mapDocument(const MapResult& r, const MapParams& params, const nlohmann::json& config, const std::string& session) {
  nlohmann::json map = environmentDocument(r.environment, {session, params.seed, config});
  map["frame"] = r.merged.world_frame ? "world" : "scan_0_levelled";
  map["scans"] = scansJson(r.merged);
  for (std::size_t k = 0; k < r.object_classes.size(); ++k) {
    nlohmann::json ranking = nlohmann::json::array();
    for (const auto& [cls, p] : r.object_classes[k].classes) ranking.push_back({cls, p});
    map["objects"][k]["class"] = r.object_classes[k].best();
    map["objects"][k]["confidence"] = r.object_classes[k].probability();
    map["objects"][k]["ranking"] = ranking;
  }
  map["obstacles"] = {{"octomap", "obstacles.bt"}, {"resolution", params.obstacle_resolution}};
  for (auto& f : map["furniture"]) f["mesh"] = "meshes/" + f["id"].get<std::string>() + ".ply";
  for (auto& o : map["objects"]) o["mesh"] = "meshes/" + o["id"].get<std::string>() + ".ply";
  return map;
}

// Per model point: formats.md's class code and the index into furniture or objects.
struct PointLabels {
  std::vector<std::int32_t> label, instance;
};

PointLabels labelPoints(const MapResult& r) {
  const Cloud& cloud = r.merged.model.cloud;
  const EnvironmentModel& e = r.environment;
  PointLabels l{std::vector<std::int32_t>(cloud.size(), kUnassigned), std::vector<std::int32_t>(cloud.size(), -1)};
  if (e.ground) {
    const Eigen::Vector4d g = *e.ground;
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (std::abs(g.head<3>().dot(cloud[i].getVector3fMap().cast<double>()) + g[3]) < 0.02) l.label[i] = kFloor;
  }
  std::int32_t furniture = 0;
  const auto mark = [&](const std::vector<std::uint32_t>& points, LabelCode code, std::int32_t instance) {
    for (std::uint32_t i : points) l.label[i] = code, l.instance[i] = instance;
  };
  for (const Wall& w : e.walls) mark(w.points, kWall, -1);
  for (const SupportSurface& t : e.tables) mark(t.points, kTable, furniture++);
  for (const SupportSurface& s : e.shelves) mark(s.points, kShelf, furniture++);
  for (const DetectedFront& f : e.fronts) mark(f.points, f.cls == "drawer" ? kDrawer : kCabinet, furniture++);
  for (const Obstacle& o : e.obstacles) mark(o.points, kObstacle, furniture++);
  for (std::size_t k = 0; k < e.objects.size(); ++k) mark(e.objects[k].points, kObject, std::int32_t(k));
  return l;
}

// A part's mesh: a front's rectangle, or a table's or shelf's outline, triangulated; an
// obstacle's box.
sim::TriangleMesh furnitureMesh(const nlohmann::json& f) {
  if (f["class"] == "obstacle") {
    const detail::ObstacleBox obstacle(f);
    sim::TriangleMesh box;
    box.append(sim::makeBox(obstacle.size), obstacle.pose, 0);
    return box;
  }
  std::vector<Eigen::Vector3d> outline;
  for (const auto& p : f.contains("front") ? f["front"]["corners"] : f["polygon"]) outline.push_back(vectorFromJson(p));
  return triangulatePolygon(outline);
}

// An object's surface: its points RMLS-resampled (where configured), then CGAL's advancing front.
sim::TriangleMesh objectMesh(const Cloud& points, const MapParams& params) {
  return reconstructSurface(params.object_resample_step > 0 ? resampleObjectPoints(points, params.object_resample_step, params.seed) : points);
}

void writeMeshes(const std::string& dir, const MapResult& r, const MapParams& params) {
  ensureDirectory(dir);
  for (const auto& f : r.map["furniture"])
    sim::writePlyMesh(dir + "/" + f["id"].get<std::string>() + ".ply", furnitureMesh(f));
  for (std::size_t k = 0; k < r.environment.objects.size(); ++k) {
    const Cloud points = pointsOf(r.merged.model.cloud, r.environment.objects[k]);
    sim::writePlyMesh(dir + "/o" + std::to_string(k) + ".ply", objectMesh(points, params));
  }
}

std::string reportOf(const MapResult& r) {
  std::ostringstream md;
  const auto& map = r.map;
  std::size_t doors = 0, drawers = 0, tables = 0, counters = 0, shelves = 0, obstacles = 0, observed = 0;
  for (const auto& f : map["furniture"]) {
    const std::string cls = f.value("class", "");
    doors += cls == "cabinet", drawers += cls == "drawer", shelves += cls == "shelf", obstacles += cls == "obstacle";
    tables += cls == "table" && f.value("kind", "") == "table", counters += cls == "table" && f.value("kind", "") == "counter";
    observed += f.contains("articulation") && f["articulation"].value("observed", false);
  }
  md << "# kitchenmap report\n\nSession `" << map["provenance"]["session"].get<std::string>() << "`, frame `"
     << map["frame"].get<std::string>() << "`, seed " << map["provenance"]["seed"] << ".\n\n## Found\n\n"
     << "- " << doors << " doors and " << drawers << " drawers (" << observed << " seen opening in the open-state scans)\n"
     << "- " << tables << " tables, " << counters << " counters, " << shelves << " shelves\n"
     << "- " << obstacles << " obstacles standing on the ground\n"
     << "- " << map["objects"].size() << " objects on tables:";
  for (const auto& o : map["objects"]) md << ' ' << o.value("class", "unknown");
  std::vector<std::string> cut_off;
  for (std::size_t k = 0; k < r.environment.objects.size(); ++k)
    if (r.environment.objects[k].top_out_of_view) cut_off.push_back(map["objects"].at(k).value("id", ""));
  if (!cut_off.empty()) {
    md << "\n- objects whose top no sensor saw (classified by the model's classifier for views cut off at the top, where "
          "it has one; as tall as the class's training meshes taller than the part seen, by their median, where it has "
          "their heights, else a lower bound):";
    for (const std::string& id : cut_off) md << ' ' << id;
  }
  md << "\n\n## Scans\n\n| scan | state | status | fitness | rmse (mm) |\n|---|---|---|---|---|\n";
  for (const auto& s : map["scans"])
    md << "| " << s["file"].get<std::string>() << " | " << s["state"].get<std::string>() << " | " << s["status"].get<std::string>()
       << " | " << s["fitness"].get<double>() << " | " << 1000 * s["rmse"].get<double>() << " |\n";
  if (r.merged.weights.prior_sigma > 0)
    md << "\nThe pose graph found the sensor poses good to " << 1000 * r.merged.weights.prior_sigma
       << " mm and weighed the registrations " << r.merged.weights.edge_variance_factor << " times less than their fits claim.\n";
  md << "\n" << (r.left_out.empty() ? std::string("Every scan was merged.\n") : "Left out of the model:\n");
  for (const std::string& l : r.left_out) md << "- " << l << "\n";
  md << "\n## Timings\n\n| stage | seconds |\n|---|---|\n";
  for (const auto& [stage, s] : r.timings) md << "| " << stage << " | " << s << " |\n";
  return md.str();
}

// A fresh directory beside `out` whose contents then replace `out` in two renames.
class DirectoryReplacement {
 public:
  explicit DirectoryReplacement(const std::string& out) : out_(out) {
    const fs::path parent = fs::absolute(out_).parent_path();
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (!fs::is_directory(parent)) throw OutputError(out_, "cannot create its parent directory");
    staging_ = (parent / (fs::path(out_).filename().string() + ".partial-" + std::to_string(::getpid()))).string();
    fs::remove_all(staging_);
    if (!fs::create_directories(staging_)) throw OutputError(out_, "cannot create a directory beside it");
  }
  ~DirectoryReplacement() {
    std::error_code ignored;
    if (!committed_) fs::remove_all(staging_, ignored);
  }
  std::string file(const std::string& name) const { return (fs::path(staging_) / name).string(); }
  void commit() {
    const std::string previous = staging_ + ".previous";
    std::error_code ec;
    if (fs::exists(out_)) fs::rename(out_, previous, ec);
    if (ec) throw OutputError(out_, "cannot replace: " + ec.message());
    fs::rename(staging_, out_, ec);
    if (ec) {
      fs::rename(previous, out_);
      throw OutputError(out_, "cannot replace: " + ec.message());
    }
    committed_ = true;
    fs::remove_all(previous, ec);
  }

 private:
  std::string out_, staging_;
  bool committed_ = false;
};

}  // namespace

MapResult buildMap(const Session& session, const MapParams& params, const nlohmann::json& config, const std::string& session_name) {
  MapResult r;
  MergeParams merge = params.merge;
  merge.registration.seed = params.seed;
  merge.registration.threads = params.threads;
  timed(r, "registration and fusion", [&] { r.merged = mergeSession(session, merge); });
  for (const MergedScan& s : r.merged.scans)
    if (s.status != RegistrationStatus::Ok) r.left_out.push_back(s.entry.file + ": " + statusName(s.status) + " (" + s.why + ")");
  if (r.merged.model.size() == 0) throw InputError(session.directory, "no scan of state closed could be registered: nothing to map");
  if (!r.merged.world_frame) timed(r, "levelling", [&] { level(r, params); });
  if (params.model_resample_step > 0) timed(r, "RMLS resampling", [&] { resampleModels(r.merged, params); });
  EnvironmentParams environment = params.environment;
  environment.seed = params.seed;
  environment.threads = params.threads;
  if (r.merged.world_frame && session.ground_plane) environment.ground = session.ground_plane;
  for (std::size_t k = 0; k < r.merged.scans.size(); ++k) {
    const MergedScan& s = r.merged.scans[k];
    if (s.status == RegistrationStatus::Ok && s.entry.state != FrontState::Open)
      environment.viewpoints.push_back({s.pose.translation(), std::uint64_t(1) << (k % 64)});
  }
  const CloudData* open = r.merged.open_model ? &*r.merged.open_model : nullptr;
  timed(r, "environment modelling", [&] { r.environment = modelEnvironment(r.merged.model, environment, open); });
  timed(r, "object classification", [&] { classifyObjects(r, params); });
  r.map = mapDocument(r, params, config, session_name);
  return r;
}

void writeMapOutputs(const std::string& out_dir, const MapResult& r, const MapParams& params) {
  requireValidMap(r.map, "semantic_map.json");
  DirectoryReplacement out(out_dir);
  writeFileAtomically(out.file("semantic_map.json"), [&](std::ostream& o) { o << r.map.dump(2) << '\n'; });
  const PointLabels labels = labelPoints(r);
  writeCloud(out.file("model.pcd"), r.merged.model, {{"label", labels.label}, {"instance", labels.instance}});
  const nlohmann::json poses = {{"format", "kitchenmap-poses/1"}, {"frame", r.map["frame"]}, {"scans", r.map["scans"]}};
  writeFileAtomically(out.file("poses.json"), [&](std::ostream& o) { o << poses.dump(2) << '\n'; });
  std::vector<bool> floor(labels.label.size());
  for (std::size_t i = 0; i < floor.size(); ++i) floor[i] = labels.label[i] == kFloor;
  writeObstacleOctomap(out.file("obstacles.bt"), r.merged.model.cloud, floor, params.obstacle_resolution);
  writeFileAtomically(out.file("kitchen.urdf"), [&](std::ostream& o) { o << kitchenUrdf(r.map); });
  writeFileAtomically(out.file("plan.svg"), [&](std::ostream& o) { o << planSvg(r.map); });
  writeFileAtomically(out.file("plan.png"), [&](std::ostream& o) { o << planPng(r.map); });
  writeFileAtomically(out.file("report.md"), [&](std::ostream& o) { o << reportOf(r); });
  writeMeshes(out.file("meshes"), r, params);
  out.commit();
}

}  // namespace kitchenmap
