// Multi-view registration (merge) against exact ground truth, for growing sessions.
//
//   build/bench/bench_merge [--scans 4,8,16,32] [--threads N] [--per-scan 1]
//
// A session of N views is cut from one real 360-degree laser scan of a room
// (../shared/data/real/rooms/room_scan1.pcd): view k holds the points whose azimuth about the
// scanner lies in a sector of 720/N degrees centred at k * 360/N (50% overlap between
// consecutive views), expressed in its own sensor frame (turned by its azimuth, lifted and
// tilted a little at random); each view keeps its own random 70% of the points and gets its own
// Gaussian noise of 3 mm, so that no two views share a sample. Merged without poses and with noisy pose priors (2 degrees,
// 5 cm); errors are per scan against the truth, after expressing both in scan 0's frame.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "bench/timing.h"
#include "core/cloud_io.h"
#include "core/random.h"
#include "registration/merge.h"
#include "tests/support/ground_truth.h"

namespace {
using namespace kitchenmap;
namespace fs = std::filesystem;

double gaussian(Random& random) {
  return std::sqrt(-2 * std::log(1 - random.uniform())) * std::cos(2 * M_PI * random.uniform());
}

Eigen::Isometry3d sensorPose(double azimuth, Random& random) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d tilt_axis(random.uniform() - 0.5, random.uniform() - 0.5, 0);
  pose.linear() = (Eigen::AngleAxisd(azimuth, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(3 * M_PI / 180 * random.uniform(), tilt_axis.normalized())).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.1 * (random.uniform() - 0.5), 0.1 * (random.uniform() - 0.5), 0.05 * random.uniform());
  return pose;
}

struct SimulatedSession {
  Session session;
  std::vector<Eigen::Isometry3d> truth;
};

SimulatedSession cutSession(const Cloud& room, int views, const std::string& dir, bool priors) {
  SimulatedSession s;
  s.session.directory = dir;
  fs::create_directories(dir);
  const double sector = 4 * M_PI / views;  // 720 / N degrees
  for (int k = 0; k < views; ++k) {
    Random random(42, std::uint64_t(k));
    const double centre = 2 * M_PI * k / views;
    const Eigen::Isometry3d pose = sensorPose(centre, random);
    Cloud view;
    const Eigen::Isometry3d to_sensor = pose.inverse();
    for (const Point& p : room) {
      const double off = std::remainder(std::atan2(p.y, p.x) - centre, 2 * M_PI);
      if (std::abs(off) > sector / 2 || random.uniform() > 0.7) continue;
      Point q = p;
      const Eigen::Vector3d noise(gaussian(random), gaussian(random), gaussian(random));
      q.getVector3fMap() = (to_sensor * (p.getVector3fMap().cast<double>() + 0.003 * noise)).cast<float>();
      view.push_back(q);
    }
    std::ostringstream name;
    name << "scan_" << k << ".pcd";
    const std::string path = (fs::path(dir) / name.str()).string();
    writeCloud(path, fromCloud(view));
    ScanEntry e{name.str(), path, std::nullopt, FrontState::Closed};
    if (priors) {
      Random noise(43, std::uint64_t(k));
      e.sensor_pose = Eigen::Isometry3d(truth::randomMotion(noise, 2.0, 0.05)) * pose;
    }
    s.session.scans.push_back(e);
    s.truth.push_back(pose);
  }
  return s;
}

void report(const std::string& label, const SimulatedSession& s, int threads, bool per_scan) {
  MergeParams params;
  params.registration.threads = threads;
  MergeResult r;
  const double seconds = bench::secondsOf([&] { r = mergeSession(s.session, params); });
  // Both pose sets in scan 0's frame.
  const Eigen::Isometry3d est0 = r.scans[0].pose.inverse(), true0 = s.truth[0].inverse();
  double worst_rot = 0, worst_trans = 0, sum_rot = 0, sum_trans = 0;
  std::size_t ok = 0;
  for (std::size_t i = 0; i < r.scans.size(); ++i) {
    ok += r.scans[i].status == RegistrationStatus::Ok;
    const Eigen::Matrix4d est = (est0 * r.scans[i].pose).matrix(), tru = (true0 * s.truth[i]).matrix();
    const double rot = truth::rotationErrorDegrees(est, tru), trans = truth::translationError(est, tru);
    if (per_scan) std::printf("    scan %zu %s fit %.3f rot %.3f trans %.1f\n", i, statusName(r.scans[i].status), r.scans[i].fitness, rot, trans * 1000);
    worst_rot = std::max(worst_rot, rot);
    worst_trans = std::max(worst_trans, trans);
    sum_rot += rot;
    sum_trans += trans;
  }
  const double n = double(r.scans.size());
  std::printf("  %2zu scans %-13s ok %2zu  edges %3zu  rotation mean %.3f max %.3f deg  translation mean %.1f max %.1f mm  "
              "%.2f s/scan\n", r.scans.size(), label.c_str(), ok, r.edges, sum_rot / n, worst_rot, 1000 * sum_trans / n,
              1000 * worst_trans, seconds / n);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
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
  const CloudData room = readCloud(std::string(KITCHENMAP_SHARED_DATA) + "/real/rooms/room_scan1.pcd");
  const std::string root = (fs::temp_directory_path() / "kitchenmap_bench_merge").string();
  std::printf("merge on sector views of room_scan1.pcd (%zu points), %d threads\n", room.size(), threads);
  for (int views : sizes) {
    report("no poses", cutSession(room.cloud, views, root + "/unknown", false), threads, per_scan);
    report("noisy priors", cutSession(room.cloud, views, root + "/priors", true), threads, per_scan);
  }
  fs::remove_all(root);
  return 0;
}
