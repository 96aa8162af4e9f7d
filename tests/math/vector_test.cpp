// The per-tick Vec helpers of dwell/math/vector.hpp (ForEachEntry, CopyVec, Distance,
// ZeroEntries, AllFiniteEntries) against the Eigen operations they replace:
// exactly equal results for every size 0..kMaxStateDim, aliasing included.
// Values come from a seeded std::mt19937_64.

#include "dwell/math/vector.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace dwell {
namespace {

Vec RandomVec(Eigen::Index n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> value(-10.0, 10.0);
  Vec v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = value(rng);
  return v;
}

TEST(ForEachEntry, VisitsEachIndexOnceInOrder) {
  for (Eigen::Index n = 0; n <= kMaxStateDim; ++n) {
    std::vector<Eigen::Index> seen;
    ForEachEntry(n, [&](Eigen::Index i) { seen.push_back(i); });
    ASSERT_EQ(static_cast<Eigen::Index>(seen.size()), n);
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
  }
}

TEST(CopyVec, EqualsEigenAssignment) {
  std::mt19937_64 rng(20261212);
  for (Eigen::Index n = 0; n <= kMaxStateDim; ++n) {
    const Vec src = RandomVec(n, rng);
    Vec dst = RandomVec(kMaxStateDim - n, rng);  // a different size before the copy
    CopyVec(src, dst);
    const Vec by_eigen = src;
    ASSERT_EQ(dst.size(), n);
    EXPECT_TRUE(dst == by_eigen);
    CopyVec(dst, dst);  // dst may be src
    EXPECT_TRUE(dst == src);
  }
}

TEST(Distance, IsTheEuclideanNormOfTheDifference) {
  std::mt19937_64 rng(3);
  for (Eigen::Index n = 0; n <= kMaxStateDim; ++n) {
    const Vec a = RandomVec(n, rng), b = RandomVec(n, rng);
    EXPECT_DOUBLE_EQ(Distance(a, b), (a - b).norm());  // summation order may differ in the last bit
    EXPECT_EQ(Distance(a, a), 0.0);
  }
}

TEST(ZeroEntries, EqualsSetZero) {
  std::mt19937_64 rng(7);
  for (Eigen::Index n = 0; n <= kMaxStateDim; ++n) {
    Vec v = RandomVec(kMaxStateDim, rng);
    ZeroEntries(n, v);
    Vec expected = RandomVec(1, rng);
    expected.setZero(n);
    ASSERT_EQ(v.size(), n);
    EXPECT_TRUE(v == expected);
  }
}

TEST(AllFiniteEntries, EqualsAllFinite) {
  std::mt19937_64 rng(11);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::denorm_min(), 0.0};
  for (Eigen::Index n = 0; n <= kMaxStateDim; ++n) {
    Vec v = RandomVec(n, rng);
    EXPECT_EQ(AllFiniteEntries(v), v.allFinite());
    for (Eigen::Index i = 0; i < n; ++i) {
      for (const double s : specials) {
        Vec w = v;
        w[i] = s;
        EXPECT_EQ(AllFiniteEntries(w), w.allFinite()) << "n = " << n << ", entry " << i << " = " << s;
      }
    }
  }
}

}  // namespace
}  // namespace dwell
