#pragma once
// evoik-bench report: the quick version of every experiment, one Markdown file.
#include <cstdint>
#include <string>

#include "experiments.hpp"

namespace evoik::bench {

/// Sizes of the quick runs (also used by each subcommand's --quick).
struct QuickSizes {
  int table2_targets = 20, table2_seeds = 5;
  int printed_rows_seeds = 20;  ///< Table II's printed rows: four targets per robot, so the full size
  int figures_targets = 10, figures_seeds = 4;
  double figures_noise_step = 0.25;
  int peers_targets = 40, peers_batch = 2000, peers_opencl_latency = 10;
  int throughput_batch = 10000, throughput_repeat = 3;
  int solutions_targets = 20, solutions_asked = 8;
  int max_generations = 1000;
  /// The smallest sizes that still run every code path (smoke tests).
  static QuickSizes tiny();
};

struct ReportConfig {
  std::string out_dir;
  std::uint64_t seed = 1;
  BackendChoice backend;        ///< OpenCL device; precision of both backends' rows (empty: each one's default)
  bool opencl = true;           ///< include OpenCL rows when a device works
  std::string command_line;     ///< how this report was asked for
  QuickSizes sizes;
};

/// Writes NAME.csv and NAME.json for an experiment's rows into dir.
void save_table2(const std::vector<Table2Row>& rows, const std::string& dir);
void save_printed_rows(const std::vector<PrintedRowResult>& rows, const std::string& dir);
void save_peers(const std::vector<PeerRow>& rows, const std::vector<std::string>& notes, const std::string& dir);
void save_throughput(const std::vector<ThroughputRow>& rows, const std::string& dir);
/// figures.json and, through write_figures, figN.csv/.gp/.png; returns the PNGs.
std::vector<std::string> save_figures(const std::vector<FigurePoint>& points, const std::string& dir, std::string* message);
/// opencl / threads solves per second when both backends are in the rows.
std::optional<double> opencl_to_threads_ratio(const std::vector<ThroughputRow>& rows);
/// What `throughput --json` prints and throughput.json holds: {"rows": [...],
/// "opencl_to_threads": ratio, or null without both backends}.
nlohmann::json throughput_document(const std::vector<ThroughputRow>& rows);

/// The machine: CPU model from /proc/cpuinfo and the logical core count.
std::string cpu_model();
int cpu_cores();
/// /proc/loadavg's 1, 5 and 15 minute averages, or "unknown".
std::string load_average();

/// Runs everything, writes DIR/report.md with its CSV/JSON/PNG files; returns
/// the report's JSON summary.
nlohmann::json run_report(const ReportConfig& config);

}  // namespace evoik::bench
