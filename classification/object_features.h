#pragma once
// The feature vector of one object's points (Rusu et al., section V): the histogram of the
// point-pair features over sampled pairs (each feature binned, the bins combined into one index,
// normalised to sum 1), followed by the paper's second histogram over curvature (and hue, when the
// points have colour) and the object's upright size (height and footprint, which tell a plate
// from a bowl of the same shape). Normals are estimated here the same way for every cloud, mesh
// samples and real scans alike, and turned away from the object's centroid.
#include <cstdint>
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
  std::uint64_t seed = 1;

  std::size_t size() const;     // length of the feature vector
};

nlohmann::json toJson(const FeatureParams& params);
// InputError naming `source` when fields are missing or out of range.
FeatureParams featureParamsFromJson(const nlohmann::json& j, const std::string& source);

// `points`: one object standing upright (z up), in metres; fewer than 10 points give zeros.
std::vector<double> objectFeatures(const Cloud& points, const FeatureParams& params);

}  // namespace kitchenmap
