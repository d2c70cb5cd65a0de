#pragma once
// Exact nearest-neighbour search over a cloud's xyz (a kd-tree; nanoflann behind the interface).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

class KnnIndex {
 public:
  // Indexes `cloud`, which must outlive the index and not change while it is used; builds on
  // `threads` threads (0: all).
  explicit KnnIndex(const Cloud& cloud, int threads = 0);
  ~KnnIndex();
  KnnIndex(const KnnIndex&) = delete;
  KnnIndex& operator=(const KnnIndex&) = delete;

  std::size_t size() const;

  // Up to k nearest points to `query`, nearest first (a point of the cloud finds itself first).
  // Returns how many were found. Thread-safe.
  std::size_t nearest(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices, float* squared_distances) const;
  void nearest(const Eigen::Vector3f& query, std::size_t k, std::vector<std::uint32_t>& indices,
               std::vector<float>& squared_distances) const;

  // All points within `radius` of `query`, nearest first unless `sorted` is false. Thread-safe.
  void withinRadius(const Eigen::Vector3f& query, float radius, std::vector<std::uint32_t>& indices,
                    std::vector<float>& squared_distances, bool sorted = true) const;

  const Cloud& cloud() const;

 private:
  friend void forEachNeighbourhood(const KnnIndex&, std::size_t, float, int, const char*,
                                   const std::function<void(std::size_t, const std::uint32_t*, const float*, std::size_t)>&);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Visits every point of the indexed cloud with its neighbourhood (the k nearest, itself
// included, or all within `radius` when radius > 0), in parallel on `threads` threads, in the
// index's spatial order, where each k-NN search starts from the bound that the point before it
// gives (exact all the same; far branches are pruned from the start). The neighbours come in no
// particular order (the point itself among them).
// `visit` must be thread-safe for distinct points; progress is shown under `stage`.
using NeighbourhoodVisitor = std::function<void(std::size_t point, const std::uint32_t* indices,
                                                const float* squared_distances, std::size_t count)>;
void forEachNeighbourhood(const KnnIndex& index, std::size_t k, float radius, int threads, const char* stage,
                          const NeighbourhoodVisitor& visit);

}  // namespace kitchenmap
