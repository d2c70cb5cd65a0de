#pragma once
// Exact nearest-neighbour search over a cloud's xyz (a kd-tree; nanoflann behind the interface).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

class KnnIndex {
 public:
  // Indexes `cloud`, which must outlive the index and not change while it is used.
  explicit KnnIndex(const Cloud& cloud);
  ~KnnIndex();
  KnnIndex(const KnnIndex&) = delete;
  KnnIndex& operator=(const KnnIndex&) = delete;

  std::size_t size() const;

  // Up to k nearest points to `query`, nearest first (a point of the cloud finds itself first).
  // Returns how many were found. Thread-safe.
  std::size_t nearest(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices,
                      float* squared_distances) const;
  void nearest(const Eigen::Vector3f& query, std::size_t k, std::vector<std::uint32_t>& indices,
               std::vector<float>& squared_distances) const;

  // A local neighbourhood: the k nearest points when radius <= 0, else all points within radius.
  // Resizes the vectors to what was found, and returns that count. Thread-safe.
  std::size_t neighbourhood(const Eigen::Vector3f& query, std::size_t k, float radius, std::vector<std::uint32_t>& indices,
                            std::vector<float>& squared_distances) const;

  // All points within `radius` of `query`, nearest first. Thread-safe.
  void withinRadius(const Eigen::Vector3f& query, float radius, std::vector<std::uint32_t>& indices,
                    std::vector<float>& squared_distances) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kitchenmap
