#pragma once
// The feature vector of one object's points (Rusu et al., section V): the histogram of the
// point-pair features over sampled pairs (each feature binned, the bins combined into one index,
// normalised to sum 1), followed by the paper's second histogram over curvature (and hue, when the
// points have colour), the object's upright size (height and footprint, which tell a plate from
// a bowl of the same shape), its width profile and whether it is open at the top. Every cloud, mesh samples and real scans alike, goes through the
// same preprocessing here: statistical outlier removal and RMLS resampling where enabled, then
// normals turned away from the object's centroid.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/cloud.h"

namespace kitchenmap {

struct FeatureParams {
  int pairs = 20000;            // point pairs sampled per object
  int distance_bins = 4;        // f1, over [0, the object's bounding diagonal]
  int angle_bins = 5;           // f2, f3, f4 each
  int curvature_bins = 8;       // over [0, max_curvature]
  double max_curvature = 0.2;
  int hue_bins = 8;             // only with colour
  bool color = false;           // use the hue histogram (the points must have colour)
  double normal_radius = 0.01;  // metres: neighbourhood of the normals and curvature
  int max_points = 4000;        // larger objects are thinned evenly first
  int profile_slices = 6;       // height bands of the width profile
  bool top_openness = true;     // how much of the middle lies at the top (a lid) or below it (an open vessel)
  double outlier_stddev = 0;    // statistical outlier removal (20 neighbours, mu + d sigma) first; 0: off
  double resample_step = 0;     // metres: RMLS resampling at this step after that; 0: off
  std::uint64_t seed = 1;

  std::size_t size() const;     // length of the feature vector
  // The ranges [begin, end) of the vector that are histograms: the point-pair features, the
  // curvature and (with colour) the hue.
  std::vector<std::pair<std::size_t, std::size_t>> histograms() const;
};

nlohmann::json toJson(const FeatureParams& params);
// InputError naming `source` when fields are missing or out of range.
FeatureParams featureParamsFromJson(const nlohmann::json& j, const std::string& source);

// An object's points RMLS-resampled at `step` (neighbourhoods of 3 steps: RMLS's own radius from
// 30 neighbours would span most of a small object), without RMLS's backing check: a fused view
// of a small object is sparse and noisy, its rims and handles turn within a few projections, and
// the check dropped 5-7% of the README demo's (issue 8's sessions classified worse with it,
// docs/benchmarks.md); the points as they are when too few remain.
Cloud resampleObjectPoints(const Cloud& points, double step, std::uint64_t seed);

// `points`: one object standing upright (z up), in metres; fewer than 10 points give zeros.
// `support_z`: the height of the surface it stands on, when known: its height is then measured
// from there (a scan loses an object's foot in the surface's noise, a sample from a mesh does
// not), else from its lowest point.
std::vector<double> objectFeatures(const Cloud& points, const FeatureParams& params,
                                   std::optional<double> support_z = std::nullopt);

}  // namespace kitchenmap
