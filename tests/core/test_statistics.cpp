// Order statistics and the binomial tail against values computed by hand.
#include <gtest/gtest.h>

#include "core/statistics.h"

namespace kitchenmap {
namespace {

TEST(Statistics, TheMedianIsTheUpperMiddleValue) {
  EXPECT_EQ(median(std::vector<int>{5, 1, 4, 2}), 4);
  EXPECT_EQ(median(std::vector<int>{3, 9, 1}), 3);
  EXPECT_DOUBLE_EQ(quantile(std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}, 0.95), 1.0);
}

TEST(Statistics, TheBinomialTailSumsTheChancesOfKOrMore) {
  // 2 or more of 4 at p = 0.5: (6 + 4 + 1) / 16.
  EXPECT_NEAR(binomialTail(2, 4, 0.5), 11.0 / 16, 1e-12);
  // 2 or more of 7 at p = 0.07: 1 - 0.93^7 - 7 * 0.07 * 0.93^6.
  EXPECT_NEAR(binomialTail(2, 7, 0.07), 1 - std::pow(0.93, 7) - 7 * 0.07 * std::pow(0.93, 6), 1e-12);
  EXPECT_NEAR(binomialTail(3, 3, 0.1), 0.001, 1e-12);
  EXPECT_EQ(binomialTail(0, 5, 0.2), 1.0);
  EXPECT_EQ(binomialTail(6, 5, 0.2), 0.0);
  EXPECT_EQ(binomialTail(1, 5, 0.0), 0.0);
  EXPECT_EQ(binomialTail(5, 5, 1.0), 1.0);
}

}  // namespace
}  // namespace kitchenmap
