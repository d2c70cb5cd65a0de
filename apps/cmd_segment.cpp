// segment: environment modelling on one registered cloud (formats.md section 3): tables, fronts
// and how they open, and the objects on the tables, as OUT/segments.json and OUT/labels.pcd.
#include <algorithm>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/environment_options.h"
#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/normals.h"
#include "semantic_map/map_document.h"
#include "semantic_map/map_reader.h"

namespace kitchenmap::app {
namespace {

struct SegmentOptions {
  std::string cloud, open_cloud, out, up;
  bool json = false;
  EnvironmentParams environment;
  CommonOptions common;
};

// 0 other, 1 a supporting surface, k >= 2 the object objects[k - 2] (formats.md section 3).
std::vector<std::int32_t> pointLabels(const CloudData& data, const EnvironmentModel& m) {
  std::vector<std::int32_t> labels(data.size(), 0);
  for (const SupportSurface& t : m.tables)
    for (std::uint32_t i : t.points) labels[i] = 1;
  for (std::size_t k = 0; k < m.objects.size(); ++k)
    for (std::uint32_t i : m.objects[k].points) labels[i] = std::int32_t(k + 2);
  return labels;
}

CloudData withNormals(const std::string& file, int threads) {
  CloudData data = readCloud(file);
  if (!data.fields.normals) {
    NormalParams n;
    n.threads = threads;
    estimateNormals(data.cloud, n);
  }
  return data;
}

}  // namespace

void addSegmentCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<SegmentOptions>();
  EnvironmentParams& e = o->environment;
  CLI::App* sub = app.add_subcommand("segment", "Environment modelling on one cloud: tables, cupboard and drawer fronts, objects on the tables (OUT/segments.json, OUT/labels.pcd)");
  sub->add_option("CLOUD", o->cloud, "A registered cloud")->required();
  sub->add_option("-o,--out", o->out, "Output directory")->required();
  sub->add_option("--open", o->open_cloud, "The same place with fronts opened, registered to CLOUD: tells how the fronts move");
  sub->add_flag("--tabletop", e.tabletop, "A table-top view: up is the normal of the dominant plane, which is the table");
  sub->add_option("--up", o->up, "Up direction X,Y,Z (default 0,0,1)");
  addEnvironmentOptions(*sub, e);
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o, sub] {
    const CloudData data = withNormals(o->cloud, o->common.threads);
    EnvironmentParams& e = o->environment;
    e.seed = o->common.seed;
    e.threads = o->common.threads;
    if (!o->up.empty()) e.support.up = parseVector3(o->up, "--up").cast<double>().normalized();
    std::optional<CloudData> open;
    if (!o->open_cloud.empty()) open = readCloud(o->open_cloud);
    const EnvironmentModel m = modelEnvironment(data, e, open ? &*open : nullptr);
    const nlohmann::json doc = environmentDocument(m, {o->cloud, o->common.seed, effectiveOptions(*sub)});
    requireValidMap(doc, "segments.json");
    ensureDirectory(o->out);
    writeCloud(o->out + "/labels.pcd", inFileLayout(data), {{"label", inFileLayout(data, pointLabels(data, m), 0)}});
    writeFileAtomically(o->out + "/segments.json", [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
    const auto opened = std::count_if(m.articulations.begin(), m.articulations.end(), [](const Articulation& a) { return a.observed; });
    nlohmann::json figures = {{"tables", m.tables.size()}, {"fronts", m.fronts.size()}, {"opened", opened}, {"objects", m.objects.size()}};
    if (!m.tables.empty()) figures["table_height"] = m.tables.front().height;
    printFigures(figures, o->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
