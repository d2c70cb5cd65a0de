#pragma once
// A second, finer pass over the pose graph's edges. The pairwise registrations that build the
// graph run on a coarse voxel with few points, half of them feature points, and keep matches
// onto a view's border: that widens their basin and holds a start off along a plain row, but
// leaves each pair a few millimetres and a twentieth of a degree off, mostly in the same sense
// (where two sensors' views of an edge end differs), and along a path of scans the graph sums
// those errors: scans far apart on it put the same front one or two centimetres apart, which
// blurs the gaps and knobs the fronts are found by. From the poses the graph found, each edge is
// registered again on many more points of a finer reduction, matches onto the target's border
// dropped, and the graph is solved again. Off by default: the sharper model it gives still costs
// the front finder more false fronts than it gains it true ones (docs/benchmarks.md, "Edges
// registered again, finer").
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "registration/pose_graph.h"
#include "registration/registration.h"

namespace kitchenmap {

struct EdgeRefinementParams {
  std::size_t model_points = 0;      // each scan reduced to about this many points (0: no refinement; 60000 measured)
  std::size_t data_points = 20000;   // source points driving each registration
};

// The registration settings of the refinement for scans like `first_scan`: `registration` on the
// finer voxel, with more data points, without border matches or slide search.
RegistrationParams fineRegistration(const CloudData& first_scan, const RegistrationParams& registration,
                                    const EdgeRefinementParams& params);

// Each edge registered again between `scans` (prepared with fineRegistration) from `poses` (scan
// frame -> model frame); an edge whose registration fails keeps its measurement.
std::vector<PoseGraphEdge> refineEdges(const std::vector<PreparedCloudPtr>& scans, const std::vector<Eigen::Isometry3d>& poses,
                                       std::vector<PoseGraphEdge> edges, const RegistrationParams& fine);

}  // namespace kitchenmap
