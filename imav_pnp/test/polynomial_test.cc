#include "imav_pnp/polynomial.h"

#include <gtest/gtest.h>

#include <random>

namespace imav::pnp {
namespace {

Polynomial FromRoots(const std::vector<double>& roots, double lead) {
  Polynomial p{lead};
  for (double r : roots) p = p * Polynomial{-r, 1.0};
  return p;
}

TEST(Polynomial, ArithmeticAndEvaluation) {
  const Polynomial a{1.0, 2.0}, b{-3.0, 0.0, 1.0};
  const Polynomial c = a * b;  // (1 + 2x)(x^2 - 3)
  EXPECT_EQ(c.degree, 3);
  for (double x : {-2.0, 0.0, 0.5, 3.0}) {
    EXPECT_DOUBLE_EQ(c(x), (1 + 2 * x) * (x * x - 3));
    EXPECT_DOUBLE_EQ((a - b)(x), 1 + 2 * x - (x * x - 3));
    EXPECT_DOUBLE_EQ(c.Derivative()(x), 2 * (x * x - 3) + (1 + 2 * x) * 2 * x);
  }
}

TEST(Polynomial, FindsKnownRealRootsUpToDegreeSeven) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int degree = 1; degree <= 7; ++degree) {
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> roots;
      for (int k = 0; k < degree; ++k) roots.push_back(u(rng));
      std::sort(roots.begin(), roots.end());
      bool separated = true;  // the check below needs distinct roots
      for (int k = 1; k < degree; ++k) separated = separated && roots[k] - roots[k - 1] > 1e-3;
      if (!separated) continue;
      const std::vector<double> found = RealRoots(FromRoots(roots, u(rng) > 0 ? 2.5 : -0.3));
      ASSERT_EQ(found.size(), roots.size()) << "degree " << degree;
      for (int k = 0; k < degree; ++k) EXPECT_NEAR(found[k], roots[k], 1e-8 * (1 + std::abs(roots[k])));
    }
  }
}

TEST(Polynomial, ComplexPairsGiveNoRootsAndDoubleRootsOneRoot) {
  // (x^2 + 1)(x^2 + 2x + 5)(x - 1.5): only 1.5 is real.
  const Polynomial p = Polynomial{1, 0, 1} * Polynomial{5, 2, 1} * Polynomial{-1.5, 1};
  const auto r = RealRoots(p);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0], 1.5, 1e-12);
  const auto d = RealRoots(FromRoots({2.0, 2.0, -1.0}, 1.0));  // double root at 2
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0], -1.0, 1e-12);
  EXPECT_NEAR(d[1], 2.0, 1e-6);
  EXPECT_TRUE(RealRoots(Polynomial{3.0}).empty());
  EXPECT_TRUE(RealRoots(Polynomial{0.0, 0.0}).empty());
}

TEST(Polynomial, RootsInAnIntervalAreThoseOfTheWholeLineInside) {
  const Polynomial p = FromRoots({-3.0, -1.0, 0.5, 2.0, 4.0}, 1.5);
  const auto r = RealRoots(p, -1.0, 3.0);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0], -1.0, 1e-12);
  EXPECT_NEAR(r[1], 0.5, 1e-12);
  EXPECT_NEAR(r[2], 2.0, 1e-12);
  EXPECT_TRUE(RealRoots(p, 5.0, 9.0).empty());
}

TEST(Polynomial, VanishingLeadingCoefficientLowersTheDegree) {
  Polynomial p{-2.0, 1.0, 0.0, 1e-300};  // effectively x - 2
  const auto r = RealRoots(p);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0], 2.0, 1e-12);
}

}  // namespace
}  // namespace imav::pnp
