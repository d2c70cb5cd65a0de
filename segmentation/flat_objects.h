#pragma once
// Flat objects on a support surface (a book, a board, a rimless plate): they end below where
// objects begin (tabletop_objects.h), which is as low as the surface's noise and the feet of
// objects standing together allow, so they are found by their tops instead: points above the
// noise whose normals point up, clustered. A cluster is an object when its top stands out of the
// surface around it by more than the noise there. The feet of objects standing together have
// side walls, not tops, so they do not join here.
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "segmentation/support_surfaces.h"
#include "segmentation/tabletop_objects.h"

namespace kitchenmap {

struct FlatBand {
  double noise_height = 0;   // metres above the surface: lower points may be its noise
  double object_height = 0;  // metres: where the objects already found begin
};

// Adds the flat objects on `surface` (number `s` of those searched) to `objects`, which holds the
// objects found standing on it. A flat part whose centre lies inside one of those, or which
// reaches under the side of one, is its foot or its bottom and joins it; one that holds a whole
// object is what that object stands on. `taken`: as findObjectsOn.
void addFlatObjects(const Cloud& cloud, const SupportSurface& surface, std::size_t s, const FlatBand& band,
                    const ObjectParams& params, int threads, const std::vector<char>& taken, std::vector<ObjectCandidate>& objects);

}  // namespace kitchenmap
