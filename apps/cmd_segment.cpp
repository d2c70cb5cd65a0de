// segment: environment modelling on one registered cloud (formats.md section 3): support
// surfaces and the objects on them, as OUT/segments.json and OUT/labels.pcd.
#include <chrono>
#include <ctime>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/normals.h"
#include "core/pose_json.h"
#include "segmentation/tabletop_objects.h"

namespace kitchenmap::app {
namespace {

struct SegmentOptions {
  std::string cloud, out, up;
  bool tabletop = false, json = false;
  SupportParams support;
  ObjectParams objects;
  CommonOptions common;
};

nlohmann::json surfaceJson(const SupportSurface& s, const std::string& id, const char* cls) {
  nlohmann::json polygon = nlohmann::json::array();
  for (const auto& p : s.polygon) polygon.push_back(vectorToJson(p));
  return {{"id", id}, {"class", cls}, {"kind", std::string(cls) == "table" ? "table" : "shelf"}, {"height", s.height},
          {"polygon", polygon}, {"plane", {s.plane[0], s.plane[1], s.plane[2], s.plane[3]}}, {"area", s.area}};
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

// 0 other, 1 a supporting surface, k >= 2 the object objects[k - 2] (formats.md section 3).
std::vector<std::int32_t> pointLabels(const CloudData& data, const std::vector<SupportSurface>& tables,
                                      const std::vector<ObjectCandidate>& objects) {
  std::vector<std::int32_t> labels(data.size(), 0);
  for (const SupportSurface& t : tables)
    for (std::uint32_t i : t.points) labels[i] = 1;
  for (std::size_t k = 0; k < objects.size(); ++k)
    for (std::uint32_t i : objects[k].points) labels[i] = std::int32_t(k + 2);
  return labels;
}

nlohmann::json objectJson(const ObjectCandidate& c, std::size_t k, const std::vector<SupportSurface>& tables) {
  // Its pose: origin at the centre of its base, on the table's plane.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d up = tables[c.surface].plane.head<3>();
  pose.translation() = c.centroid - up * (up.dot(c.centroid) + tables[c.surface].plane[3]);
  return {{"id", "o" + std::to_string(k)}, {"class", "unknown"}, {"confidence", 0.0},
          {"ranking", nlohmann::json::array()}, {"centroid", vectorToJson(c.centroid)},
          {"bbox", {{"min", vectorToJson(c.bbox.min())}, {"max", vectorToJson(c.bbox.max())}}}, {"pose", poseToJson(pose)},
          {"on", "f" + std::to_string(c.surface)}, {"points", c.points.size()}};
}

// A complete formats.md section-2 document with one region.
nlohmann::json segmentsDocument(const CloudData& data, const std::vector<SupportSurface>& tables,
                                const std::vector<ObjectCandidate>& objects, const std::optional<Eigen::Vector4d>& ground,
                                const SegmentOptions& o) {
  nlohmann::json furniture = nlohmann::json::array(), object_list = nlohmann::json::array(), ids = nlohmann::json::array(),
                 object_ids = nlohmann::json::array();
  for (std::size_t t = 0; t < tables.size(); ++t) {
    furniture.push_back(surfaceJson(tables[t], "f" + std::to_string(t), "table"));
    ids.push_back("f" + std::to_string(t));
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    object_list.push_back(objectJson(objects[k], k, tables));
    object_ids.push_back("o" + std::to_string(k));
  }
  Eigen::AlignedBox3d bounds;
  for (const Point& p : data.cloud) bounds.extend(p.getVector3fMap().cast<double>());
  const SupportParams& sp = o.support;
  return {{"format", "kitchenmap-semantic-map/1"}, {"units", "m"}, {"frame", "world"},
          {"provenance", {{"version", "0.1.0"}, {"created", utcNow()}, {"seed", o.common.seed}, {"session", o.cloud},
                          {"config", {{"tabletop", o.tabletop}, {"up", vectorToJson(sp.up)}, {"min_table_height", sp.min_table_height},
                                      {"max_table_height", sp.max_table_height}, {"min_area", sp.min_area}}}}},
          {"ground_plane", ground ? nlohmann::json({(*ground)[0], (*ground)[1], (*ground)[2], (*ground)[3]}) : nlohmann::json(nullptr)},
          {"scans", nlohmann::json::array()},
          {"regions", {{{"id", "r0"}, {"class", "kitchen"}, {"bbox", {{"min", vectorToJson(bounds.min())}, {"max", vectorToJson(bounds.max())}}},
                        {"gateways", nlohmann::json::array()}, {"furniture", ids}, {"objects", object_ids}}}},
          {"gateways", nlohmann::json::array()},
          {"furniture", furniture},
          {"objects", object_list}};
}

}  // namespace

void addSegmentCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<SegmentOptions>();
  CLI::App* sub = app.add_subcommand("segment", "Environment modelling on one cloud: tables and the objects on them (OUT/segments.json, OUT/labels.pcd)");
  sub->add_option("CLOUD", o->cloud, "A registered cloud")->required();
  sub->add_option("-o,--out", o->out, "Output directory")->required();
  sub->add_flag("--tabletop", o->tabletop, "A table-top view: up is the normal of the dominant plane, which is the table");
  sub->add_option("--up", o->up, "Up direction X,Y,Z (default 0,0,1)");
  sub->add_option("--min-table-height", o->support.min_table_height, "Tables: lowest top above the ground (m)")->capture_default_str();
  sub->add_option("--max-table-height", o->support.max_table_height, "Tables: highest top above the ground (m)")->capture_default_str();
  sub->add_option("--min-area", o->support.min_area, "Smallest horizontal surface kept (square metres)")->capture_default_str();
  sub->add_option("--plane-distance", o->support.inlier_distance, "WRANSAC band of a plane (m)")->capture_default_str();
  sub->add_option("--cluster-distance", o->objects.cluster_distance, "Object points closer than this cluster together (m)")->capture_default_str();
  sub->add_option("--max-object-height", o->objects.max_height, "Highest object point above its table (m)")->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    CloudData data = readCloud(o->cloud);
    if (!data.fields.normals) {
      NormalParams n;
      n.threads = o->common.threads;
      estimateNormals(data.cloud, n);
    }
    SupportParams& sp = o->support;
    sp.seed = o->common.seed;
    if (!o->up.empty()) sp.up = parseVector3(o->up, "--up").cast<double>().normalized();
    if (o->tabletop) sp.up = dominantPlaneNormal(data.cloud, o->common.seed);
    std::vector<SupportSurface> tables;
    std::optional<Eigen::Vector4d> ground;
    if (o->tabletop) {
      std::vector<SupportSurface> pieces = findHorizontalPieces(data.cloud, sp);
      if (!pieces.empty()) tables.push_back(pieces.front());
    } else {
      SupportScene scene = findSupportSurfaces(data.cloud, sp);
      tables = scene.tables;
      ground = scene.ground;
    }
    const std::vector<ObjectCandidate> objects = findObjectsOn(data.cloud, tables, o->objects, o->common.threads);
    const nlohmann::json doc = segmentsDocument(data, tables, objects, ground, *o);
    ensureDirectory(o->out);
    writeCloud(o->out + "/labels.pcd", inFileLayout(data), {{"label", inFileLayout(data, pointLabels(data, tables, objects), 0)}});
    writeFileAtomically(o->out + "/segments.json", [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
    nlohmann::json figures = {{"tables", tables.size()}, {"objects", objects.size()}};
    if (!tables.empty()) figures["table_height"] = tables.front().height;
    printFigures(figures, o->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
