#pragma once
// Points moved onto the planes of their neighbourhoods: each point slides along its normal onto
// the plane through its k nearest neighbours' centroid. One pass is a step of moving least
// squares with a plane; a few passes thin a surface that range noise made as thick as the
// spacing of its points.
#include "core/cloud.h"

namespace kitchenmap {

struct PlaneProjectionParams {
  int neighbours = 15;  // k nearest neighbours (the point included) whose centroid the plane passes through
  int passes = 1;       // each pass projects onto the planes of the previous pass's points (the same neighbours)
  int threads = 0;      // 0: all hardware threads
};

// Moves every point with a finite normal (normals as estimateNormals writes them, kept as they
// are); points without one stay where they are.
void projectOntoLocalPlanes(Cloud& cloud, const PlaneProjectionParams& params);

}  // namespace kitchenmap
