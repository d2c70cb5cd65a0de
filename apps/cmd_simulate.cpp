// simulate: a procedural kitchen scanned along a path, as a session with ground truth;
// evaluate: a map scored against such a ground truth.
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/errors.h"
#include "core/json_file.h"
#include "simulation/evaluate.h"
#include "simulation/simulated_session.h"

namespace kitchenmap::app {
namespace {

struct SimulateOptions {
  std::string out, open;
  bool laser = false, no_color = false, json = false;
  int columns = 0, rows = 0;
  sim::SimulationParams sim;
  CommonOptions common;
};

std::vector<int> parseIndices(const std::string& text) {
  std::vector<int> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 0) throw InputError("--open", "expected front indices like 0,3,5, got '" + text + "'");
    out.push_back(int(v));
  }
  return out;
}

}  // namespace

void addSimulateCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<SimulateOptions>();
  sim::SimulationParams& p = o->sim;
  CLI::App* sub = app.add_subcommand("simulate", "A simulated kitchen session (scans, labels, session.json) plus ground_truth.json");
  sub->add_option("-o,--out", o->out, "Session directory to write")->required();
  sub->add_option("--views", p.views, "Sensor poses on the path (3-32)")->capture_default_str()->check(CLI::Range(1, 64));
  sub->add_flag("--hide-poses", p.hide_poses, "Write sensor_pose null (poses unknown to the mapper)");
  sub->add_flag("--laser", o->laser, "A tilting laser (colourless, 100 x 120 degrees) instead of the RGB-D camera");
  sub->add_flag("--no-color", o->no_color, "Colourless points");
  sub->add_option("--columns", o->columns, "Rays per row (camera default 640, laser 500)");
  sub->add_option("--rows", o->rows, "Rows of rays (camera default 480, laser 600)");
  sub->add_option("--open", o->open, "Fronts to open in a second pass (indices, e.g. 0,3): scans of state open");
  sub->add_option("--units", p.kitchen.base_units, "Base cabinet units in the row")->capture_default_str()->check(CLI::Range(1, 12));
  sub->add_option("--objects", p.kitchen.objects, "Objects on the table and counter (0-8)")->capture_default_str()->check(CLI::Range(0, 8));
  sub->add_option("--chairs", p.kitchen.chairs, "Chairs by the table")->capture_default_str()->check(CLI::Range(0, 2));
  sub->add_option("--mesh-dir", p.kitchen.mesh_dir, "Directory of <class>/*.obj meshes to place as objects too");
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    sim::SimulationParams& p = o->sim;
    if (o->laser) p.sensor = sim::laserSensor();
    if (o->no_color) p.sensor.color = false;
    if (o->columns > 0) p.sensor.columns = o->columns;
    if (o->rows > 0) p.sensor.rows = o->rows;
    if (!o->open.empty()) p.kitchen.open_fronts = parseIndices(o->open);
    p.seed = o->common.seed;
    p.kitchen.seed = o->common.seed;
    const sim::SimulationSummary s = sim::simulateSession(p, o->out);
    printFigures({{"views", s.views}, {"points", s.points}, {"seconds", s.seconds}, {"seconds_per_view", s.seconds_per_view}},
                 o->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app

namespace kitchenmap::app {

void addEvaluateCommand(CLI::App& app, Run& run) {
  struct EvaluateOptions {
    std::string truth, map;
    bool json = false;
    CommonOptions common;
  };
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* sub = app.add_subcommand("evaluate", "Scores a semantic map or segments.json against a simulator ground truth");
  sub->add_option("GROUND_TRUTH", o->truth, "ground_truth.json written by simulate")->required();
  sub->add_option("MAP", o->map, "semantic_map.json or segments.json")->required();
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    const nlohmann::json truth = readJsonObject(o->truth);
    if (truth.value("format", "") != "kitchenmap-ground-truth/1")
      throw InputError(o->truth, "not a kitchenmap ground truth (format kitchenmap-ground-truth/1)");
    printFigures(sim::evaluateMap(truth, readJsonObject(o->map), o->map), o->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
