// Environment modelling on simulated kitchens, scored against their ground truth, and the plane
// fit beside PCL's SACSegmentation on the same models.
//
// Usage: kUsage below, which --help prints.
//
// Seed k: a tilting laser when k is odd, else the 640x480 RGB-D camera (colourless when k is a
// multiple of 4); 3-6 base units; fronts 0 and 2 opened in a second pass. Each session is fused at
// its true poses (merge --trust-poses), modelled (segment --open), and scored by the simulator's
// scorer (kitchenmap evaluate). The plane fits: one plane in the whole model, WRANSAC (unit
// weights) against pcl::SACSegmentation (RANSAC), both with a 1.5 cm band, 99% confidence and at
// most 1000 iterations.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "bench/timing.h"
#include "bench/usage.h"
#include "core/atomic_file.h"
#include "core/random.h"
#include "core/session.h"
#include "core/weighted_ransac.h"
#include "registration/merge.h"
#include "semantic_map/map_document.h"
#include "simulation/evaluate.h"
#include "simulation/simulated_session.h"

namespace {
constexpr const char* kUsage =
    "build/bench/bench_segmentation [--seeds 20] [--seed-list 3,5,...] [--views 8] [--threads 2] [--keep DIR]\n"
    "  --seed-list: only these seeds (instead of 1..--seeds)\n"
    "  --keep DIR: keep each seed's session, segments.json and scores.json in DIR/SEED\n";

using namespace kitchenmap;
namespace fs = std::filesystem;

struct Totals {
  double seen = 0, matched_seen = 0, matched = 0, mapped = 0, classes_right = 0, opened = 0, opened_right = 0;
  double corner_sum = 0, table_error_sum = 0, seeds = 0;
  double obstacles_seen = 0, obstacles_found = 0, obstacles_mapped = 0, obstacles_right = 0;
  void add(const nlohmann::json& s) {
    const double matched_here = s["fronts_matched"].get<double>();
    seen += s["fronts_seen"].get<double>();
    matched_seen += s["front_recall"].get<double>() * s["fronts_seen"].get<double>();
    matched += matched_here;
    mapped += s["fronts_mapped"].get<double>();
    classes_right += s["door_drawer_accuracy"].get<double>() * matched_here;
    opened += s["opened_matched"].get<double>();
    opened_right += s["opened_articulation_accuracy"].get<double>() * s["opened_matched"].get<double>();
    if (!s["corner_error"].is_null()) corner_sum += s["corner_error"].get<double>() * matched_here;
    table_error_sum += s.value("table_height_error", 0.0);
    obstacles_seen += s["obstacles_seen"].get<double>();
    obstacles_found += s["obstacle_recall"].get<double>() * s["obstacles_seen"].get<double>();
    obstacles_mapped += s["obstacles_mapped"].get<double>();
    obstacles_right += s["obstacle_precision"].get<double>() * s["obstacles_mapped"].get<double>();
    seeds += 1;
  }
  void print(const char* label) const {
    std::printf("  %-8s seeds %2.0f  front recall %.3f (%3.0f/%3.0f seen)  precision %.3f (%3.0f/%3.0f)  corner error %.1f cm  "
                "door/drawer %.3f  opened fronts' articulation %.3f (%2.0f)  table height error %.1f mm  "
                "obstacle recall %.3f (%2.0f/%2.0f) precision %.3f (%2.0f/%2.0f)\n",
                label, seeds, matched_seen / std::max(1.0, seen), matched_seen, seen, matched / std::max(1.0, mapped), matched,
                mapped, 100 * corner_sum / std::max(1.0, matched), classes_right / std::max(1.0, matched),
                opened_right / std::max(1.0, opened), opened, 1000 * table_error_sum / std::max(1.0, seeds),
                obstacles_found / std::max(1.0, obstacles_seen), obstacles_found, obstacles_seen,
                obstacles_right / std::max(1.0, obstacles_mapped), obstacles_right, obstacles_mapped);
  }
};

sim::SimulationParams sessionFor(std::uint64_t seed, int views) {
  sim::SimulationParams p;
  if (seed % 2 == 1) p.sensor = sim::laserSensor();
  if (seed % 4 == 0) p.sensor.color = false;
  p.views = views;
  p.seed = p.kitchen.seed = seed;
  p.kitchen.base_units = 3 + int(seed % 4);
  p.kitchen.open_fronts = {0, 2};
  return p;
}

// "3,5,7" -> {3, 5, 7}; empty where an item is no positive whole number.
std::vector<std::uint64_t> seedList(const std::string& text) {
  std::vector<std::uint64_t> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos) return {};
    out.push_back(std::strtoull(item.c_str(), nullptr, 10));
  }
  return out;
}

// One plane in the whole model: ours against PCL's, time and inliers.
void comparePlaneFits(const Cloud& cloud, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> xyz;
  for (const Point& p : cloud) xyz.push_back(p.getVector3fMap().cast<double>());
  const std::vector<double> weights(xyz.size(), 1.0);
  WeightedRansacParams ours_params;
  ours_params.inlier_distance = 0.015;
  ours_params.max_iterations = 1000;
  WeightedPlaneFit ours;
  pcl::SACSegmentation<Point> theirs;
  theirs.setModelType(pcl::SACMODEL_PLANE);
  theirs.setMethodType(pcl::SAC_RANSAC);
  theirs.setDistanceThreshold(0.015);
  theirs.setMaxIterations(1000);
  theirs.setProbability(0.99);
  theirs.setOptimizeCoefficients(true);
  const Cloud::ConstPtr shared(new Cloud(cloud));
  theirs.setInputCloud(shared);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  const auto [ours_s, theirs_s] = bench::fastestAlternating(
      3,
      [&] {
        Random random(seed, 0);
        ours = fitPlaneWeightedRansac(xyz.data(), weights.data(), xyz.size(), ours_params, random);
      },
      [&] { theirs.segment(inliers, coefficients); });
  std::printf("    plane fit on %zu points: WRANSAC %.3f s (%zu inliers, %d iterations), PCL SACSegmentation %.3f s (%zu inliers): "
              "time ratio %.2f\n", cloud.size(), ours_s, ours.inliers.size(), ours.iterations, theirs_s, inliers.indices.size(),
              ours_s / theirs_s);
}

// Simulates, merges, models and scores each seed's kitchen, prints a line for each and the totals;
// keeps their files under `keep` (else a temporary directory, removed).
int runSeeds(const std::vector<std::uint64_t>& seed_list, int views, int threads, const std::string& keep) {
  const std::string root = keep.empty() ? (fs::temp_directory_path() / "kitchenmap_bench_segmentation").string() : keep;
  std::printf("environment modelling on %zu simulated kitchens (%d views per state, true poses), %d threads\n", seed_list.size(),
              views, threads);
  std::map<std::string, Totals> totals;
  for (const std::uint64_t seed : seed_list) {
    const sim::SimulationParams p = sessionFor(seed, views);
    const std::string dir = root + "/" + std::to_string(seed);
    sim::simulateSession(p, dir);
    MergeParams merge;
    merge.trust_poses = true;
    merge.registration.threads = threads;
    const MergeResult merged = mergeSession(readSession(dir), merge);
    EnvironmentParams params;
    params.seed = seed;
    params.threads = threads;
    EnvironmentModel m;
    const double seconds = bench::secondsOf([&] { m = modelEnvironment(merged.model, params, &*merged.open_model); });
    const nlohmann::json truth = nlohmann::json::parse(std::ifstream(dir + "/ground_truth.json"));
    const nlohmann::json document = environmentDocument(m, {dir, seed, {}});
    const nlohmann::json s = sim::evaluateMap(truth, document, "segments");
    const std::string sensor = p.sensor.kind == sim::SensorKind::Laser ? "laser" : p.sensor.color ? "camera" : "camera-bw";
    std::printf("  seed %2llu %-9s %d units  %8zu points  %.2f s  fronts %2d seen %2d matched %2d mapped  recall %.2f precision %.2f  "
                "corner %.1f cm  door/drawer %.2f  opened %d articulation %.2f  table height error %.1f mm  "
                "obstacles %d seen %d mapped recall %.2f precision %.2f\n",
                (unsigned long long)seed, sensor.c_str(), p.kitchen.base_units, merged.model.size(), seconds,
                s["fronts_seen"].get<int>(), s["fronts_matched"].get<int>(), s["fronts_mapped"].get<int>(),
                s["front_recall"].get<double>(), s["front_precision"].get<double>(),
                s["corner_error"].is_null() ? 0.0 : 100 * s["corner_error"].get<double>(), s["door_drawer_accuracy"].get<double>(),
                s["opened_matched"].get<int>(), s["opened_articulation_accuracy"].get<double>(),
                1000 * s.value("table_height_error", 0.0), s["obstacles_seen"].get<int>(), s["obstacles_mapped"].get<int>(),
                s["obstacle_recall"].get<double>(), s["obstacle_precision"].get<double>());
    comparePlaneFits(merged.model.cloud, seed);
    std::fflush(stdout);
    totals[p.sensor.kind == sim::SensorKind::Laser ? "laser" : "camera"].add(s);
    totals["all"].add(s);
    if (keep.empty()) {
      fs::remove_all(dir);
    } else {
      writeFileAtomically(dir + "/segments.json", [&](std::ostream& out) { out << document.dump(1); });
      writeFileAtomically(dir + "/scores.json", [&](std::ostream& out) { out << s.dump(1); });
    }
  }
  std::printf("totals (recall over the fronts the scans saw at least half of)\n");
  for (const auto& [label, t] : totals) t.print(label.c_str());
  if (keep.empty()) fs::remove_all(root);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (kitchenmap::bench::printedUsage(argc, argv, kUsage)) return 0;
  int seeds = 20, views = 8, threads = 2;
  std::vector<std::uint64_t> seed_list;
  std::string keep;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seeds")) seeds = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed-list")) {
      seed_list = seedList(argv[i + 1]);
      if (seed_list.empty()) {
        std::fprintf(stderr, "bench_segmentation: --seed-list '%s': expected seeds like 3,5,7\n", argv[i + 1]);
        return 2;
      }
    }
    if (!std::strcmp(argv[i], "--views")) views = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--keep")) keep = argv[i + 1];
  }
  if (seed_list.empty())
    for (int seed = 1; seed <= seeds; ++seed) seed_list.push_back(std::uint64_t(seed));
  try {
    return runSeeds(seed_list, views, threads, keep);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_segmentation: %s\n", e.what());
    return 1;
  }
}
