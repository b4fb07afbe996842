// evoik-bench statistics: exact values on small hand-computed samples.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bench/stats.hpp"

namespace eb = evoik::bench;

TEST(BenchStats, MeanOfSmallSamples) {
  EXPECT_DOUBLE_EQ(eb::mean({1, 2, 3, 4}), 2.5);
  EXPECT_DOUBLE_EQ(eb::mean({7}), 7.0);
  EXPECT_DOUBLE_EQ(eb::mean({-1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(eb::mean({0.1, 0.2, 0.3}), 0.2);
  EXPECT_TRUE(std::isnan(eb::mean({})));
}

TEST(BenchStats, MedianOddAndEven) {
  EXPECT_DOUBLE_EQ(eb::median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(eb::median({4, 1, 3, 2}), 2.5);  // mean of the two middle values
  EXPECT_DOUBLE_EQ(eb::median({5}), 5.0);
  EXPECT_DOUBLE_EQ(eb::median({2, 2, 2, 9}), 2.0);
  EXPECT_TRUE(std::isnan(eb::median({})));
}

TEST(BenchStats, PercentileType7HandComputed) {
  // x = 10, 20, 30, 40, 50 (N = 5): h = 4 p / 100
  const std::vector<double> x{50, 10, 40, 20, 30};
  EXPECT_DOUBLE_EQ(eb::percentile(x, 0), 10);
  EXPECT_DOUBLE_EQ(eb::percentile(x, 25), 20);    // h = 1
  EXPECT_DOUBLE_EQ(eb::percentile(x, 50), 30);    // h = 2
  EXPECT_DOUBLE_EQ(eb::percentile(x, 90), 46);    // h = 3.6: 40 + 0.6 * 10
  EXPECT_DOUBLE_EQ(eb::percentile(x, 95), 48);    // h = 3.8
  EXPECT_DOUBLE_EQ(eb::percentile(x, 100), 50);
  // x = 1, 2, 3, 4 (N = 4): h = 3 p / 100
  const std::vector<double> y{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(eb::percentile(y, 50), 2.5);   // h = 1.5
  EXPECT_DOUBLE_EQ(eb::percentile(y, 95), 3.85);  // h = 2.85
  EXPECT_DOUBLE_EQ(eb::percentile(y, 10), 1.3);   // h = 0.3
}

TEST(BenchStats, PercentileEdges) {
  EXPECT_TRUE(std::isnan(eb::percentile({}, 50)));
  EXPECT_TRUE(std::isnan(eb::percentile({}, 0)));
  EXPECT_TRUE(std::isnan(eb::percentile({}, 100)));
  for (double p : {0.0, 37.0, 95.0, 100.0}) EXPECT_DOUBLE_EQ(eb::percentile({4.5}, p), 4.5);
  // out-of-range p is clamped; NaN p gives NaN
  EXPECT_DOUBLE_EQ(eb::percentile({1, 2, 3}, -5), 1);
  EXPECT_DOUBLE_EQ(eb::percentile({1, 2, 3}, 250), 3);
  EXPECT_TRUE(std::isnan(eb::percentile({1, 2, 3}, std::nan(""))));
  // percentile 0 / 100 are min / max even with repeated values
  EXPECT_DOUBLE_EQ(eb::percentile({3, 3, 1, 9, 9}, 0), 1);
  EXPECT_DOUBLE_EQ(eb::percentile({3, 3, 1, 9, 9}, 100), 9);
}

TEST(BenchStats, PercentileSortedMatchesUnsorted) {
  const std::vector<double> s{1, 2, 4, 8, 16, 32};
  for (double p : {0.0, 5.0, 50.0, 63.0, 95.0, 100.0})
    EXPECT_DOUBLE_EQ(eb::percentile_sorted(s, p), eb::percentile({32, 1, 16, 2, 8, 4}, p)) << p;
}

TEST(BenchStats, SummaryOfSample) {
  const eb::Summary s = eb::summarize({5, 1, 4, 2, 3});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.p50, 3);
  EXPECT_DOUBLE_EQ(s.p95, 4.8);  // h = 3.8
  EXPECT_DOUBLE_EQ(s.max, 5);
  const eb::Summary e = eb::summarize({});
  EXPECT_EQ(e.count, 0u);
  EXPECT_TRUE(std::isnan(e.mean));
  EXPECT_TRUE(std::isnan(e.p95));
  EXPECT_TRUE(std::isnan(e.max));
}

TEST(BenchStats, SuccessRate) {
  EXPECT_DOUBLE_EQ(eb::success_rate(400, 400), 1.0);
  EXPECT_DOUBLE_EQ(eb::success_rate(3, 4), 0.75);
  EXPECT_DOUBLE_EQ(eb::success_rate(0, 7), 0.0);
  EXPECT_TRUE(std::isnan(eb::success_rate(0, 0)));
}

TEST(BenchStats, PaperTable2Values) {
  ASSERT_EQ(eb::paper_table2().size(), 4u);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("puma560", 4), 17.48);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("kuka", 4), 15.49);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("pa10-7c", 4), 26.57);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("scara", 4), 11.79);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("puma560", 1), 28.11);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("kuka", 1), 33.84);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("pa10-7c", 1), 42.28);
  EXPECT_DOUBLE_EQ(*eb::paper_mean_generations("scara", 1), 22.75);
  EXPECT_FALSE(eb::paper_mean_generations("ur5", 4));
  EXPECT_FALSE(eb::paper_mean_generations("puma560", 2));
}

TEST(BenchStats, PaperComparisonRatio) {
  const eb::PaperComparison c = eb::compare_with_paper("scara", 4, 11.79 / 2);
  ASSERT_TRUE(c.paper);
  EXPECT_DOUBLE_EQ(*c.ratio(), 0.5);
  EXPECT_DOUBLE_EQ(*c.relative_difference(), -0.5);
  const eb::PaperComparison k = eb::compare_with_paper("kuka", 1, 33.84 * 1.25);
  EXPECT_NEAR(*k.ratio(), 1.25, 1e-12);
  EXPECT_NEAR(*k.relative_difference(), 0.25, 1e-12);
  const eb::PaperComparison none = eb::compare_with_paper("panda", 4, 6);
  EXPECT_FALSE(none.paper);
  EXPECT_FALSE(none.ratio());
  EXPECT_FALSE(none.relative_difference());
}

TEST(BenchStats, Formatting) {
  EXPECT_EQ(eb::fmt(1.23456, 2), "1.23");
  EXPECT_EQ(eb::fmt(2.0, 0), "2");
  EXPECT_EQ(eb::fmt(std::nan(""), 2), "n/a");
  EXPECT_EQ(eb::fmt(std::optional<double>{}, 2), "n/a");
  EXPECT_EQ(eb::fmt(std::optional<double>{0.5}, 3), "0.500");
}
