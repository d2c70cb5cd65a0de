#pragma once
// Surface normals and curvature from the principal components of each point's neighbourhood,
// oriented towards the sensor viewpoint.
#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

struct NormalParams {
  int neighbours = 20;      // k nearest neighbours (the point included, as PCL's setKSearch)
  double radius = 0.0;      // metres; > 0 uses all neighbours within it instead of k
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();  // sensor origin, in the cloud's frame
  int threads = 0;          // 0: all hardware threads
};

// Writes normal_x/y/z and curvature (lambda_min / sum of eigenvalues) of every point. Points
// with fewer than 3 neighbours get NaN normals and curvature.
void estimateNormals(Cloud& cloud, const NormalParams& params);

}  // namespace kitchenmap
