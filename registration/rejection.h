#pragma once
// Correspondence rejection, the second policy of an ICP iteration: drops matches that are
// unlikely to be true before the transform is estimated from them.
#include <memory>
#include <vector>

#include "registration/correspondence.h"

namespace kitchenmap {

class CorrespondenceRejector {
 public:
  virtual ~CorrespondenceRejector() = default;
  // Forgets what earlier iterations taught (a new registration starts).
  virtual void reset() {}
  virtual void reject(Correspondences& correspondences) = 0;
  // The largest distance the last call kept (metres; infinity when it keeps everything).
  virtual double maxDistance() const = 0;
};

// Keeps everything.
std::unique_ptr<CorrespondenceRejector> makeNoRejection();

// Keeps matches closer than `max_distance` metres.
std::unique_ptr<CorrespondenceRejector> makeDistanceRejection(double max_distance);

// Zhang's adaptive threshold ("Iterative point matching for registration of free-form curves and
// surfaces", IJCV 1994): D_max starts at 20 * `resolution` (the mean match distance of a good
// registration) and follows the mean mu and deviation sigma of the kept distances: mu + 3 sigma
// while mu < D (registered), mu + 2 sigma below 3 D, mu + sigma below 6 D, else the median.
std::unique_ptr<CorrespondenceRejector> makeStatisticalRejection(double resolution);

// Drops the matches onto model points flagged in `model_border` (the border of what the model's
// sensor saw: image edges, silhouettes), then applies `then`. A data point beyond the model's
// border has no true match; its nearest model point lies on the border and pulls the data
// towards the model's interior, which shortens the estimated motion between overlapping views
// (Turk and Levoy, "Zippered polygon meshes from range images", 1994).
std::unique_ptr<CorrespondenceRejector> makeBorderRejection(std::vector<bool> model_border,
                                                            std::unique_ptr<CorrespondenceRejector> then);

}  // namespace kitchenmap
