#include "core/knn.h"

#include <nanoflann.hpp>

namespace kitchenmap {
namespace {

// Lets nanoflann read the cloud's points in place.
struct CloudAdaptor {
  const Cloud& cloud;
  std::size_t kdtree_get_point_count() const { return cloud.size(); }
  float kdtree_get_pt(std::uint32_t i, std::size_t dim) const { return cloud[i].data[dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor, float>,
                                                 CloudAdaptor, 3, std::uint32_t>;
constexpr std::size_t kLeafSize = 10;

}  // namespace

struct KnnIndex::Impl {
  explicit Impl(const Cloud& cloud) : adaptor{cloud}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
    tree.buildIndex();
  }
  CloudAdaptor adaptor;
  Tree tree;
};

KnnIndex::KnnIndex(const Cloud& cloud) : impl_(std::make_unique<Impl>(cloud)) {}
KnnIndex::~KnnIndex() = default;

std::size_t KnnIndex::size() const { return impl_->adaptor.cloud.size(); }

std::size_t KnnIndex::nearest(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices,
                              float* squared_distances) const {
  if (k == 0 || size() == 0) return 0;
  return impl_->tree.knnSearch(query.data(), k, indices, squared_distances);
}

void KnnIndex::nearest(const Eigen::Vector3f& query, std::size_t k, std::vector<std::uint32_t>& indices,
                       std::vector<float>& squared_distances) const {
  indices.resize(k);
  squared_distances.resize(k);
  const std::size_t found = nearest(query, k, indices.data(), squared_distances.data());
  indices.resize(found);
  squared_distances.resize(found);
}

std::size_t KnnIndex::neighbourhood(const Eigen::Vector3f& query, std::size_t k, float radius,
                                   std::vector<std::uint32_t>& indices, std::vector<float>& squared_distances) const {
  if (radius > 0) withinRadius(query, radius, indices, squared_distances);
  else nearest(query, k, indices, squared_distances);
  return indices.size();
}

void KnnIndex::withinRadius(const Eigen::Vector3f& query, float radius, std::vector<std::uint32_t>& indices,
                            std::vector<float>& squared_distances) const {
  std::vector<std::pair<std::uint32_t, float>> matches;
  impl_->tree.radiusSearch(query.data(), radius * radius, matches, nanoflann::SearchParams(32, 0.0f, true));
  indices.resize(matches.size());
  squared_distances.resize(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) {
    indices[i] = matches[i].first;
    squared_distances[i] = matches[i].second;
  }
}

}  // namespace kitchenmap
