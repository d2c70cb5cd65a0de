#pragma once
// What every kitchenmap subcommand shares: the common options, and how a subcommand hands its
// work to main() so that errors become one line and an exit code in one place.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

namespace kitchenmap::app {

// Exit codes of formats.md section 3.
enum ExitCode { kSuccess = 0, kInternalError = 1, kBadInput = 2, kNotSucceeded = 3 };

struct CommonOptions {
  bool quiet = false;         // no progress on stderr
  unsigned seed = 1;          // for every random choice
  int threads = 0;            // 0: all hardware threads
  bool print_config = false;  // print the effective options and exit
};

// A subcommand's work, run by main() after parsing; returns the exit code.
using Run = std::function<int()>;

// Adds --quiet, --seed, --threads and --print-config to `sub` (--config is the root app's).
void addCommonOptions(CLI::App& sub, CommonOptions& options);

// When `sub` is chosen, sets `run` to `body`, or to printing the effective config when
// --print-config was given. `options` must outlive the run.
void onChosen(CLI::App& sub, const CommonOptions& options, Run& run, Run body);

// The effective options of `sub` (config file, then command line, then defaults) as the JSON
// object that --print-config prints under the subcommand's name; run-only flags left out.
nlohmann::json effectiveOptions(const CLI::App& sub);

// Prints a command's figures: one JSON object with --json, else a "key: value" line each.
void printFigures(const nlohmann::json& figures, bool json);

// A 4x4 matrix as a nested row-major list.
nlohmann::json matrixJson(const Eigen::Matrix4d& m);

// "x,y,z" -> vector; InputError naming `option` otherwise.
Eigen::Vector3f parseVector3(const std::string& text, const std::string& option);

// Each adds one subcommand; `run` is set when that subcommand is chosen.
void addInfoCommand(CLI::App& app, Run& run);
void addFilterCommand(CLI::App& app, Run& run);
void addNormalsCommand(CLI::App& app, Run& run);
void addFeaturesCommand(CLI::App& app, Run& run);
void addReduceCommand(CLI::App& app, Run& run);
void addAlignPcaCommand(CLI::App& app, Run& run);
void addAcquireCommand(CLI::App& app, Run& run);
void addResampleCommand(CLI::App& app, Run& run);
void addRegisterCommand(CLI::App& app, Run& run);
void addMergeCommand(CLI::App& app, Run& run);
void addSimulateCommand(CLI::App& app, Run& run);
void addEvaluateCommand(CLI::App& app, Run& run);
void addSegmentCommand(CLI::App& app, Run& run);
void addMakeMeshesCommand(CLI::App& app, Run& run);
void addTrainCommand(CLI::App& app, Run& run);
void addClassifyCommand(CLI::App& app, Run& run);
void addSameObjectCommand(CLI::App& app, Run& run);
void addMapCommand(CLI::App& app, Run& run);

// The embedded demo session shipped in data/.
std::string defaultSessionDirectory();
// The default object classifier shipped in data/ (scripts/make-default-model.sh).
std::string defaultObjectModel();

}  // namespace kitchenmap::app
