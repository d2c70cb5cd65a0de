#pragma once
// Initial alignment from principal component analysis (Rusu et al., eq. 2): the rotation that
// maps the source's principal axes onto the target's, centroid onto centroid. The eigenvectors'
// signs are ambiguous, so every proper rotation among the sign choices is scored by overlap.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

struct PcaAlignmentParams {
  double overlap_distance = 0.0;    // metres; a source point overlaps when a target point is this
                                    // close. 0: three times the target's median point spacing
  std::size_t score_points = 2000;  // evenly spread source points used to score each hypothesis
};

struct PcaAlignmentResult {
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  // source -> target
  double overlap = 0;                       // share of scored source points that overlap
  double overlap_distance = 0;              // metres, as used
  std::vector<double> hypothesis_overlaps;  // one per proper sign choice, the best is `overlap`
};

// InputError-free: clouds with fewer than 3 points give the centroid translation only.
PcaAlignmentResult alignByPca(const Cloud& source, const Cloud& target, const PcaAlignmentParams& params);

class KnnIndex;
// The share of up to `samples` evenly spread source points that, moved by `source_to_target`,
// have a target point within `distance` metres.
double overlapShare(const Cloud& source, const Eigen::Matrix4d& source_to_target, const KnnIndex& target,
                    double distance, std::size_t samples);

// Median distance from a point to its nearest other point, over up to `samples` points.
double medianPointSpacing(const Cloud& cloud, std::size_t samples = 1000);
// The same over an index already built (of index.cloud()).
double medianPointSpacing(const KnnIndex& index, std::size_t samples = 1000);

}  // namespace kitchenmap
