#include "swarmsweep/hal/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmsweep {
namespace {

TEST(Random, SameSeedGivesTheSameStream) {
  hal::Random a(99), b(99);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next());
}

TEST(Random, DerivedStreamsOfDifferentAgentsDiffer) {
  auto a = hal::Random::derive(1, 0), b = hal::Random::derive(1, 1), c = hal::Random::derive(2, 0);
  const auto x = a.next();
  EXPECT_NE(x, b.next());
  EXPECT_NE(x, c.next());
}

TEST(Random, UniformStaysInRangeWithTheRightMean) {
  hal::Random r(5);
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform(-2, 3);
    ASSERT_GE(u, -2);
    ASSERT_LT(u, 3);
    sum += u;
  }
  // Mean 0.5, SD of the mean 5/sqrt(12 n) = 0.0046: five SDs.
  EXPECT_NEAR(sum / n, 0.5, 0.023);
}

TEST(Random, NormalHasTheRequestedMeanAndSpread) {
  hal::Random r(8);
  double sum = 0, sq = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(1.0, 2.0);
    sum += x;
    sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 1.0, 0.032);  // 5 SDs of the mean (2/sqrt(n))
  EXPECT_NEAR(std::sqrt(sq / n - mean * mean), 2.0, 0.03);
}

}  // namespace
}  // namespace swarmsweep
