#include "registration/rejection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/statistics.h"

namespace kitchenmap {
namespace {

void keepCloserThan(Correspondences& c, double max_distance) {
  c.erase(std::remove_if(c.begin(), c.end(), [&](const Correspondence& m) { return m.distance > max_distance; }),
          c.end());
}

class NoRejection : public CorrespondenceRejector {
 public:
  void reject(Correspondences&) override {}
  double maxDistance() const override { return std::numeric_limits<double>::infinity(); }
};

class DistanceRejection : public CorrespondenceRejector {
 public:
  explicit DistanceRejection(double max_distance) : max_distance_(max_distance) {}
  void reject(Correspondences& c) override { keepCloserThan(c, max_distance_); }
  double maxDistance() const override { return max_distance_; }

 private:
  double max_distance_;
};

class StatisticalRejection : public CorrespondenceRejector {
 public:
  explicit StatisticalRejection(double resolution) : resolution_(resolution) { reset(); }

  void reset() override { max_distance_ = 20.0 * resolution_; }

  void reject(Correspondences& c) override {
    keepCloserThan(c, max_distance_);
    if (c.size() < 2) return;
    double sum = 0, sum_sq = 0;
    for (const Correspondence& m : c) {
      sum += m.distance;
      sum_sq += double(m.distance) * m.distance;
    }
    const double n = double(c.size());
    const double mean = sum / n;
    const double sigma = std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
    const double d = resolution_;
    if (mean < d) max_distance_ = mean + 3 * sigma;
    else if (mean < 3 * d) max_distance_ = mean + 2 * sigma;
    else if (mean < 6 * d) max_distance_ = mean + sigma;
    else max_distance_ = medianDistance(c);
    keepCloserThan(c, max_distance_);
  }

  double maxDistance() const override { return max_distance_; }

 private:
  static double medianDistance(const Correspondences& c) {
    std::vector<float> d;
    d.reserve(c.size());
    for (const Correspondence& m : c) d.push_back(m.distance);
    return median(std::move(d));
  }

  double resolution_;
  double max_distance_ = 0;
};

class BorderRejection : public CorrespondenceRejector {
 public:
  BorderRejection(std::vector<bool> model_border, std::unique_ptr<CorrespondenceRejector> then)
      : border_(std::move(model_border)), then_(std::move(then)) {}
  void reset() override { then_->reset(); }
  void reject(Correspondences& c) override {
    c.erase(std::remove_if(c.begin(), c.end(),
                           [&](const Correspondence& m) { return m.target < border_.size() && border_[m.target]; }),
            c.end());
    then_->reject(c);
  }
  double maxDistance() const override { return then_->maxDistance(); }

 private:
  std::vector<bool> border_;
  std::unique_ptr<CorrespondenceRejector> then_;
};

}  // namespace

std::unique_ptr<CorrespondenceRejector> makeBorderRejection(std::vector<bool> model_border,
                                                            std::unique_ptr<CorrespondenceRejector> then) {
  return std::make_unique<BorderRejection>(std::move(model_border), std::move(then));
}

std::unique_ptr<CorrespondenceRejector> makeNoRejection() { return std::make_unique<NoRejection>(); }

std::unique_ptr<CorrespondenceRejector> makeDistanceRejection(double max_distance) {
  return std::make_unique<DistanceRejection>(max_distance);
}

std::unique_ptr<CorrespondenceRejector> makeStatisticalRejection(double resolution) {
  return std::make_unique<StatisticalRejection>(resolution);
}

}  // namespace kitchenmap
