#pragma once
// The acquisition stage over a whole session: every scan acquired (outliers, normals, features),
// and an initial pose for every scan, from its sensor pose or, when unknown, by PCA alignment to
// the scan before it. Writes OUT/scans/*.pcd and OUT/acquisition.json.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/acquisition.h"
#include "core/pca_alignment.h"
#include "core/session.h"

namespace kitchenmap {

struct AcquisitionJobParams {
  AcquisitionParams acquisition;
  PcaAlignmentParams pca;
};

struct AcquiredSessionScan {
  ScanEntry entry;
  AcquiredScan scan;
  std::size_t file_points = 0;
  std::size_t dropped_nonfinite = 0;
  Eigen::Isometry3d initial_pose = Eigen::Isometry3d::Identity();  // scan frame -> session frame
  std::string pose_source;  // "sensor_pose", "pca" (to the previous scan) or "reference" (scan 0)
  double pca_overlap = -1;  // for pose_source "pca"
  double seconds = 0;
};

std::vector<AcquiredSessionScan> acquireSession(const Session& session, const AcquisitionJobParams& params);

// Writes the results atomically file by file; nothing is written before all scans are done.
void writeAcquisition(const std::string& out_dir, const Session& session,
                      const std::vector<AcquiredSessionScan>& scans);

}  // namespace kitchenmap
