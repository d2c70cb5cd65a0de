#include "core/acquisition.h"

namespace kitchenmap {

AcquiredScan acquireScan(const CloudData& input, const AcquisitionParams& params) {
  AcquiredScan out;
  out.input_points = input.size();
  if (params.remove_outliers) {
    const OutlierRemovalResult outliers = findStatisticalOutliers(input.cloud, params.outliers);
    out.data = selectPoints(input, outliers.inlier);
    out.outliers_removed = input.size() - outliers.kept;
    out.outlier_threshold = outliers.threshold;
  } else {
    out.data = input;
  }
  if (params.voxel_size > 0) out.data = reduceToVoxelCentroids(out.data, {params.voxel_size});
  estimateNormals(out.data.cloud, params.normals);
  out.data.fields.normals = true;
  out.data.fields.curvature = true;
  out.boundary = findBoundaryPoints(out.data.cloud, params.boundary);
  const EdgeResult edges = findEdgePoints(out.data.cloud, params.edges);
  out.edge = edges.edge;
  out.edge_threshold = edges.threshold;
  return out;
}

}  // namespace kitchenmap
