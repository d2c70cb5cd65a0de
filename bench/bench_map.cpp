// The end-to-end job (`kitchenmap map`) on simulated sessions of growing size: time, peak memory
// and the scores of `kitchenmap evaluate`.
//
// Usage: kUsage below, which --help prints.
//
// Each session: the procedural kitchen of seed 1 seen by the RGB-D camera (448 x 336, about 150k
// points a scan) from N poses along the row. Each size runs in a child process so that its peak
// memory (maximum resident set) is its own; the default classifier of data/ labels the objects.
// --mesh-dir: DIR/<class>/ meshes stand in for half of the simulator's objects (procedural
// kitchenware otherwise); --seed: another kitchen; --open 1: the same path again with
// fronts 0 and 2 opened (state `open`), so that the map tells how they move.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench/timing.h"
#include "bench/usage.h"
#include "semantic_map/map_job.h"
#include "simulation/evaluate.h"
#include "simulation/simulated_session.h"

namespace {
constexpr const char* kUsage =
    "build/bench/bench_map [--scans 4,8,16,32] [--columns 448] [--rows 336] [--hide-poses 0|1] [--threads 2]\n"
    "                      [--mesh-dir DIR] [--seed N] [--open 0|1]\n";

using namespace kitchenmap;
namespace fs = std::filesystem;

struct Options {
  std::vector<int> sizes = {4, 8, 16, 32};
  int columns = 448, rows = 336, threads = 2;
  bool hide_poses = false, open = false;
  std::string mesh_dir;
  unsigned seed = 1;
};

void runOne(int views, const Options& o, const std::string& dir) {
  const int columns = o.columns, rows = o.rows, threads = o.threads;
  const bool hide_poses = o.hide_poses;
  sim::SimulationParams sim;
  sim.kitchen.mesh_dir = o.mesh_dir;
  sim.kitchen.seed = sim.seed = o.seed;
  sim.sensor.columns = columns;
  sim.sensor.rows = rows;
  sim.views = views;
  sim.hide_poses = hide_poses;
  if (o.open) sim.kitchen.open_fronts = {0, 2};
  const sim::SimulationSummary simulated = sim::simulateSession(sim, dir);
  MapParams params;
  params.threads = threads;
  params.object_model = KITCHENMAP_DATA_DIR "/object_model.json";
  MapResult r;
  const double seconds = bench::secondsOf([&] { r = buildMap(readSession(dir), params, nlohmann::json::object(), dir); });
  const nlohmann::json truth = nlohmann::json::parse(std::ifstream(dir + "/ground_truth.json"));
  const nlohmann::json s = sim::evaluateMap(truth, r.map, "map");
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto figure = [&](const char* key) { return s[key].is_number() ? s[key].get<double>() : 0.0; };
  double worst_translation = 0;
  for (const auto& scan : s["scans"])
    if (scan.contains("translation_mm") && scan["translation_mm"].is_number())
      worst_translation = std::max(worst_translation, scan["translation_mm"].get<double>());
  std::printf("  %2d scans %7.0fk points/scan  %6.1f s (%.2f s/scan)  peak %5.0f MB  left out %zu  worst scan %.0f mm  "
              "fronts recall %.2f precision %.2f  opened %.0f (articulation %.2f)  tables %.2f (height error %.1f mm)  "
              "objects recall %.2f precision %.2f class %.2f  obstacles recall %.2f precision %.2f\n",
              int(simulated.views), double(simulated.points) / double(simulated.views) / 1000, seconds,
              seconds / double(simulated.views), usage.ru_maxrss / 1024.0, r.left_out.size(),
              worst_translation, figure("front_recall"), figure("front_precision"), figure("opened_matched"),
              figure("opened_articulation_accuracy"), figure("table_recall"), 1000 * figure("table_height_error"),
              figure("object_recall"), figure("object_precision"), figure("object_class_accuracy"), figure("obstacle_recall"), figure("obstacle_precision"));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (kitchenmap::bench::printedUsage(argc, argv, kUsage)) return 0;
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--columns")) o.columns = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--rows")) o.rows = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) o.threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--hide-poses")) o.hide_poses = std::atoi(argv[i + 1]) != 0;
    if (!std::strcmp(argv[i], "--open")) o.open = std::atoi(argv[i + 1]) != 0;
    if (!std::strcmp(argv[i], "--mesh-dir")) o.mesh_dir = argv[i + 1];
    if (!std::strcmp(argv[i], "--seed")) o.seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--scans")) {
      o.sizes.clear();
      std::istringstream list(argv[i + 1]);
      for (std::string item; std::getline(list, item, ',');) o.sizes.push_back(std::atoi(item.c_str()));
    }
  }
  std::printf("kitchenmap map on simulated sessions (%dx%d camera, poses %s, kitchen seed %u%s%s%s), %d threads\n", o.columns,
              o.rows, o.hide_poses ? "hidden" : "known", o.seed, o.mesh_dir.empty() ? "" : ", objects also from ", o.mesh_dir.c_str(),
              o.open ? ", closed and open states" : "", o.threads);
  std::fflush(stdout);
  for (int views : o.sizes) {
    const std::string dir = (fs::temp_directory_path() / ("kitchenmap_bench_map_" + std::to_string(views))).string();
    const pid_t child = fork();
    if (child == 0) {
      runOne(views, o, dir);
      _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::printf("  %2d scans: the run failed\n", views);
    fs::remove_all(dir);
  }
  return 0;
}
