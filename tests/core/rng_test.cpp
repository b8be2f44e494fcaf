#include "ctxmap/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace ctxmap::core {
namespace {

TEST(Rng, SameSeedAndStreamGiveTheSameSequence) {
  Rng a(42, 7), b(42, 7);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64()) << i;
  Rng c(42, 7), d(42, 7);
  for (int i = 0; i < 1001; ++i) ASSERT_EQ(c.normal(), d.normal()) << i;  // odd: uses the spare
  Rng e(5), f(5, 0);
  EXPECT_EQ(e.next_u64(), f.next_u64());
}

TEST(Rng, DifferentStreamsAndSeedsDiffer) {
  auto first = [](std::uint64_t seed, std::uint64_t stream) {
    Rng r(seed, stream);
    std::vector<std::uint64_t> v;
    for (int i = 0; i < 8; ++i) v.push_back(r.next_u64());
    return v;
  };
  std::set<std::vector<std::uint64_t>> seen;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 42ULL})
    for (std::uint64_t stream : {0ULL, 1ULL, 2ULL, 3ULL, 1000ULL}) seen.insert(first(seed, stream));
  EXPECT_EQ(seen.size(), 20u);
  // Neighbouring streams are not shifted copies of one another.
  const auto s0 = first(1, 0), s1 = first(1, 1);
  for (std::size_t i = 0; i + 1 < s0.size(); ++i) EXPECT_NE(s0[i + 1], s1[i]);
}

TEST(Rng, UniformInHalfOpenUnitInterval) {
  Rng r(123);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  constexpr int n = 100000;
  int buckets[10] = {};
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    ++buckets[static_cast<int>(u * 10)];
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  for (int b : buckets) EXPECT_NEAR(b, n / 10, 500);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
}

TEST(Rng, NormalMeanAndStd) {
  Rng r(2024, 3);
  constexpr int n = 100000;
  double sum = 0, sum2 = 0;
  int within_1sd = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    if (std::abs(x) < 1.0) ++within_1sd;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // Standard errors: mean 1/sqrt(n) = 0.0032, sd 1/sqrt(2n) = 0.0022.
  EXPECT_NEAR(mean, 0.0, 0.015);
  EXPECT_NEAR(sd, 1.0, 0.01);
  EXPECT_NEAR(within_1sd / double(n), 0.6827, 0.01);

  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(5.0, 0.5);
    s += x;
    s2 += x * x;
  }
  const double m = s / n;
  EXPECT_NEAR(m, 5.0, 0.01);
  EXPECT_NEAR(std::sqrt(s2 / n - m * m), 0.5, 0.005);
}

TEST(Rng, Bernoulli) {
  Rng r(9);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += r.bernoulli(0.25);
  EXPECT_NEAR(hits / 100000.0, 0.25, 0.01);
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(r.bernoulli(0.0));
    EXPECT_TRUE(r.bernoulli(1.0));
  }
}

TEST(Rng, MixIsAFixedFunction) {
  // splitmix64 finaliser: stable across platforms; distinct inputs give distinct outputs.
  EXPECT_EQ(Rng::mix(0), 0u);
  EXPECT_EQ(Rng::mix(1), Rng::mix(1));
  EXPECT_NE(Rng::mix(1), Rng::mix(2));
  EXPECT_EQ(Rng::mix(1), 0x5692161d100b05e5ULL);
}

}  // namespace
}  // namespace ctxmap::core
