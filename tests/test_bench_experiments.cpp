// evoik-bench experiment plumbing at tiny sizes: targets, verification, the
// KDL chain, the JSON shape of table2. No timing assertions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>

#include "bench/common.hpp"
#include "bench/experiments.hpp"
#include "bench/random_chains.hpp"
#include "bench/kdl_peer.hpp"
#include "bench/report.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"
#include "test_helpers.hpp"

namespace eb = evoik::bench;

TEST(BenchTargets, DeterministicWithinLimitsAndPerRobot) {
  for (const std::string& name : eb::peer_robots()) {
    const evoik::RobotModel robot = evoik::load_robot(name);
    const auto a = eb::make_targets(robot, 8, 42);
    const auto b = eb::make_targets(robot, 8, 42);
    const auto c = eb::make_targets(robot, 8, 43);
    ASSERT_EQ(a.size(), 8u);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_TRUE(robot.within_limits(a[i].joints)) << name;
      EXPECT_EQ(a[i].joints, b[i].joints) << name;
      EXPECT_POSE_NEAR(a[i].pose, evoik::tool_pose(robot, a[i].joints), 1e-12, 1e-12);
    }
    EXPECT_NE(a[0].joints, c[0].joints) << name;
  }
}

TEST(BenchTargets, ToleranceLabels) {
  EXPECT_EQ(eb::paper_tolerance().label(), "1mm/0.5deg");
  EXPECT_EQ(eb::tight_tolerance().label(), "1e-5m/1e-5rad");
  EXPECT_DOUBLE_EQ(eb::tight_tolerance().position_mm, 0.01);
  EXPECT_NEAR(eb::tight_tolerance().orientation_deg, 0.000572958, 1e-9);
}

TEST(BenchVerify, PoseErrorAndLimitsModTwoPi) {
  const evoik::RobotModel robot = evoik::load_robot("puma560");
  const auto t = eb::make_targets(robot, 1, 7).front();
  const eb::PoseError zero = eb::pose_error(robot, t.joints, t.pose);
  EXPECT_NEAR(zero.position_mm, 0, 1e-9);
  EXPECT_NEAR(zero.orientation_deg, 0, 1e-6);
  EXPECT_TRUE(eb::within(zero, eb::tight_tolerance()));
  EXPECT_FALSE(eb::within({2.0, 0.1}, eb::paper_tolerance()));
  EXPECT_FALSE(eb::within({0.5, 0.6}, eb::paper_tolerance()));
  EXPECT_TRUE(std::isinf(eb::pose_error(robot, Eigen::VectorXd::Zero(3), t.pose).position_mm));
  // joint 1 of the Puma is limited to +-160 deg: +-360 deg more is the same pose
  Eigen::VectorXd q = t.joints;
  q[0] += 2 * M_PI;
  EXPECT_FALSE(robot.within_limits(q));
  EXPECT_TRUE(eb::within_limits_mod_2pi(robot, q));
  q[0] = 170 * M_PI / 180;
  EXPECT_FALSE(eb::within_limits_mod_2pi(robot, q));
}

TEST(BenchKdl, ChainMatchesEvoikForwardKinematics) {
  if (!eb::kdl_built()) GTEST_SKIP() << eb::kdl_description();
  for (const std::string& name : eb::peer_robots()) {
    const evoik::RobotModel robot = evoik::load_robot(name);
    for (const auto& t : eb::make_targets(robot, 5, 3))
      EXPECT_POSE_NEAR(eb::kdl_tool_pose(robot, t.joints), t.pose, 1e-9, 1e-9) << name;
  }
  // the chains experiment's robots: prismatic joints anywhere, both conventions, tools
  for (int n : {1, 2, 5, 7, 12})
    for (int k = 0; k < 4; ++k) {
      const evoik::RobotModel robot = eb::random_chain(1, n, k);
      for (const auto& t : eb::make_targets(robot, 3, 3))
        EXPECT_POSE_NEAR(eb::kdl_tool_pose(robot, t.joints), t.pose, 1e-9, 1e-9) << robot.name() << " " << robot.joint_types_string();
    }
  // a base: KDL's chain starts with it as a fixed segment
  for (const char* convention : {"standard", "modified"}) {
    const evoik::RobotModel robot = evoik::parse_robot_yaml(
        std::string("name: based\nconvention: ") + convention +
            "\nunits: {length: m, angle: deg}\njoints:\n"
            "  - {type: revolute, a: 0.3, alpha: 90, d: 0.2, theta: 10, min: -170, max: 170}\n"
            "  - {type: prismatic, a: 0.1, alpha: -90, d: 0.1, theta: 0, min: 0, max: 0.5}\n"
            "  - {type: revolute, a: 0.2, alpha: 0, d: 0, theta: 0}\n"
            "tool: {xyz: [0, 0, 0.1]}\nbase: {xyz: [1, -2, 0.5], zyx: [30, 180, -45]}\n",
        "based");
    for (const auto& t : eb::make_targets(robot, 5, 3)) EXPECT_POSE_NEAR(eb::kdl_tool_pose(robot, t.joints), t.pose, 1e-9, 1e-9) << convention;
  }
}

TEST(BenchKdl, SolversFindAnEasyTarget) {
  if (!eb::kdl_built()) GTEST_SKIP() << eb::kdl_description();
  const evoik::RobotModel robot = evoik::load_robot("kuka");
  // a target a small step away from a regular configuration
  Eigen::VectorXd q0(6);
  q0 << 0.3, -0.4, 0.5, 0.2, 0.6, -0.3;
  Eigen::VectorXd q1 = q0;
  q1.array() += 0.05;
  const Eigen::Isometry3d target = evoik::tool_pose(robot, q1);
  for (auto& s : eb::make_kdl_solvers(robot, eb::paper_tolerance(), 500)) {
    Eigen::VectorXd q;
    s->solve(target, q0, q);
    EXPECT_TRUE(eb::within(eb::pose_error(robot, q, target), eb::paper_tolerance())) << s->name();
    EXPECT_FALSE(s->settings().empty());
  }
}

TEST(BenchTable2, TinyRunHasTheDocumentedJsonShape) {
  eb::Table2Config c;
  c.robots = {"scara"};
  c.targets = 2;
  c.seeds = 1;
  c.run.max_generations = 300;
  eb::Progress::set_quiet(true);
  const auto rows = eb::run_table2(c);
  // paper u=4, paper u=1, evoik u=4, evoik u=1, evoik u=4 tight
  ASSERT_EQ(rows.size(), 5u);
  const nlohmann::json j = eb::table2_json(rows);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 5u);
  for (const char* key : {"robot", "method", "parents", "trials", "success_rate", "mean_generations",
                          "paper_mean_generations", "mean_position_error_mm", "mean_orientation_error_deg",
                          "median_time_us", "p95_time_us", "tolerance"})
    for (const auto& o : j) EXPECT_TRUE(o.contains(key)) << key;
  EXPECT_EQ(j[0]["robot"], "scara");
  EXPECT_EQ(j[0]["method"], "paper");
  EXPECT_EQ(j[0]["parents"], 4);
  EXPECT_EQ(j[0]["trials"], 2);
  EXPECT_DOUBLE_EQ(j[0]["paper_mean_generations"].get<double>(), 11.79);
  EXPECT_DOUBLE_EQ(j[1]["paper_mean_generations"].get<double>(), 22.75);
  EXPECT_TRUE(j[4]["paper_mean_generations"].is_null());
  EXPECT_EQ(j[4]["tolerance"], "1e-5m/1e-5rad");
  for (const auto& r : rows) {
    EXPECT_EQ(r.stats.trials, 2u);
    EXPECT_EQ(r.stats.generations.size(), 2u);
    EXPECT_EQ(r.stats.time_us.size(), 2u);
    EXPECT_EQ(r.stats.unverified, 0u);
  }
  const std::string csv = eb::table2_csv(rows);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
}

/// The cells of one CSV line (RFC 4180 quotes).
std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += line[++i];
    else if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) cells.emplace_back();
    else cells.back() += ch;
  }
  return cells;
}

/// A header and `rows` lines, each with as many cells as the header.
void expect_rectangular_csv(const std::string& csv, std::size_t rows) {
  std::istringstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::size_t n = csv_cells(line).size();
  std::size_t count = 0;
  while (std::getline(in, line)) {
    ++count;
    EXPECT_EQ(csv_cells(line).size(), n) << line;
  }
  EXPECT_EQ(count, rows);
}

// Time budgets: a budget nothing reaches solves every target (verified), one
// over before the first generation ends leaves evoik one generation each and
// KDL one attempt each, and their successes count as late, not solved; every
// row counts every target.
TEST(BenchBudget, BudgetsBoundTheSolvesAndEveryAnswerIsChecked) {
  eb::BudgetConfig c;
  c.robots = {"scara"};
  c.targets = 6;
  c.budgets_us = {1e-3, 1e7};
  c.tolerances = {eb::paper_tolerance()};
  eb::Progress::set_quiet(true);
  const auto rows = eb::run_budget(c);
  const std::size_t per_budget = eb::kdl_built() ? 3 : 1;
  ASSERT_EQ(rows.size(), 2 * per_budget);
  for (const auto& r : rows) {
    EXPECT_EQ(r.stats.trials, 6u) << r.solver;
    EXPECT_EQ(r.stats.time_us.size(), 6u) << r.solver;
    if (r.budget_us < 1) {
      for (double g : r.stats.generations) EXPECT_EQ(g, 1.0) << r.solver << ": one generation or attempt";
    }
  }
  EXPECT_EQ(rows[per_budget].solver, "evoik");
  EXPECT_EQ(rows[per_budget].stats.successes, 6u) << "no budget to run out: every target solved";
  for (std::size_t i = 0; i < per_budget; ++i)
    EXPECT_EQ(rows[i].stats.successes, 0u) << rows[i].solver << ": nothing comes within a nanosecond";
  EXPECT_EQ(rows[per_budget].late, 0) << "nothing comes after a budget of 10 s";
  const nlohmann::json j = eb::budget_json(rows);
  for (const char* key : {"robot", "tolerance", "solver", "settings", "budget_us", "targets", "solved", "success_rate", "time_us"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  expect_rectangular_csv(eb::budget_csv(rows), rows.size());
}

// Random chains: one row per size, tolerance and solver, every target of
// every chain counted; evoik's answers checked (a wrong one would count as
// unverified); KDL's LMA, which ignores limits, is checked modulo whole turns,
// and its answers outside the limits are counted apart.
TEST(BenchChains, EverySizeToleranceAndSolverCountsEveryTarget) {
  eb::ChainsConfig c;
  c.sizes = {1, 4, 8};
  c.chains = 2;
  c.targets = 3;
  c.kdl_max_iterations = 50;
  eb::Progress::set_quiet(true);
  const auto rows = eb::run_chains(c);
  const std::size_t per = eb::kdl_built() ? 3 : 1;
  ASSERT_EQ(rows.size(), c.sizes.size() * c.tolerances.size() * per);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    EXPECT_EQ(r.dof, c.sizes[i / (per * c.tolerances.size())]) << i;
    EXPECT_EQ(r.stats.trials, 6u) << r.solver << " " << r.dof;
    EXPECT_EQ(r.stats.time_us.size(), 6u) << r.solver;
    if (i % per == 0) {
      EXPECT_EQ(r.solver, "evoik");
      EXPECT_EQ(r.stats.successes, 6u) << r.dof << " joints " << r.tolerance;
      EXPECT_EQ(r.stats.unverified, 0u);
      EXPECT_EQ(r.stats.generations.size(), 6u);
    } else {
      EXPECT_TRUE(r.stats.generations.empty()) << r.solver;
      EXPECT_EQ(r.stats.ok.size(), 6u) << r.solver;
    }
  }
  const nlohmann::json j = eb::chains_json(rows);
  for (const char* key : {"dof", "chains", "prismatic_joints", "tolerance", "solver", "targets", "solved", "reached_outside_limits", "time_us"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  expect_rectangular_csv(eb::chains_csv(rows), rows.size());
}

// Closed loops: a 7-joint arm pulled toward the middle of its limits repeats
// its joints lap after lap; the least motion's drift is measured the same way.
/// The path bench on one robot, quietly: one segment of 3 waypoints and `loops` loops of `laps` x `lap_waypoints`.
std::vector<eb::PathRow> small_path_run(const std::string& robot, int loops, int laps, int lap_waypoints) {
  eb::PathConfig c;
  c.robots = {robot};
  c.paths = 1;
  c.waypoints = 3;
  c.loops = loops;
  c.laps = laps;
  c.lap_waypoints = lap_waypoints;
  eb::Progress::set_quiet(true);
  return eb::run_path(c);
}

TEST(BenchPath, LoopsMeasureTheLastLapsDrift) {
  const auto rows = small_path_run("iiwa14", 2, 4, 30);
  int seen = 0;
  for (const auto& r : rows) {
    if (r.kind != "loops") {
      EXPECT_EQ(r.kind, "segments");
      EXPECT_TRUE(r.lap_drift.empty());
      continue;
    }
    EXPECT_EQ(r.waypoints, 2 * 4 * 30) << r.solver;
    if (r.solver.rfind("evoik path", 0) != 0) continue;
    ++seen;
    EXPECT_EQ(r.solved, r.waypoints) << r.solver;
    ASSERT_EQ(r.lap_drift.size(), 2u) << r.solver;
    if (r.solver == "evoik path") {
      for (double d : r.lap_drift) EXPECT_LT(d, 0.01) << "mid-range repeats";
    }
    EXPECT_GT(r.closest_to_limit, 0) << r.solver;
    EXPECT_LE(r.closest_to_limit, 1) << r.solver;
  }
  EXPECT_EQ(seen, 2) << "mid-range and the least motion";
}

// Solver names with commas ("KDL LMA, random restarts") once split a CSV row
// into more cells than its header has (budget.csv, path.csv, peers.csv).
TEST(BenchCsv, TextWithCommasOrQuotesIsQuoted) {
  EXPECT_EQ(eb::csv_text("evoik"), "evoik");
  EXPECT_EQ(eb::csv_text("KDL LMA, random restarts"), "\"KDL LMA, random restarts\"");
  EXPECT_EQ(eb::csv_text("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(eb::csv_text("two\nlines"), "\"two\nlines\"");
  const auto rows = small_path_run("scara", 1, 2, 4);
  expect_rectangular_csv(eb::path_csv(rows), rows.size());
  eb::PeersConfig p;  // "evoik threads, all cores" and the throughput notes
  p.robots = {"scara"};
  p.targets = 2;
  p.batch = 4;
  p.tolerances = {eb::paper_tolerance()};
  const auto peers = eb::run_peers(p, nullptr);
  expect_rectangular_csv(eb::peers_csv(peers), peers.size());
  std::size_t trials = 0;
  for (const auto& r : peers) trials += r.stats.trials;
  expect_rectangular_csv(eb::peers_trials_csv(peers), trials);
  {  // the trials' successes add up to each row's
    std::istringstream in(eb::peers_trials_csv(peers));
    std::string line;
    std::getline(in, line);
    std::size_t succeeded = 0, successes = 0;
    while (std::getline(in, line)) succeeded += csv_cells(line).at(5) == "1";
    for (const auto& r : peers) successes += r.stats.successes;
    EXPECT_EQ(succeeded, successes);
    EXPECT_GT(successes, 0u);
  }
  eb::ThroughputConfig t;
  t.robot = "scara";
  t.batch = 8;
  const auto throughput = eb::run_throughput(t);
  expect_rectangular_csv(eb::throughput_csv(throughput), throughput.size());
}

// The throughput's warm-up: by default the batch itself, timed as the
// solver's first call and written out; a warm-up of N problems (or none) is
// not timed, and the first call's fields are empty.
TEST(BenchThroughput, TheWholeBatchWarmUpIsTheFirstCall) {
  eb::Progress::set_quiet(true);
  eb::ThroughputConfig t;
  t.robot = "scara";
  t.batch = 8;
  t.repeat = 2;
  ASSERT_EQ(t.warmup, -1);
  const auto warm = eb::run_throughput(t);
  ASSERT_EQ(warm.size(), 1u);
  EXPECT_GT(warm[0].first_call_seconds, 0.0);
  EXPECT_EQ(warm[0].all_seconds.size(), 2u);
  EXPECT_EQ(warm[0].stats.trials, 8u);
  EXPECT_TRUE(eb::throughput_json(warm)[0]["first_call_seconds"].is_number());
  for (int w : {0, 3}) {
    t.warmup = w;
    const auto rows = eb::run_throughput(t);
    EXPECT_EQ(rows[0].first_call_seconds, 0.0) << "warm-up " << w;
    EXPECT_TRUE(eb::throughput_json(rows)[0]["first_call_seconds"].is_null()) << "warm-up " << w;
    const std::string csv = eb::throughput_csv(rows);
    EXPECT_EQ(csv.back(), '\n');
    EXPECT_NE(csv.find(",first_call_seconds,population,parents\n"), std::string::npos) << csv;
    // the evoik method's default m, resolved
    EXPECT_EQ(csv.substr(csv.size() - 7), ",,16,4\n") << "first_call_seconds empty, then m and u: " << csv;
  }
  // m and u as asked, recorded in each output
  t.warmup = 0;
  t.population = 24;
  t.parents = 2;
  const auto small = eb::run_throughput(t);
  EXPECT_EQ(small[0].stats.successes, 8u);
  EXPECT_EQ(eb::throughput_json(small)[0]["population"], 24);
  EXPECT_EQ(eb::throughput_json(small)[0]["parents"], 2);
  const std::string csv = eb::throughput_csv(small);
  EXPECT_EQ(csv.substr(csv.size() - 7), ",,24,2\n") << csv;
}

// throughput.json holds what --json prints: the rows and the OpenCL / threads
// ratio (null without both backends); it held the rows alone.
TEST(BenchThroughput, TheSavedFileHoldsTheRatio) {
  std::vector<eb::ThroughputRow> rows(1);
  rows[0].backend = "threads";
  rows[0].solves_per_s = 100000;
  const std::string dir = ::testing::TempDir() + "evoik-throughput-doc";
  std::filesystem::remove_all(dir);
  eb::save_throughput(rows, dir);
  const auto read = [&] {
    std::ifstream f(dir + "/throughput.json");
    return nlohmann::json::parse(f);
  };
  nlohmann::json j = read();
  ASSERT_TRUE(j.is_object()) << j.dump();
  EXPECT_EQ(j["rows"].size(), 1u);
  EXPECT_TRUE(j["opencl_to_threads"].is_null()) << j.dump();
  rows.push_back(rows[0]);
  rows[1].backend = "opencl";
  rows[1].solves_per_s = 55000;
  eb::save_throughput(rows, dir);
  j = read();
  EXPECT_DOUBLE_EQ(j["opencl_to_threads"].get<double>(), 0.55) << j.dump();
  EXPECT_EQ(j, eb::throughput_document(rows));
  std::filesystem::remove_all(dir);
}

// Table II's printed rows: four per robot, each the FK of the printed joints,
// solved by both methods; every evoik answer reaches that pose.
TEST(BenchPrintedRows, EveryRowOfEveryRobotIsSolved) {
  eb::PrintedRowsConfig c;
  c.seeds = 2;
  eb::Progress::set_quiet(true);
  const auto rows = eb::run_printed_rows(c);
  ASSERT_EQ(rows.size(), 4u * 4u * 2u);  // robots x rows x methods
  for (const auto& r : rows) {
    EXPECT_EQ(r.stats.trials, 2u) << r.robot << " row " << r.row;
    EXPECT_EQ(r.stats.unverified, 0u) << r.robot << " row " << r.row << " " << r.method;
    if (r.method == "evoik") {
      EXPECT_EQ(r.stats.successes, 2u) << r.robot << " row " << r.row;
    }
    EXPECT_GT(r.paper_iterations, 0);
  }
  EXPECT_EQ(rows.front().robot, "puma560");
  EXPECT_EQ(rows.front().row, 1);
  EXPECT_EQ(rows.front().paper_iterations, 11);
  const nlohmann::json j = eb::printed_rows_json(rows);
  ASSERT_EQ(j.size(), rows.size());
  for (const char* key : {"robot", "row", "method", "paper_iterations", "trials", "successes", "mean_generations"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  const std::string md = eb::printed_rows_markdown(rows);
  EXPECT_NE(md.find("| kuka    | mean | 12.50"), std::string::npos) << md;  // the paper's mean of rows 9, 14, 11, 16
}

TEST(BenchFigures, SingleSolvesAndBatchesAgree) {
  // Table II runs single solves, the figures batches: the same problem ids
  // must give the same generation counts.
  eb::Progress::set_quiet(true);
  eb::Table2Config t;
  t.robots = {"puma560"};
  t.targets = 3;
  t.seeds = 2;
  t.parents = {4};
  t.tight = false;
  t.run.methods = {evoik::Method::Evoik};
  const auto rows = eb::run_table2(t);
  eb::FiguresConfig f;
  f.run.methods = {evoik::Method::Evoik};
  f.targets = 3;
  f.seeds = 2;
  f.fig1 = f.fig3 = false;
  f.robots = {"puma560"};
  f.tolerances = {eb::paper_tolerance()};
  const auto points = eb::run_figures(f);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(rows[0].stats.generations, points[0].stats.generations);
}

// Figure 3 (noise) is the paper method's: with both methods it has the paper
// method's points alone (the evoik method refused its noise, and the whole run
// failed: a review).
TEST(BenchFigures, FigureThreeIsThePaperMethods) {
  eb::FiguresConfig f;
  f.run.methods = {evoik::Method::Paper, evoik::Method::Evoik};
  f.run.max_generations = 50;
  f.targets = 2;
  f.seeds = 1;
  f.fig1 = f.fig2 = false;
  f.robots = {"puma560"};
  f.noises = {0.0, 0.5};
  const auto points = eb::run_figures(f);
  ASSERT_EQ(points.size(), 2u);
  for (const auto& p : points) {
    EXPECT_EQ(p.figure, 3);
    EXPECT_EQ(p.method, "paper");
  }
  EXPECT_EQ(points[1].noise, 0.5);
}

TEST(BenchFigures, DefaultGrids) {
  const auto tols = eb::FiguresConfig::default_tolerances();
  ASSERT_FALSE(tols.empty());
  EXPECT_DOUBLE_EQ(tols.front().position_mm, 10);
  EXPECT_DOUBLE_EQ(tols.front().orientation_deg, 5);
  EXPECT_DOUBLE_EQ(tols.back().position_mm, 0.01);
  EXPECT_DOUBLE_EQ(tols.back().orientation_deg, 0.005);
  const auto n = eb::FiguresConfig::default_noises(0.25);
  ASSERT_EQ(n.size(), 9u);
  EXPECT_DOUBLE_EQ(n.front(), 0);
  EXPECT_DOUBLE_EQ(n.back(), 2);
  EXPECT_EQ(eb::FiguresConfig::default_noises(0.1).size(), 21u);
}

TEST(BenchTables, MarkdownTableIsAligned) {
  const std::string t = eb::markdown_table({"a", "bb"}, {{"xxxx", "1"}, {"y", "22"}});
  EXPECT_EQ(t,
            "| a    | bb  |\n"
            "|------|-----|\n"
            "| xxxx | 1   |\n"
            "| y    | 22  |\n");
}

// evoik-bench stall: a reference row without a stall, then one per stall; a
// stall changes no answer found, loses only what it gives up, and the
// targets past the limits include some no branch within them reaches.
TEST(BenchStall, EveryStallBesideTheReferenceChangesNoAnswer) {
  eb::StallConfig c;
  c.robots = {"puma560", "scara"};
  c.targets = 60;
  c.stalls = {10, 40};
  c.max_generations = 300;
  c.threads = 2;
  eb::Progress::set_quiet(true);
  const auto rows = eb::run_stall(c);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const auto& ref = rows[i - i % 3];
    const std::string what = r.robot + " stall " + std::to_string(r.stall);
    EXPECT_EQ(r.robot, c.robots[i / 3]) << what;
    EXPECT_EQ(r.stall, i % 3 == 0 ? 0 : c.stalls[i % 3 - 1]) << what;
    EXPECT_EQ(r.targets, 60) << what;
    EXPECT_EQ(r.verified, r.converged) << what;
    EXPECT_EQ(r.changed, 0) << what;
    EXPECT_EQ(r.converged, ref.converged - r.lost) << what << ": a stall converges nothing the search without it misses";
    EXPECT_EQ(r.reference_seconds, ref.seconds) << what;
    if (i % 3 == 0) {
      EXPECT_EQ(r.lost, 0) << what;
      EXPECT_TRUE(r.fitness_ratio.empty()) << what;
    } else {
      EXPECT_LE(r.generations, ref.generations) << what;
      EXPECT_EQ(r.fitness_ratio.size(), static_cast<std::size_t>(r.targets - ref.converged)) << what;
      for (double f : r.fitness_ratio) EXPECT_GE(f, 1.0 - 1e-9) << what << ": the stalled search's best is the longer one's, or worse";
    }
  }
  // the Puma's targets past its limits: some out of reach of them, whose full search is the cap
  EXPECT_LT(rows[0].converged, 60);
  EXPECT_GE(rows[0].generations, static_cast<std::int64_t>(60 - rows[0].converged) * c.max_generations);
  EXPECT_LT(rows[1].generations, rows[0].generations / 2);
  const nlohmann::json j = eb::stall_json(rows);
  for (const char* key : {"robot", "stall_generations", "targets", "converged", "verified", "lost", "changed", "generations", "time_s",
                          "speedup_over_no_stall", "unreached_fitness_over_no_stall"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  expect_rectangular_csv(eb::stall_csv(rows), rows.size());
}
