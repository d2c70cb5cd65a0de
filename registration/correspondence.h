#pragma once
// Correspondence search, the first policy of an ICP iteration: for every (moved) source point,
// its match in the model. In 3D the match is the nearest model point; in nD (the paper's RnDICP)
// it is the nearest in a space of xyz plus weighted colour, normal and curvature, so that points
// that look alike are matched where geometry alone is ambiguous.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/cloud.h"

namespace kitchenmap {

struct Correspondence {
  std::uint32_t source = 0;  // index into the source points searched for
  std::uint32_t target = 0;  // index into the model
  float distance = 0;        // metres, between the xyz of the two points
};
using Correspondences = std::vector<Correspondence>;

class CorrespondenceSearch {
 public:
  virtual ~CorrespondenceSearch() = default;
  // `model` must outlive the search and not change while it is used.
  virtual void setModel(const Cloud& model) = 0;
  // One correspondence per source point (already moved into the model frame) that has a match.
  virtual void find(const Cloud& source, Correspondences& out) const = 0;
};

// Nearest model point in xyz.
std::unique_ptr<CorrespondenceSearch> makeNearestPointSearch(int threads);

// How much each extra dimension counts, in metres per unit: a colour difference of 10 CIELAB
// units with `color` = 0.0005 weighs as much as 5 mm of distance. 0 leaves a dimension out.
struct FeatureWeights {
  double color = 0;      // metres per CIELAB unit; only when both clouds have colour
  double normal = 0;     // metres per unit of normal-vector difference (|n1 - n2| <= 2)
  double curvature = 0;  // metres per unit of surface variation (0 .. 1/3)
};

// Nearest model point in the weighted nD space (exact, FLANN's single kd-tree). With every
// weight 0 it finds the same matches as the 3D search.
std::unique_ptr<CorrespondenceSearch> makeNearestFeatureSearch(const FeatureWeights& weights, int threads);

}  // namespace kitchenmap
