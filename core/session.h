#pragma once
// A recorded scan session (formats.md section 1): a directory with session.json and one cloud
// per view, or a directory of *.pcd / *.ply files whose poses are all unknown.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"

namespace kitchenmap {

enum class FrontState { Closed, Open };

struct ScanEntry {
  std::string file;  // as written in the manifest (relative to the session directory)
  std::string path;  // resolved path
  std::optional<Eigen::Isometry3d> sensor_pose;  // sensor frame -> world; empty when unknown
  FrontState state = FrontState::Closed;
};

struct Session {
  std::string directory;
  bool has_manifest = false;
  std::vector<ScanEntry> scans;
  std::optional<Eigen::Vector4d> ground_plane;  // a x + b y + c z + d = 0, unit normal up
};

struct Scan {
  ScanEntry entry;
  CloudData data;
};

// Reads and validates the manifest (or lists the directory). Checks that every scan file
// exists; does not load the clouds. InputError naming the file and the problem otherwise.
Session readSession(const std::string& directory);

Scan loadScan(const ScanEntry& entry);

}  // namespace kitchenmap
