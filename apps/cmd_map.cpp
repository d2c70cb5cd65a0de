// map: the whole pipeline on a recorded session (formats.md section 3), or on the embedded demo
// session when SESSION is omitted.
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/environment_options.h"
#include "apps/registration_options.h"
#include "semantic_map/map_job.h"

namespace kitchenmap::app {
namespace {

struct MapOptions {
  std::string session, out;
  bool json = false, no_classify = false;
  MapParams map;
  CommonOptions common;
};

void printTimings(const MapResult& r) {
  std::fprintf(stderr, "%-26s %8s\n", "stage", "seconds");
  for (const auto& [stage, s] : r.timings) std::fprintf(stderr, "%-26s %8.2f\n", stage.c_str(), s);
}

}  // namespace

void addMapCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<MapOptions>();
  o->map.object_model = defaultObjectModel();
  CLI::App* sub = app.add_subcommand("map", "The whole pipeline: a session (default: the embedded demo session) to a semantic map in OUT/");
  sub->add_option("SESSION", o->session, "Session directory (default: the demo session in data/)");
  sub->add_option("-o,--out", o->out, "Output directory (replaced as a whole when the run succeeds)")->required();
  sub->add_option("--model", o->map.object_model, "Object classifier model file (from train)")->capture_default_str();
  sub->add_flag("--no-classify", o->no_classify, "Leave the objects' class unknown");
  sub->add_option("--obstacle-resolution", o->map.obstacle_resolution, "OctoMap leaf size in metres")->capture_default_str();
  sub->add_option("--model-resample-step", o->map.model_resample_step, "RMLS resampling of the fused models at this step before environment modelling (m; 0: off)")->capture_default_str();
  sub->add_option("--object-resample-step", o->map.object_resample_step, "RMLS resampling of each object's points before meshing (m; 0: off)")->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addMergeOptions(*sub, o->map.merge);
  addEnvironmentOptions(*sub, o->map.environment);
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o, sub] {
    const std::string session_dir = o->session.empty() ? defaultSessionDirectory() : o->session;
    if (o->no_classify) o->map.object_model.clear();
    o->map.seed = o->common.seed;
    o->map.threads = o->common.threads;
    const Session session = readSession(session_dir);
    const MapResult r = buildMap(session, o->map, effectiveOptions(*sub), session_dir);
    writeMapOutputs(o->out, r, o->map);
    if (!o->common.quiet) {
      for (const std::string& l : r.left_out) std::fprintf(stderr, "kitchenmap: %s, left out of the map\n", l.c_str());
      printTimings(r);
    }
    std::size_t fronts = 0;
    for (const auto& f : r.map["furniture"]) fronts += f.contains("front");
    nlohmann::json timings = nlohmann::json::object();
    for (const auto& [stage, s] : r.timings) timings[stage] = s;
    printFigures({{"out", o->out}, {"scans", r.merged.scans.size()}, {"left_out", r.left_out.size()}, {"fronts", fronts},
                  {"tables", r.environment.tables.size()}, {"objects", r.environment.objects.size()}, {"frame", r.map["frame"]},
                  {"seconds", timings}},
                 o->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
