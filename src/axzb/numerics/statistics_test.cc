#include "axzb/numerics/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace axzb {
namespace {

TEST(Median, OddEvenAndEmpty) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(Median({})));
}

// Published quantiles (Abramowitz and Stegun, table 26.8) for even and odd
// degrees of freedom.
TEST(ChiSquare, QuantilesOfTheTables) {
  EXPECT_NEAR(ChiSquareQuantile(1, 0.95), 3.841459, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(2, 0.99), 9.210340, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(3, 0.5), 2.365974, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(6, 0.5), 5.348121, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(6, 0.999), 22.457744, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(12, 0.99), 26.216967, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(60, 0.99), 88.379419, 1e-5);
}

TEST(ChiSquare, CdfInvertsTheQuantileAndIsMonotone) {
  for (int dof : {1, 2, 5, 6, 11, 30}) {
    double previous = 0.0;
    for (double x = 0.1; x < 80.0; x *= 1.3) {
      const double p = ChiSquareCdf(dof, x);
      EXPECT_GE(p, previous) << dof << " " << x;
      previous = p;
    }
    for (double p : {0.01, 0.5, 0.9, 0.999}) {
      EXPECT_NEAR(ChiSquareCdf(dof, ChiSquareQuantile(dof, p)), p, 1e-10) << dof << " " << p;
    }
  }
  EXPECT_EQ(ChiSquareCdf(4, 0.0), 0.0);
}

}  // namespace
}  // namespace axzb
