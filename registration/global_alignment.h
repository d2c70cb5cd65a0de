#pragma once
// Feature-based global alignment, for when no pose is known and PCA's hypotheses score poorly:
// FPFH descriptors (Rusu et al. 2009) matched between the clouds, then RANSAC over triples of
// matches whose pairwise distances agree (a geometric consistency check), scored by how many
// matches the transform explains.
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

struct GlobalAlignmentParams {
  double spacing = 0;              // metres between points of the (reduced) clouds; 0: measured
  double feature_radius_in_spacing = 5;   // FPFH support radius, in spacings
  double inlier_distance_in_spacing = 2;  // a match agrees with a transform within this
  double edge_similarity = 0.9;    // a triple's matched edges must agree to this length ratio
  std::size_t iterations = 50000;  // RANSAC triples drawn
  std::uint64_t seed = 1;
  int threads = 0;
};

struct GlobalAlignmentResult {
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  // source -> target
  std::size_t matches = 0;  // descriptor matches the RANSAC chose from
  std::size_t inliers = 0;  // of them explained by `transform`
  bool found = false;       // false: too few matches or no consistent triple
};

// Both clouds need normals and should be reduced to a few thousand points (descriptors cost
// grows with the neighbourhood size).
GlobalAlignmentResult alignByFeatures(const Cloud& source, const Cloud& target, const GlobalAlignmentParams& params);

}  // namespace kitchenmap
