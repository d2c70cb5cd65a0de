#include "apps/command.h"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/progress.h"

#ifndef KITCHENMAP_DATA_DIR
#error "KITCHENMAP_DATA_DIR must name the project's data/ directory"
#endif

namespace kitchenmap::app {

void addCommonOptions(CLI::App& sub, CommonOptions& o) {
  sub.add_flag("--quiet,-q", o.quiet, "No progress output on stderr");
  sub.add_option("--seed", o.seed, "Seed of every random choice (results are the same for the same seed)")
      ->capture_default_str();
  sub.add_option("--threads", o.threads, "Worker threads (0: all hardware threads)")->capture_default_str();
  sub.add_flag("--print-config", o.print_config, "Print the effective options as a JSON config file and exit");
  sub.footer("Options may also come from --config FILE (JSON: this command's object is \"" + sub.get_name() +
             "\"; or TOML/INI: its section is [" + sub.get_name() + "]).");
  sub.parse_complete_callback([&o] { setProgressEnabled(!o.quiet); });
}

void onChosen(CLI::App& sub, const CommonOptions& options, Run& run, Run body) {
  sub.callback([&sub, &options, &run, body] {
    if (!options.print_config) {
      run = body;
      return;
    }
    run = [&sub] {
      // The chosen subcommand's object, in the form --config reads back.
      std::printf("%s\n", nlohmann::json({{sub.get_name(), effectiveOptions(sub)}}).dump(2).c_str());
      return static_cast<int>(kSuccess);
    };
  });
}

nlohmann::json effectiveOptions(const CLI::App& sub) {
  // The root app writes every subcommand's options (CLI11 decides which are configurable).
  nlohmann::json all = nlohmann::json::parse(sub.get_parent()->config_to_str(true, false));
  nlohmann::json mine = all.value(sub.get_name(), nlohmann::json::object());
  for (const char* flag : {"print-config", "quiet"}) mine.erase(flag);
  return mine;
}

void printFigures(const nlohmann::json& figures, bool json) {
  if (json) {
    std::printf("%s\n", figures.dump().c_str());
    return;
  }
  for (const auto& [key, value] : figures.items()) std::printf("%s: %s\n", key.c_str(), value.dump().c_str());
}

nlohmann::json matrixJson(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Eigen::Vector3f parseVector3(const std::string& text, const std::string& option) {
  std::istringstream in(text);
  Eigen::Vector3f v;
  char c1 = 0, c2 = 0;
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof())
    throw InputError(option, "expected three numbers as X,Y,Z, got '" + text + "'");
  return v;
}

std::string defaultSessionDirectory() { return std::string(KITCHENMAP_DATA_DIR) + "/demo_session"; }
std::string defaultObjectModel() { return std::string(KITCHENMAP_DATA_DIR) + "/object_model.json"; }

}  // namespace kitchenmap::app
