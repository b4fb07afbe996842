#pragma once
// Statistics used by evoik-bench: means, medians, percentiles, success rates
// and the comparison with the paper's Table II.
//
// Percentile definition (stated once, used everywhere): linear interpolation
// between closest ranks, Hyndman & Fan type 7 (numpy's default). For sorted
// values x[0..N-1] and p in [0, 100]:
//   h = (N - 1) * p / 100,  P(p) = x[floor h] + (h - floor h) * (x[floor h + 1] - x[floor h]).
// P(0) is the minimum, P(100) the maximum, P(50) the median (the mean of the
// two middle values for even N). An empty sample gives NaN (written as null in
// JSON and as an empty cell in CSV).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace evoik::bench {

/// Arithmetic mean; NaN for an empty sample.
double mean(const std::vector<double>& x);
/// Type-7 percentile of an unsorted sample, p in [0, 100] (clamped); NaN when empty.
double percentile(std::vector<double> x, double p);
/// Same, for a sample already sorted ascending.
double percentile_sorted(const std::vector<double>& sorted, double p);
double median(std::vector<double> x);
/// successes / trials; NaN when trials == 0.
double success_rate(std::size_t successes, std::size_t trials);

/// The usual summary of a sample.
struct Summary {
  std::size_t count = 0;
  double mean = 0, min = 0, p50 = 0, p95 = 0, max = 0;
};
Summary summarize(std::vector<double> x);

/// The paper's Table II averages (20 targets x 20 runs, m = 24, 1 mm / 0.5 deg).
struct PaperTable2 {
  const char* robot;
  double proposed;  ///< u = 4, the paper's method
  double parallel;  ///< u = 1, the predecessor's "parallel method" [1]
};
const std::vector<PaperTable2>& paper_table2();
/// The paper's mean generations for a robot and u (4: proposed, 1: parallel
/// method); empty for any other robot or u.
std::optional<double> paper_mean_generations(const std::string& robot, int parents);

/// A row comparing a measured mean with the paper's.
struct PaperComparison {
  std::string robot;
  int parents = 0;
  double measured = 0;
  std::optional<double> paper;
  /// measured / paper; empty when the paper has no value (or it is 0).
  std::optional<double> ratio() const;
  /// (measured - paper) / paper, e.g. -0.25 for 25 % fewer generations.
  std::optional<double> relative_difference() const;
};
PaperComparison compare_with_paper(const std::string& robot, int parents, double measured_mean);

/// Formats a number for tables: fixed with `digits` decimals, "n/a" for NaN or empty.
std::string fmt(double v, int digits);
std::string fmt(const std::optional<double>& v, int digits);

}  // namespace evoik::bench
