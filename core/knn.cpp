#include "core/knn.h"

#include <algorithm>
#include <cmath>

#include "core/detail/kdtree.h"
#include "core/parallel.h"
#include "core/progress.h"

namespace kitchenmap {

struct KnnIndex::Impl {
  Impl(const Cloud& c, int threads) : cloud(c), tree(c, threads) {}
  const Cloud& cloud;
  detail::KdTree tree;
};

KnnIndex::KnnIndex(const Cloud& cloud, int threads) : impl_(std::make_unique<Impl>(cloud, threads)) {}
KnnIndex::~KnnIndex() = default;

std::size_t KnnIndex::size() const { return impl_->cloud.size(); }
const Cloud& KnnIndex::cloud() const { return impl_->cloud; }

std::size_t KnnIndex::nearest(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices,
                              float* squared_distances) const {
  return impl_->tree.nearest(query.data(), k, indices, squared_distances);
}

void KnnIndex::nearest(const Eigen::Vector3f& query, std::size_t k, std::vector<std::uint32_t>& indices,
                       std::vector<float>& squared_distances) const {
  indices.resize(k);
  squared_distances.resize(k);
  const std::size_t found = nearest(query, k, indices.data(), squared_distances.data());
  indices.resize(found);
  squared_distances.resize(found);
}

void KnnIndex::withinRadius(const Eigen::Vector3f& query, float radius, std::vector<std::uint32_t>& indices,
                            std::vector<float>& squared_distances, bool sorted) const {
  thread_local std::vector<std::pair<std::uint32_t, float>> matches;
  matches.clear();
  impl_->tree.withinRadius(query.data(), radius * radius, matches);
  if (sorted) std::sort(matches.begin(), matches.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  indices.resize(matches.size());
  squared_distances.resize(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) {
    indices[i] = matches[i].first;
    squared_distances[i] = matches[i].second;
  }
}

namespace {

// An upper bound of the squared k-th neighbour distance of `query`: the farthest of the
// previous query's k neighbours (k real points lie within it). Nearby queries share most
// neighbours, so the bound is nearly tight. Widened a little against float rounding.
float boundFromPrevious(const Cloud& cloud, const Eigen::Vector3f& query, const std::vector<std::uint32_t>& previous) {
  float farthest = 0;
  for (std::uint32_t j : previous) farthest = std::max(farthest, (cloud[j].getVector3fMap() - query).squaredNorm());
  return farthest * 1.0001f + 1e-12f;
}

// One thread's k-NN neighbourhoods, chained from query to query.
class ChainedNearest {
 public:
  ChainedNearest(const detail::KdTree& tree, const Cloud& cloud, std::size_t k) : tree_(tree), cloud_(cloud), k_(k) {}

  // `chained`: the previous call was for the point just before this one in the spatial order.
  void search(const Eigen::Vector3f& q, bool chained) {
    const float bound = chained && indices.size() == k_ ? boundFromPrevious(cloud_, q, indices) : std::numeric_limits<float>::max();
    tree_.gatherNearest(q.data(), k_, bound, found_);
    if (found_.size() < k_ && bound < std::numeric_limits<float>::max())
      tree_.gatherNearest(q.data(), k_, std::numeric_limits<float>::max(), found_);
    indices.resize(found_.size());
    squared_distances.resize(found_.size());
    for (std::size_t j = 0; j < found_.size(); ++j) {
      squared_distances[j] = found_[j].first;
      indices[j] = found_[j].second;
    }
  }

  // The last search's neighbours, in no particular order.
  std::vector<std::uint32_t> indices;
  std::vector<float> squared_distances;

 private:
  const detail::KdTree& tree_;
  const Cloud& cloud_;
  std::size_t k_;
  std::vector<std::pair<float, std::uint32_t>> found_;
};

}  // namespace

void forEachNeighbourhood(const KnnIndex& index, std::size_t k, float radius, int threads, const char* stage,
                          const NeighbourhoodVisitor& visit) {
  const Cloud& cloud = index.cloud();
  const detail::KdTree& tree = index.impl_->tree;
  const std::vector<std::uint32_t>& order = tree.order();
  const std::int64_t n = static_cast<std::int64_t>(order.size());
  constexpr std::int64_t kChunk = 1024;
  k = std::min(k, order.size());
  Progress progress(stage, order.size());
#pragma omp parallel num_threads(threadCount(threads))
  {
    ChainedNearest knn(tree, cloud, k);
    std::vector<std::uint32_t> idx;
    std::vector<float> sq;
    std::int64_t previous = -2;
#pragma omp for schedule(dynamic, kChunk)
    for (std::int64_t pos = 0; pos < n; ++pos) {
      const std::uint32_t i = order[pos];
      const Eigen::Vector3f q = cloud[i].getVector3fMap();
      if (radius > 0) {
        index.withinRadius(q, radius, idx, sq, false);
        visit(i, idx.data(), sq.data(), idx.size());
      } else {
        knn.search(q, previous == pos - 1);
        previous = pos;
        visit(i, knn.indices.data(), knn.squared_distances.data(), knn.indices.size());
      }
      if (pos % kChunk == 0) progress.advance(std::min<std::int64_t>(kChunk, n - pos));
    }
  }
}

}  // namespace kitchenmap
