// Multi-view registration (merge) against exact ground truth, for growing sessions.
//
// Usage: kUsage below, which --help prints.
//
// Each session is simulated (simulation/): the same procedural kitchen (seed 1) seen by a
// 320x240 RGB-D camera from N poses along the cabinet row. It is merged twice: with the poses
// hidden, and with the true poses perturbed by up to 2 degrees and 5 cm as priors, each without
// and with the edge refinement (registration/edge_refinement.h). Errors are per scan against the
// truth, after expressing both in scan 0's frame; time per scan should stay flat.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "bench/timing.h"
#include "bench/usage.h"
#include "core/random.h"
#include "core/session.h"
#include "registration/merge.h"
#include "simulation/simulated_session.h"
#include "tests/support/ground_truth.h"

namespace {
constexpr const char* kUsage =
    "build/bench/bench_merge [--scans 4,8,16,32] [--threads N] [--per-scan 1]\n";

using namespace kitchenmap;
namespace fs = std::filesystem;

struct Figures {
  double seconds = 0, mean_translation = 0, worst_translation = 0;
};

Figures report(const std::string& label, const Session& session, const std::vector<Eigen::Isometry3d>& truth, int threads,
               bool per_scan, bool refined) {
  MergeParams params;
  params.registration.threads = threads;
  if (refined) params.edge_refinement.model_points = 60000;
  MergeResult r;
  const double seconds = bench::secondsOf([&] { r = mergeSession(session, params); });
  const Eigen::Isometry3d est0 = r.scans[0].pose.inverse(), true0 = truth[0].inverse();
  double worst_rot = 0, worst_trans = 0, sum_rot = 0, sum_trans = 0;
  std::size_t ok = 0;
  for (std::size_t i = 0; i < r.scans.size(); ++i) {
    ok += r.scans[i].status == RegistrationStatus::Ok;
    const Eigen::Matrix4d est = (est0 * r.scans[i].pose).matrix(), tru = (true0 * truth[i]).matrix();
    const double rot = truth::rotationErrorDegrees(est, tru), trans = truth::translationError(est, tru);
    if (per_scan)
      std::printf("    scan %zu %s fitness %.3f rotation %.3f deg translation %.1f mm\n", i, statusName(r.scans[i].status),
                  r.scans[i].fitness, rot, trans * 1000);
    worst_rot = std::max(worst_rot, rot);
    worst_trans = std::max(worst_trans, trans);
    sum_rot += rot;
    sum_trans += trans;
  }
  const double n = double(r.scans.size());
  std::printf("  %2zu scans %-13s %-7s ok %2zu  edges %3zu  rotation mean %.3f max %.3f deg  translation mean %.1f max %.1f mm  "
              "%.2f s/scan\n", r.scans.size(), label.c_str(), refined ? "refined" : "coarse", ok, r.edges, sum_rot / n, worst_rot,
              1000 * sum_trans / n, 1000 * worst_trans, seconds / n);
  std::fflush(stdout);
  return {seconds, sum_trans / n, worst_trans};
}

// Both merges of one session, and what the edge refinement changes.
void compare(const std::string& label, const Session& session, const std::vector<Eigen::Isometry3d>& truth, int threads,
             bool per_scan) {
  const Figures coarse = report(label, session, truth, threads, per_scan, false);
  const Figures refined = report(label, session, truth, threads, per_scan, true);
  std::printf("     refined / coarse: time %.2fx  mean translation error %.2fx  worst %.2fx\n", refined.seconds / coarse.seconds,
              refined.mean_translation / coarse.mean_translation, refined.worst_translation / coarse.worst_translation);
}

}  // namespace

int main(int argc, char** argv) {
  if (kitchenmap::bench::printedUsage(argc, argv, kUsage)) return 0;
  std::vector<int> sizes = {4, 8, 16, 32};
  int threads = 2;
  bool per_scan = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--per-scan")) per_scan = std::atoi(argv[i + 1]) != 0;
    if (!std::strcmp(argv[i], "--scans")) {
      sizes.clear();
      std::istringstream list(argv[i + 1]);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::atoi(item.c_str()));
    }
  }
  const std::string root = (fs::temp_directory_path() / "kitchenmap_bench_merge").string();
  std::printf("merge on simulated kitchen sessions (320x240 camera), %d threads\n", threads);
  for (int views : sizes) {
    sim::SimulationParams sim;
    sim.sensor.columns = 320;
    sim.sensor.rows = 240;
    sim.views = views;
    const std::string dir = root + "/" + std::to_string(views);
    const double simulated = bench::secondsOf([&] { sim::simulateSession(sim, dir); });
    Session session = readSession(dir);
    std::vector<Eigen::Isometry3d> truth;
    for (const ScanEntry& e : session.scans) truth.push_back(*e.sensor_pose);
    std::printf("  (%d views simulated in %.2f s/view)\n", views, simulated / views);
    for (ScanEntry& e : session.scans) e.sensor_pose.reset();
    compare("no poses", session, truth, threads, per_scan);
    for (std::size_t i = 0; i < session.scans.size(); ++i) {
      Random noise(43, i);
      session.scans[i].sensor_pose = Eigen::Isometry3d(truth::randomMotion(noise, 2.0, 0.05)) * truth[i];
    }
    compare("noisy priors", session, truth, threads, per_scan);
  }
  fs::remove_all(root);
  return 0;
}
