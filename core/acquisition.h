#pragma once
// Point-model acquisition for one scan (the paper's section III-A, before registration):
// statistical outlier removal, optional voxel reduction, normals and curvature, boundary and
// edge points.
#include <cstddef>
#include <vector>

#include "core/cloud.h"
#include "core/features.h"
#include "core/normals.h"
#include "core/outlier_removal.h"
#include "core/voxel_reduction.h"

namespace kitchenmap {

struct AcquisitionParams {
  bool remove_outliers = true;
  OutlierRemovalParams outliers;
  double voxel_size = 0.0;  // metres; > 0 reduces to voxel centroids after outlier removal
  NormalParams normals;     // its viewpoint is the sensor origin in the scan's frame
  BoundaryParams boundary;
  EdgeParams edges;
};

struct AcquiredScan {
  CloudData data;             // outliers removed, normals and curvature set
  std::vector<bool> boundary;  // per point of `data`
  std::vector<bool> edge;
  std::size_t input_points = 0;
  std::size_t outliers_removed = 0;
  double outlier_threshold = 0;  // metres (mean neighbour distance limit)
  double edge_threshold = 0;     // curvature limit
};

AcquiredScan acquireScan(const CloudData& input, const AcquisitionParams& params);

}  // namespace kitchenmap
