#include "core/acquisition_job.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/pose_json.h"
#include "core/progress.h"

namespace kitchenmap {
namespace fs = std::filesystem;
namespace {

std::vector<std::int32_t> asInts(const std::vector<bool>& flags) { return {flags.begin(), flags.end()}; }

std::string acquiredName(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "scan_%03zu.pcd", index);
  return buf;
}

// Initial pose of scan i when its sensor pose is unknown: PCA alignment onto the previous scan,
// chained through the previous scan's pose.
void placeByPca(AcquiredSessionScan& current, const AcquiredSessionScan* previous, const PcaAlignmentParams& params) {
  if (!previous) {
    current.pose_source = "reference";
    return;
  }
  const PcaAlignmentResult pca = alignByPca(current.scan.data.cloud, previous->scan.data.cloud, params);
  current.initial_pose = previous->initial_pose * Eigen::Isometry3d(pca.transform);
  current.pose_source = "pca";
  current.pca_overlap = pca.overlap;
}

}  // namespace

std::vector<AcquiredSessionScan> acquireSession(const Session& session, const AcquisitionJobParams& params) {
  std::vector<AcquiredSessionScan> out;
  Progress progress("acquisition", session.scans.size());
  for (const ScanEntry& entry : session.scans) {
    const auto start = std::chrono::steady_clock::now();
    const Scan scan = loadScan(entry);
    AcquiredSessionScan a;
    a.entry = entry;
    a.file_points = scan.data.filePointCount();
    a.dropped_nonfinite = scan.data.dropped_nonfinite;
    a.scan = acquireScan(scan.data, params.acquisition);
    if (entry.sensor_pose) {
      a.initial_pose = *entry.sensor_pose;
      a.pose_source = "sensor_pose";
    } else {
      placeByPca(a, out.empty() ? nullptr : &out.back(), params.pca);
    }
    a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.push_back(std::move(a));
    progress.advance();
  }
  return out;
}

void writeAcquisition(const std::string& out_dir, const Session& session, const std::vector<AcquiredSessionScan>& scans) {
  ensureDirectory((fs::path(out_dir) / "scans").string());
  nlohmann::json summary = {{"format", "kitchenmap-acquisition/1"}, {"session", session.directory}, {"scans", nlohmann::json::array()}};
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const AcquiredSessionScan& s = scans[i];
    const std::string name = acquiredName(i);
    writeCloud((fs::path(out_dir) / "scans" / name).string(), s.scan.data,
               {{"boundary", asInts(s.scan.boundary)}, {"edge", asInts(s.scan.edge)}});
    nlohmann::json j = {{"file", s.entry.file},
                        {"acquired", "scans/" + name},
                        {"file_points", s.file_points},
                        {"dropped_nonfinite", s.dropped_nonfinite},
                        {"outliers_removed", s.scan.outliers_removed},
                        {"outlier_threshold", s.scan.outlier_threshold},
                        {"points", s.scan.data.size()},
                        {"boundary_points", countSet(s.scan.boundary)},
                        {"edge_points", countSet(s.scan.edge)},
                        {"edge_threshold", s.scan.edge_threshold},
                        {"initial_pose", poseToJson(s.initial_pose)},
                        {"pose_source", s.pose_source},
                        {"seconds", s.seconds}};
    if (s.pca_overlap >= 0) j["pca_overlap"] = s.pca_overlap;
    summary["scans"].push_back(j);
  }
  writeFileAtomically((fs::path(out_dir) / "acquisition.json").string(),
                      [&](std::ostream& out) { out << summary.dump(2) << '\n'; });
}

}  // namespace kitchenmap
