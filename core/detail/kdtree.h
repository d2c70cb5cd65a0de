#pragma once
// A kd-tree over 3D points, specialised for what the stages ask most: the exact k nearest
// neighbours of every point of a cloud. Coordinates are stored per axis in tree order, so that a
// leaf is a few contiguous floats; a k-NN search may start from a known bound of the k-th
// distance. Distances are computed as dx*dx + dy*dy + dz*dz in float, as FLANN computes them.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/cloud.h"

namespace kitchenmap::detail {

class KdTree {
 public:
  // Builds on `threads` threads (0: all).
  KdTree(const Cloud& cloud, int threads);

  std::size_t size() const { return order_.size(); }
  // Original point indices in tree order: consecutive entries lie close together.
  const std::vector<std::uint32_t>& order() const { return order_; }

  // The k nearest points to q, nearest first (ties by index).
  std::size_t nearest(const float* q, std::size_t k, std::uint32_t* indices, float* squared_distances) const;

  // The k nearest points to q as (squared distance, index), in no particular order: the fast
  // path for callers that do not need the order. Only points closer than `squared_bound` are
  // considered; fewer than k results mean it was smaller than the k-th neighbour's distance.
  void gatherNearest(const float* q, std::size_t k, float squared_bound,
                     std::vector<std::pair<float, std::uint32_t>>& found) const;

  // All points within sqrt(squared_radius) of q, unsorted, appended to `out` as (index, sq).
  void withinRadius(const float* q, float squared_radius, std::vector<std::pair<std::uint32_t, float>>& out) const;

 private:
  struct Node {
    float split = 0;            // internal: split coordinate
    std::uint32_t axis = 0;     // internal: 0, 1, 2; leaf: kLeaf
    std::uint32_t begin = 0;    // leaf: first point
    std::uint32_t end = 0;      // leaf: one past the last point
  };
  static constexpr std::uint32_t kLeaf = 3;
  struct Search;
  struct Entry;

  void build(std::uint32_t node, Entry* entries, std::uint32_t begin, std::uint32_t end, int depth);
  void searchNearest(std::uint32_t node, Search& s, float min_sq, float* offsets) const;
  void searchRadius(std::uint32_t node, const float* q, float squared_radius,
                    std::vector<std::pair<std::uint32_t, float>>& out) const;

  std::vector<std::uint32_t> order_;
  std::vector<float> x_, y_, z_;  // coordinates in tree order
  std::vector<Node> nodes_;
};

}  // namespace kitchenmap::detail
