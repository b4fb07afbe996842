// Table II's printed rows: the paper's own targets (the FK of its printed
// joint solutions), each solved from home over many seeds, beside the
// iteration count the paper printed for it.
#include <algorithm>
#include <map>
#include <sstream>

#include "bench/paper_table2.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"
#include "experiments.hpp"

namespace evoik::bench {

std::vector<PrintedRowResult> run_printed_rows(const PrintedRowsConfig& c) {
  std::vector<PrintedRowResult> out;
  for (const std::string& name : c.robots) {
    const RobotModel robot = load_robot(name);
    std::vector<const PaperRow*> rows;
    for (const PaperRow& r : paper_table2_rows())
      if (r.robot == name) rows.push_back(&r);
    if (rows.empty()) continue;
    std::vector<Target> targets;
    for (const PaperRow* r : rows) {
      const Eigen::VectorXd declared = Eigen::Map<const Eigen::VectorXd>(r->joints.data(), static_cast<Eigen::Index>(r->joints.size()));
      Target t;
      t.joints = robot.joints_from_declared(declared);
      t.pose = tool_pose(robot, t.joints);
      targets.push_back(t);
    }
    const std::vector<ProblemSetup> problems = trial_problems(targets, c.seeds, robot.home());
    for (Method m : c.run.methods) {
      SolverOptions o = run_options(c.run, m);
      o.max_generations = c.run.max_generations;
      Solver solver(robot, o, make_backend(c.run.backend, 0));
      Progress progress("[rows] " + name + " " + to_string(m), problems.size());
      const std::vector<Result> results = solver.solve_batch(problems);
      progress.finish();
      for (std::size_t k = 0; k < rows.size(); ++k) {
        PrintedRowResult r;
        r.robot = name;
        r.row = rows[k]->row;
        r.method = to_string(m);
        r.paper_iterations = rows[k]->iterations;
        const auto first = static_cast<std::ptrdiff_t>(k) * c.seeds;
        const std::vector<Result> mine(results.begin() + first, results.begin() + first + c.seeds);
        const std::vector<ProblemSetup> asked(problems.begin() + first, problems.begin() + first + c.seeds);
        // checked on the solver's chain: the paper method's has no revolute limits
        add_results(r.stats, solver.robot(), mine, asked, paper_tolerance());
        out.push_back(std::move(r));
      }
    }
  }
  return out;
}

nlohmann::json printed_rows_json(const std::vector<PrintedRowResult>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const PrintedRowResult& r : rows) {
    a.push_back({{"robot", r.robot},
                 {"row", r.row},
                 {"method", r.method},
                 {"paper_iterations", r.paper_iterations},
                 {"trials", r.stats.trials},
                 {"successes", r.stats.successes},
                 {"mean_generations", json_num(mean(r.stats.generations))},
                 {"median_generations", json_num(median(r.stats.generations))},
                 {"p95_generations", json_num(percentile(r.stats.generations, 95))},
                 {"tolerance", paper_tolerance().label()}});
  }
  return a;
}

std::string printed_rows_csv(const std::vector<PrintedRowResult>& rows) {
  std::ostringstream s;
  s << "robot,row,method,paper_iterations,trials,successes,mean_generations,median_generations,p95_generations\n";
  for (const PrintedRowResult& r : rows)
    s << csv_text(r.robot) << ',' << r.row << ',' << csv_text(r.method) << ',' << r.paper_iterations << ',' << r.stats.trials << ','
      << r.stats.successes << ',' << csv_num(mean(r.stats.generations)) << ',' << csv_num(median(r.stats.generations)) << ','
      << csv_num(percentile(r.stats.generations, 95)) << '\n';
  return s.str();
}

std::string printed_rows_markdown(const std::vector<PrintedRowResult>& rows) {
  // one line per (robot, row): the paper's count, then each method's mean (median) and successes;
  // and per robot the mean over its rows
  std::vector<std::string> methods;
  for (const PrintedRowResult& r : rows)
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  std::vector<std::string> header{"robot", "row", "paper iterations"};
  for (const std::string& m : methods) {
    header.push_back("--method " + m + " mean (median) gen");
    header.push_back(m + " success");
  }
  std::vector<std::vector<std::string>> body;
  std::map<std::pair<std::string, int>, std::size_t> line;  // (robot, row) -> body index
  std::map<std::string, std::vector<double>> paper_of;       // robot -> the paper's counts
  std::map<std::pair<std::string, std::string>, std::vector<double>> means;  // (robot, method) -> per-row means
  std::vector<std::string> robots;
  for (const PrintedRowResult& r : rows) {
    const auto key = std::make_pair(r.robot, r.row);
    if (!line.count(key)) {
      line[key] = body.size();
      std::vector<std::string> cells{r.robot, std::to_string(r.row), std::to_string(r.paper_iterations)};
      cells.resize(header.size(), "-");
      body.push_back(cells);
      paper_of[r.robot].push_back(r.paper_iterations);
      if (std::find(robots.begin(), robots.end(), r.robot) == robots.end()) robots.push_back(r.robot);
    }
    const std::size_t col = 3 + 2 * static_cast<std::size_t>(std::find(methods.begin(), methods.end(), r.method) - methods.begin());
    body[line[key]][col] = fmt(mean(r.stats.generations), 1) + " (" + fmt(median(r.stats.generations), 0) + ")";
    body[line[key]][col + 1] = std::to_string(r.stats.successes) + "/" + std::to_string(r.stats.trials);
    means[{r.robot, r.method}].push_back(mean(r.stats.generations));
  }
  for (const std::string& robot : robots) {
    std::vector<std::string> cells{robot, "mean", fmt(mean(paper_of[robot]), 2)};
    for (const std::string& m : methods) {
      cells.push_back(fmt(mean(means[{robot, m}]), 2));
      cells.push_back("");
    }
    body.push_back(cells);
  }
  return markdown_table(header, body);
}

}  // namespace evoik::bench
