// NormBound decides `norm <= limit` on the squared norm exactly as the square root would,
// including for squared norms a few ulps either side of the bound.
#include "swarmsweep/world/norm_bound.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace swarmsweep::world {
namespace {

void expect_as_the_root(double limit, double q) {
  const NormBound bound(limit);
  EXPECT_EQ(bound.within(q), std::sqrt(q) <= limit) << "limit " << limit << ", q " << q;
  EXPECT_EQ(bound.exceeds(q), std::sqrt(q) > limit) << "limit " << limit << ", q " << q;
}

TEST(NormBound, AgreesWithTheRootAroundTheBoundOfRandomLimits) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-8, 8);
  for (int i = 0; i < 20000; ++i) {
    const double limit = std::pow(10.0, exponent(rng));
    double q = limit * limit;
    for (int k = 0; k < 4; ++k) q = std::nextafter(q, 0.0);
    for (int k = 0; k < 9; ++k, q = std::nextafter(q, INFINITY)) expect_as_the_root(limit, q);
  }
}

TEST(NormBound, AgreesWithTheRootOnTheWorldsOwnLimits) {
  // The paper's speed cap, a sub-step's acceleration cap (2 m/s^2 x 0.01 s) and the sampling rule.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> component(-4, 4);
  for (const double limit : {3.0, 2.0 * 0.01, 1.0 * (1 + 0.01)}) {
    for (int i = 0; i < 100000; ++i) {
      const double x = component(rng) * limit, y = component(rng) * limit;
      expect_as_the_root(limit, x * x + y * y);
    }
  }
}

TEST(NormBound, EdgeCasesAsTheRoot) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double limit : {0.0, -1.0, inf, nan, std::numeric_limits<double>::max(), 1e-310}) {
    for (const double q : {0.0, 1e-320, 1.0, 1e300, std::numeric_limits<double>::max(), inf, nan}) {
      expect_as_the_root(limit, q);
    }
  }
}

}  // namespace
}  // namespace swarmsweep::world
