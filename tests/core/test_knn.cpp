// Neighbour search against brute force: exact results whatever the order, bounds and threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <random>

#include "core/knn.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

// Points on a few noisy planes plus a sparse scatter: clustered like real scans.
Cloud clusteredCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    Point p;
    const int kind = static_cast<int>(i % 4);
    if (kind == 0) p.getVector3fMap() = Eigen::Vector3f(u(rng), u(rng), noise(rng));
    if (kind == 1) p.getVector3fMap() = Eigen::Vector3f(noise(rng) + 0.5f, u(rng), u(rng));
    if (kind == 2) p.getVector3fMap() = Eigen::Vector3f(u(rng) * 0.2f, 0.3f + noise(rng), u(rng) * 0.2f);
    if (kind == 3) p.getVector3fMap() = Eigen::Vector3f(u(rng) * 3, u(rng) * 3, u(rng) * 3);
    c.push_back(p);
  }
  c.push_back(c[10]);  // an exact duplicate
  return c;
}

// Squared distances from `query` to every point, ascending, computed as the tree computes them.
std::vector<float> bruteForceDistances(const Cloud& c, const Eigen::Vector3f& query) {
  std::vector<float> d;
  for (const Point& q : c) {
    const float dx = query.x() - q.x, dy = query.y() - q.y, dz = query.z() - q.z;
    d.push_back(dx * dx + dy * dy + dz * dz);
  }
  std::sort(d.begin(), d.end());
  return d;
}

class AllNeighbourhoods : public ::testing::TestWithParam<std::tuple<std::size_t, int>> {};

TEST_P(AllNeighbourhoods, EqualBruteForce) {
  const auto [k, threads] = GetParam();
  const Cloud c = clusteredCloud(3000, 7);
  const KnnIndex index(c, threads);
  std::vector<std::vector<float>> got(c.size());
  std::vector<int> visits(c.size(), 0);
  forEachNeighbourhood(index, k, 0.0f, threads, "test",
                       [&](std::size_t i, const std::uint32_t* idx, const float* sq, std::size_t n) {
                         got[i].assign(sq, sq + n);
                         std::sort(got[i].begin(), got[i].end());
                         ++visits[i];
                         for (std::size_t j = 0; j < n; ++j) {
                           const float dx = c[i].x - c[idx[j]].x, dy = c[i].y - c[idx[j]].y, dz = c[i].z - c[idx[j]].z;
                           EXPECT_EQ(sq[j], dx * dx + dy * dy + dz * dz);
                         }
                       });
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(visits[i], 1);
    std::vector<float> truth = bruteForceDistances(c, c[i].getVector3fMap());
    truth.resize(k);
    ASSERT_EQ(got[i], truth) << "point " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(KAndThreads, AllNeighbourhoods,
                         ::testing::Combine(::testing::Values(1, 5, 20, 51), ::testing::Values(1, 2)),
                         [](const auto& info) {
                           return "k" + std::to_string(std::get<0>(info.param)) + "_threads" + std::to_string(std::get<1>(info.param));
                         });

TEST(KnnIndex, SingleQueriesAreSortedAndExact) {
  const Cloud c = clusteredCloud(2000, 3);
  const KnnIndex index(c);
  std::vector<std::uint32_t> idx;
  std::vector<float> sq;
  for (std::size_t i = 0; i < c.size(); i += 37) {
    const Eigen::Vector3f query(c[i].x + 0.01f, c[i].y, c[i].z);
    index.nearest(query, 10, idx, sq);
    ASSERT_EQ(idx.size(), 10u);
    EXPECT_TRUE(std::is_sorted(sq.begin(), sq.end()));
    const std::vector<float> truth = bruteForceDistances(c, query);
    for (int j = 0; j < 10; ++j) EXPECT_EQ(sq[j], truth[j]);
  }
}

TEST(KnnIndex, RadiusSearchFindsEveryPointInside) {
  const Cloud c = clusteredCloud(2000, 5);
  const KnnIndex index(c);
  std::vector<std::uint32_t> idx;
  std::vector<float> sq;
  for (std::size_t i = 0; i < c.size(); i += 41) {
    index.withinRadius(c[i].getVector3fMap(), 0.05f, idx, sq);
    const std::vector<float> truth = bruteForceDistances(c, c[i].getVector3fMap());
    const auto inside = static_cast<std::size_t>(std::upper_bound(truth.begin(), truth.end(), 0.05f * 0.05f) - truth.begin());
    EXPECT_EQ(idx.size(), inside);
    EXPECT_TRUE(std::is_sorted(sq.begin(), sq.end()));
  }
}

TEST(KnnIndex, FewerPointsThanK) {
  const Cloud c = test::planeGrid(2, 0.1f);
  const KnnIndex index(c);
  std::vector<std::uint32_t> idx;
  std::vector<float> sq;
  index.nearest(Eigen::Vector3f::Zero(), 10, idx, sq);
  EXPECT_EQ(idx.size(), 4u);
  std::size_t visits = 0;
  forEachNeighbourhood(index, 10, 0.0f, 2, "test", [&](std::size_t, const std::uint32_t*, const float*, std::size_t n) {
    EXPECT_EQ(n, 4u);
    ++visits;
  });
  EXPECT_EQ(visits, 4u);
}

}  // namespace
}  // namespace kitchenmap
