#include "stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

namespace evoik::bench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double mean(const std::vector<double>& x) {
  if (x.empty()) return kNaN;
  // Kahan-free but in long double: the samples here are at most ~10^6 values.
  long double s = 0;
  for (double v : x) s += v;
  return static_cast<double>(s / static_cast<long double>(x.size()));
}

double percentile_sorted(const std::vector<double>& x, double p) {
  if (x.empty() || std::isnan(p)) return kNaN;
  p = std::clamp(p, 0.0, 100.0);
  const double h = static_cast<double>(x.size() - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  const double frac = h - static_cast<double>(lo);
  if (frac == 0.0) return x[lo];
  return x[lo] + frac * (x[lo + 1] - x[lo]);
}

double percentile(std::vector<double> x, double p) {
  std::sort(x.begin(), x.end());
  return percentile_sorted(x, p);
}

double median(std::vector<double> x) { return percentile(std::move(x), 50.0); }

double success_rate(std::size_t successes, std::size_t trials) {
  if (trials == 0) return kNaN;
  return static_cast<double>(successes) / static_cast<double>(trials);
}

Summary summarize(std::vector<double> x) {
  Summary s;
  s.count = x.size();
  std::sort(x.begin(), x.end());
  s.mean = mean(x);
  s.min = percentile_sorted(x, 0);
  s.p50 = percentile_sorted(x, 50);
  s.p95 = percentile_sorted(x, 95);
  s.max = percentile_sorted(x, 100);
  return s;
}

const std::vector<PaperTable2>& paper_table2() {
  // Table II(a)-(d), "Average of 20x20 tests", proposed / parallel method.
  static const std::vector<PaperTable2> t = {
      {"puma560", 17.48, 28.11},
      {"kuka", 15.49, 33.84},
      {"pa10-7c", 26.57, 42.28},
      {"scara", 11.79, 22.75},
  };
  return t;
}

std::optional<double> paper_mean_generations(const std::string& robot, int parents) {
  for (const auto& r : paper_table2()) {
    if (robot != r.robot) continue;
    if (parents == 4) return r.proposed;
    if (parents == 1) return r.parallel;
  }
  return std::nullopt;
}

std::optional<double> PaperComparison::ratio() const {
  if (!paper || *paper == 0.0) return std::nullopt;
  return measured / *paper;
}

std::optional<double> PaperComparison::relative_difference() const {
  const auto r = ratio();
  if (!r) return std::nullopt;
  return *r - 1.0;
}

PaperComparison compare_with_paper(const std::string& robot, int parents, double measured_mean) {
  PaperComparison c;
  c.robot = robot;
  c.parents = parents;
  c.measured = measured_mean;
  c.paper = paper_mean_generations(robot, parents);
  return c;
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string fmt(const std::optional<double>& v, int digits) { return v ? fmt(*v, digits) : "n/a"; }

}  // namespace evoik::bench
