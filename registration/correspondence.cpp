#include "registration/correspondence.h"

#include <cmath>

#include <flann/flann.hpp>

#include "core/color.h"
#include "core/knn.h"
#include "core/parallel.h"

namespace kitchenmap {
namespace {

// Keeps per-point matches in source order whatever the thread count.
void compact(const std::vector<Correspondence>& all, const std::vector<char>& found, Correspondences& out) {
  out.clear();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (found[i]) out.push_back(all[i]);
}

class NearestPointSearch : public CorrespondenceSearch {
 public:
  explicit NearestPointSearch(int threads) : threads_(threadCount(threads)) {}

  void setModel(const Cloud& model) override { index_ = std::make_unique<KnnIndex>(model, threads_); }

  void find(const Cloud& source, Correspondences& out) const override {
    std::vector<Correspondence> all(source.size());
    std::vector<char> found(source.size(), 0);
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(source.size()); ++i) {
      std::uint32_t idx;
      float sq;
      if (index_->nearest(source[i].getVector3fMap(), 1, &idx, &sq) != 1) continue;
      all[i] = {std::uint32_t(i), idx, std::sqrt(sq)};
      found[i] = 1;
    }
    compact(all, found, out);
  }

 private:
  int threads_;
  std::unique_ptr<KnnIndex> index_;
};

class NearestFeatureSearch : public CorrespondenceSearch {
 public:
  NearestFeatureSearch(const FeatureWeights& w, int threads) : weights_(w), threads_(threadCount(threads)) {
    dims_ = 3 + (w.color > 0 ? 3 : 0) + (w.normal > 0 ? 3 : 0) + (w.curvature > 0 ? 1 : 0);
  }

  void setModel(const Cloud& model) override {
    model_ = &model;
    model_features_ = features(model);
    const flann::Matrix<float> data(model_features_.data(), model.size(), dims_);
    index_ = std::make_unique<flann::Index<flann::L2_Simple<float>>>(data, flann::KDTreeSingleIndexParams(15));
    index_->buildIndex();
  }

  void find(const Cloud& source, Correspondences& out) const override {
    out.clear();
    if (source.empty() || !index_) return;
    std::vector<float> queries = features(source);
    std::vector<std::size_t> indices(source.size());
    std::vector<float> distances(source.size());
    flann::Matrix<std::size_t> index_matrix(indices.data(), source.size(), 1);
    flann::Matrix<float> distance_matrix(distances.data(), source.size(), 1);
    flann::SearchParams search(flann::FLANN_CHECKS_UNLIMITED);
    search.cores = threads_;
    index_->knnSearch(flann::Matrix<float>(queries.data(), source.size(), dims_), index_matrix, distance_matrix, 1, search);
    for (std::size_t i = 0; i < source.size(); ++i) {
      const std::uint32_t t = static_cast<std::uint32_t>(indices[i]);
      if (indices[i] >= model_->size()) continue;
      out.push_back({std::uint32_t(i), t, ((*model_)[t].getVector3fMap() - source[i].getVector3fMap()).norm()});
    }
  }

 private:
  // Row-major weighted vectors; non-finite normals or curvature count as zero, so that such
  // points are still matched by the other dimensions.
  std::vector<float> features(const Cloud& cloud) const {
    std::vector<float> f(cloud.size() * dims_);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Point& p = cloud[i];
      float* row = &f[i * dims_];
      *row++ = p.x;
      *row++ = p.y;
      *row++ = p.z;
      if (weights_.color > 0) {
        const Eigen::Vector3f lab = srgbToLab(p.r, p.g, p.b) * float(weights_.color);
        for (int c = 0; c < 3; ++c) *row++ = lab[c];
      }
      if (weights_.normal > 0) {
        const bool finite = std::isfinite(p.normal_x);
        *row++ = finite ? p.normal_x * float(weights_.normal) : 0.0f;
        *row++ = finite ? p.normal_y * float(weights_.normal) : 0.0f;
        *row++ = finite ? p.normal_z * float(weights_.normal) : 0.0f;
      }
      if (weights_.curvature > 0) *row++ = std::isfinite(p.curvature) ? p.curvature * float(weights_.curvature) : 0.0f;
    }
    return f;
  }

  FeatureWeights weights_;
  int threads_;
  std::size_t dims_;
  const Cloud* model_ = nullptr;
  std::vector<float> model_features_;
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> index_;
};

}  // namespace

std::unique_ptr<CorrespondenceSearch> makeNearestPointSearch(int threads) {
  return std::make_unique<NearestPointSearch>(threads);
}

std::unique_ptr<CorrespondenceSearch> makeNearestFeatureSearch(const FeatureWeights& weights, int threads) {
  return std::make_unique<NearestFeatureSearch>(weights, threads);
}

}  // namespace kitchenmap
