#pragma once
// Touching objects: where one object meets another (a box stacked on a box, two cans side by
// side, a box leaning on the one behind it) the surface folds inward. A cluster is cut along its
// concave folds; the convex ones (a box's edges, a vessel's rim) and smooth bends hold it
// together. Parts too small or too thin to be an object on their own (a mug's handle, the sliver
// along a fold) stay with the neighbour they share the longest border with.
#include <cstdint>
#include <vector>

#include "core/cloud.h"

namespace kitchenmap {

struct ConcaveSplitParams {
  double patch_size = 0.01;         // metres: the cells whose normals are compared
  double normal_radius = 0.02;      // metres: a cell's normal is fitted to the points this close to its centre
  double fold_angle_degrees = 20;   // cells whose normals differ by more meet sharply (in a fold when they converge)
  double min_part_width = 0.04;     // metres: a part narrower than this across its second axis is no object
  std::size_t min_part_points = 30; // a part with fewer points is no object
  double min_cell_points = 8;       // fewer points a cell on average: normals too rough, the cluster stays whole
  std::uint64_t seed = 1;           // of the normals' robust plane fits
};

// The parts of `cluster` (indices into `cloud`, whose normals must be set), each ascending,
// together holding every point of the cluster. One part when nothing folds inward, or when the
// cluster is sampled too sparsely to tell (a model fused from scans at 5 mm holds 1-4 points a
// 1 cm cell, a range camera's view of a table top at 1 m 20-50).
std::vector<std::vector<std::uint32_t>> splitAtConcaveFolds(const Cloud& cloud, const std::vector<std::uint32_t>& cluster,
                                                            const ConcaveSplitParams& params);

}  // namespace kitchenmap
