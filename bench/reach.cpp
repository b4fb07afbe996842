// Reachability maps (evoik reach, evoik/reach.hpp): per robot and backend, a
// map at several generation caps, to show what the cap costs in targets missed
// and what it buys in time. The counts are the solver's (converged answers);
// the tests check maps against a workspace worked out by hand.
#include <algorithm>
#include <sstream>

#include "bench/common.hpp"
#include "bench/experiments.hpp"
#include "bench/stats.hpp"
#include "evoik/reach.hpp"
#include "evoik/robot_file.hpp"

namespace evoik::bench {

std::vector<ReachRow> run_reach(const ReachConfig& c) {
  std::vector<ReachRow> rows;
  for (const std::string& name : c.robots) {
    const RobotModel robot = load_robot(name);
    const double voxel = robot.reach_bound() / c.cells;
    const ReachGrid grid = ReachGrid::around(robot, voxel);
    for (const BackendChoice& b : c.backends) {
      for (int cap : c.caps) {
        SolverOptions o = base_options(b, Method::Evoik, c.seed);
        o.orientation = c.orientation;
        o.max_generations = cap;
        Solver solver(robot, o, make_backend(b, c.threads));
        ReachOptions ro;
        ro.directions = c.directions;
        ReachRow row;
        row.robot = name;
        row.backend = b.kind;
        row.description = solver.backend().description();
        row.orientation = to_string(c.orientation);
        row.voxel_mm = voxel * 1000.0;
        row.grid = grid.counts()[0];
        row.cap = cap;
        Progress progress("[reach] " + name + " " + b.kind + " cap " + std::to_string(cap), static_cast<std::size_t>(grid.size()));
        row.summary = map_reach(solver, grid, ro, [&](const ReachCell&) { progress.step(); });
        progress.finish();
        rows.push_back(row);
      }
    }
  }
  return rows;
}

namespace {

/// Targets reached at the largest cap of the same robot and backend (the most the map found).
std::int64_t most_reached(const std::vector<ReachRow>& rows, const ReachRow& r) {
  std::int64_t most = 0;
  for (const ReachRow& x : rows)
    if (x.robot == r.robot && x.backend == r.backend) most = std::max(most, x.summary.targets_reached);
  return most;
}

double rate(const ReachSummary& s) { return s.seconds > 0 ? static_cast<double>(s.targets_tried) / s.seconds : 0.0; }
double mean_generations(const ReachSummary& s) {
  return s.targets_tried > 0 ? static_cast<double>(s.generations) / static_cast<double>(s.targets_tried) : 0.0;
}

}  // namespace

nlohmann::json reach_json(const std::vector<ReachRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const ReachRow& r : rows) {
    const ReachSummary& s = r.summary;
    a.push_back({{"robot", r.robot},
                 {"backend", r.backend},
                 {"description", r.description},
                 {"orientation", r.orientation},
                 {"voxel_mm", r.voxel_mm},
                 {"grid_per_axis", r.grid},
                 {"orientations_per_voxel", s.orientations},
                 {"max_generations", r.cap},
                 {"voxels", s.voxels},
                 {"voxels_within_reach_bound", s.voxels_tried},
                 {"voxels_reached", s.voxels_reached},
                 {"targets_solved", s.targets_tried},
                 {"targets_reached", s.targets_reached},
                 {"targets_reached_at_largest_cap", most_reached(rows, r)},
                 {"mean_generations", json_num(mean_generations(s))},
                 {"seconds", json_num(s.seconds)},
                 {"targets_per_s", json_num(rate(s))}});
  }
  return a;
}

std::string reach_csv(const std::vector<ReachRow>& rows) {
  std::ostringstream o;
  o << "robot,backend,orientation,voxel_mm,grid_per_axis,orientations_per_voxel,max_generations,voxels,voxels_within_reach_bound,"
       "voxels_reached,targets_solved,targets_reached,targets_reached_at_largest_cap,mean_generations,seconds,targets_per_s\n";
  for (const ReachRow& r : rows) {
    const ReachSummary& s = r.summary;
    o << csv_text(r.robot) << ',' << csv_text(r.backend) << ',' << csv_text(r.orientation) << ',' << csv_num(r.voxel_mm) << ',' << r.grid << ',' << s.orientations
      << ',' << r.cap << ',' << s.voxels << ',' << s.voxels_tried << ',' << s.voxels_reached << ',' << s.targets_tried << ','
      << s.targets_reached << ',' << most_reached(rows, r) << ',' << csv_num(mean_generations(s)) << ',' << csv_num(s.seconds)
      << ',' << csv_num(rate(s)) << "\n";
  }
  return o.str();
}

std::string reach_markdown(const std::vector<ReachRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const ReachRow& r : rows) {
    const ReachSummary& s = r.summary;
    const std::int64_t most = most_reached(rows, r);
    body.push_back({r.robot, r.backend, fmt(r.voxel_mm, 1) + " mm, " + std::to_string(r.grid) + "^3", std::to_string(s.orientations),
                    std::to_string(r.cap), std::to_string(s.targets_tried), std::to_string(s.targets_reached),
                    std::to_string(most - s.targets_reached), std::to_string(s.voxels_reached), fmt(mean_generations(s), 1),
                    fmt(s.seconds, 2), fmt(rate(s), 0)});
  }
  return markdown_table({"robot", "backend", "voxel, grid", "orientations", "cap", "targets solved", "reached",
                         "fewer than the largest cap", "voxels reached", "mean gen", "s", "targets/s"},
                        body);
}

}  // namespace evoik::bench
