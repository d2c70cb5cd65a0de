#pragma once
// Euclidean clustering: the connected components of a cloud where points closer than a distance
// touch (breadth-first over each point's neighbours in a k-d tree).
#include <cstdint>
#include <vector>

#include "core/cloud.h"

namespace kitchenmap {

// Every point in exactly one cluster (singletons included), in the order their first point comes.
std::vector<std::vector<std::uint32_t>> euclideanClusters(const Cloud& cloud, double distance, int threads = 0);

}  // namespace kitchenmap
