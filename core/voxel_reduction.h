#pragma once
// Reduction by voxel centroids: every occupied cube of the grid becomes one point, the mean of
// the points inside it (colour, normal, curvature and intensity averaged; label by majority).
#include "core/cloud.h"

namespace kitchenmap {

struct VoxelParams {
  double leaf_size = 0.01;  // metres, edge of a grid cube
};

// The voxel index of a coordinate is floor(coordinate * (1 / leaf_size)) in float arithmetic,
// as PCL's VoxelGrid computes it, so that both reduce a cloud to the same voxels.
// InputError when leaf_size is not positive.
CloudData reduceToVoxelCentroids(const CloudData& data, const VoxelParams& params);

}  // namespace kitchenmap
