// kitchenmap: turns recorded 3D scans of a kitchen into a semantic object map.
// This file only dispatches subcommands and turns errors into one line and an exit code.
#include <cstdio>
#include <exception>
#include <new>

#include "apps/command.h"
#include "apps/json_config.h"
#include "core/errors.h"

int main(int argc, char** argv) {
  using namespace kitchenmap;
  CLI::App app{"kitchenmap: semantic object maps of kitchens from 3D scans", "kitchenmap"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "kitchenmap " KITCHENMAP_VERSION);
  // One config file for all subcommands: a JSON object per subcommand ({"filter": {"k": 30}}) or a
  // TOML/INI section ([filter] k = 30). Fallthrough lets `kitchenmap filter --config FILE` reach
  // the root app's --config.
  app.set_config("--config", "", "Read option values from a JSON or TOML/INI file, one object or [section] per subcommand");
  app.config_formatter(std::make_shared<app::JsonOrTomlConfig>());
  app.fallthrough();
  app::Run run;
  app::addInfoCommand(app, run);
  app::addFilterCommand(app, run);
  app::addNormalsCommand(app, run);
  app::addFeaturesCommand(app, run);
  app::addReduceCommand(app, run);
  app::addAlignPcaCommand(app, run);
  app::addAcquireCommand(app, run);
  app::addRegisterCommand(app, run);
  app::addMergeCommand(app, run);
  app::addSimulateCommand(app, run);
  app::addEvaluateCommand(app, run);
  app::addSegmentCommand(app, run);
  app::addResampleCommand(app, run);
  app::addMakeMeshesCommand(app, run);
  app::addTrainCommand(app, run);
  app::addClassifyCommand(app, run);
  app::addSameObjectCommand(app, run);
  app::addMapCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app::kSuccess;
  } catch (const CLI::ConfigError& e) {
    std::fprintf(stderr, "kitchenmap: %s: %s\n", app.get_config_ptr()->as<std::string>().c_str(), e.what());
    return app::kBadInput;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "kitchenmap: %s (see --help)\n", e.what());
    return app::kBadInput;
  }
  try {
    return run ? run() : app::kSuccess;
  } catch (const InputError& e) {
    std::fprintf(stderr, "kitchenmap: %s\n", e.what());
    return app::kBadInput;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "kitchenmap: %s\n", e.what());
    return app::kBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "kitchenmap: out of memory\n");
    return app::kInternalError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kitchenmap: internal error: %s\n", e.what());
    return app::kInternalError;
  }
}
