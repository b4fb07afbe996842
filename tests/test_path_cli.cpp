// evoik path: waypoints CSV in, joints CSV out, the library's answers, units and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

#include "batch_test_support.hpp"
#include "cli_process.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/path.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "test_helpers.hpp"
#if EVOIK_HAS_OPENCL
#include "opencl_test_support.hpp"
#endif

namespace evoik {
namespace {

namespace fs = std::filesystem;
using test::read_csv;
using test::run_evoik;
using test::TempDir;

constexpr double kDeg = M_PI / 180.0;

/// Waypoints from joints interpolated between two random configurations
/// (test::joint_segment), as CSV rows in the robot's units; the first joints
/// in `first`, the poses in `poses`.
std::vector<std::string> path_rows(const RobotModel& r, int count, double reach_rad, std::uint64_t seed, Eigen::VectorXd* first,
                                   std::vector<Eigen::Isometry3d>* poses) {
  std::mt19937_64 rng(seed);
  const std::vector<Eigen::VectorXd> q = test::joint_segment(r, rng, count, reach_rad);
  *first = q.front();
  std::vector<std::string> rows;
  for (const Eigen::VectorXd& x : q) {
    poses->push_back(tool_pose(r, x));
    rows.push_back(test::pose_row(r, poses->back()));
  }
  return rows;
}

std::string joints_text(const RobotModel& r, const Eigen::VectorXd& q_si) {
  const Eigen::VectorXd q = r.joints_to_declared(q_si);
  std::ostringstream s;
  s << std::setprecision(17);
  for (int j = 0; j < q.size(); ++j) s << (j ? "," : "") << q[j];
  return s.str();
}

TEST(PathCli, WritesThePathTheLibrarySolves) {
  for (const std::string name : {"puma560", "ur5", "panda"}) {  // mm/deg, m/deg, m/rad
    TempDir dir("path");
    const RobotModel r = load_robot(name);
    Eigen::VectorXd start;
    std::vector<Eigen::Isometry3d> poses;
    test::write_file(dir / "in.csv", "x,y,z,a,b,c", path_rows(r, 25, 50 * M_PI / 180, 4, &start, &poses));
    const test::Process p = run_evoik({"path", "--robot", name, "--targets", (dir / "in.csv").string(), "--out",
                                       (dir / "out.csv").string(), "--start", joints_text(r, start), "--threads", "2"});
    ASSERT_EQ(p.code, 0) << p;
    const auto rows = read_csv(dir / "out.csv");
    ASSERT_EQ(rows.size(), 26u) << name;
    std::vector<std::string> header = {"index", "converged", "continuous", "searched", "generations"};
    for (int j = 1; j <= r.dof(); ++j) header.push_back("q" + std::to_string(j));
    for (const char* h : {"position_error_mm", "orientation_error_deg", "step_joint", "step"}) header.push_back(h);
    EXPECT_EQ(rows[0], header);

    SolverOptions o;
    PathSolver lib(r, o, [] { return make_threads_backend(2); });
    const std::vector<PathPoint> want = lib.solve(poses, start);
    const int n = r.dof();
    for (size_t i = 0; i < want.size(); ++i) {
      const auto& row = rows[i + 1];
      ASSERT_EQ(row.size(), header.size());
      EXPECT_EQ(row[0], std::to_string(i));
      EXPECT_EQ(row[1], "true");
      EXPECT_EQ(row[2], want[i].continuous ? "true" : "false");
      EXPECT_EQ(row[4], std::to_string(want[i].result.generations));
      const Eigen::VectorXd q = r.joints_to_declared(want[i].result.joints);
      for (int j = 0; j < n; ++j) EXPECT_NEAR(std::stod(row[static_cast<size_t>(5 + j)]), q[j], 1e-7 * (1 + std::abs(q[j]))) << name << " row " << i;
      if (want[i].step.joint >= 0) {
        EXPECT_EQ(row[static_cast<size_t>(7 + n)], std::to_string(want[i].step.joint + 1));
        EXPECT_NEAR(std::stod(row[static_cast<size_t>(8 + n)]), want[i].step.amount / r.joint_unit_scale(want[i].step.joint), 1e-7);
      } else {
        EXPECT_EQ(row[static_cast<size_t>(7 + n)], "");
      }
      // the answer reaches its waypoint (reference FK)
      const Eigen::Isometry3d T = tool_pose(r, want[i].result.joints);
      EXPECT_LE((T.translation() - poses[i].translation()).norm() * 1000, 1.001) << name << " row " << i;
    }
  }
}

// --interpolate-length and --interpolate-angle: between consecutive waypoints,
// the fewest targets that keep each step within both bounds, each reached by
// its answer (the reference FK) where the target is computed here as the
// geodesic is defined: the position t of the way along the segment, the
// rotation turned t of the relative rotation's angle about its axis (not
// slerp); a waypoint's row is the waypoint, its place the row's number.
TEST(PathCli, InterpolatedTargetsLieOnTheSegmentsAndAreReached) {
  TempDir dir("path-interp");
  const RobotModel r = load_robot("puma560");  // mm, deg
  const std::vector<Eigen::Isometry3d> waypoints = {
      pose_from_xyz_zyx({0.5, 0.1, 0.3}, {0, 170 * kDeg, 0}), pose_from_xyz_zyx({0.5, -0.1, 0.3}, {0, 170 * kDeg, 0}),
      pose_from_xyz_zyx({0.4, -0.1, 0.45}, {20 * kDeg, 140 * kDeg, 10 * kDeg}), pose_from_xyz_zyx({0.4, -0.1, 0.45}, {20 * kDeg, 140 * kDeg, 10 * kDeg})};
  std::vector<std::string> rows;
  for (const Eigen::Isometry3d& T : waypoints) rows.push_back(test::pose_row(r, T));
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const double step_mm = 30, step_deg = 7;
  const test::Process p = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out", (dir / "out.csv").string(),
                                     "--interpolate-length", "30", "--interpolate-angle", "7", "--tol-pos", "0.1", "--tol-ori", "0.1"});
  ASSERT_EQ(p.code, 0) << p;
  // the targets as defined; the same pose twice is one step
  std::vector<Eigen::Isometry3d> targets = {waypoints[0]};
  std::vector<double> places = {0};
  for (std::size_t w = 1; w < waypoints.size(); ++w) {
    const Eigen::Isometry3d &a = waypoints[w - 1], &b = waypoints[w];
    const double length_mm = (b.translation() - a.translation()).norm() * 1000;
    const Eigen::AngleAxisd turn(a.linear().transpose() * b.linear());
    const int k = std::max({1, static_cast<int>(std::ceil(length_mm / step_mm)), static_cast<int>(std::ceil(turn.angle() / kDeg / step_deg))});
    for (int j = 1; j <= k; ++j) {
      const double t = static_cast<double>(j) / k;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = a.translation() + t * (b.translation() - a.translation());
      T.linear() = a.linear() * Eigen::AngleAxisd(t * turn.angle(), turn.axis()).toRotationMatrix();
      targets.push_back(T);
      places.push_back(static_cast<double>(w - 1) + t);
    }
  }
  const auto out = read_csv(dir / "out.csv");
  ASSERT_EQ(out.size(), targets.size() + 1) << p;
  EXPECT_EQ(out[0][0], "index");
  EXPECT_EQ(out[0][1], "waypoint");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const auto& row = out[i + 1];
    EXPECT_EQ(row[0], std::to_string(i));
    EXPECT_NEAR(std::stod(row[1]), places[i], 1e-9) << "row " << i;
    ASSERT_EQ(row[2], "true") << "row " << i << " converged";
    EXPECT_EQ(row[3], "true") << "row " << i << " continuous";
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = std::stod(row[static_cast<std::size_t>(6 + j)]) * kDeg;
    EXPECT_POSE_NEAR(tool_pose(r, q), targets[i], 1e-4 * 1.001, 0.1 * kDeg * 1.001) << "row " << i;
    if (i > 0) {
      EXPECT_LE((targets[i].translation() - targets[i - 1].translation()).norm() * 1000, step_mm * (1 + 1e-12)) << "row " << i;
      EXPECT_LE(rotation_distance(targets[i].linear(), targets[i - 1].linear()) / kDeg, step_deg * (1 + 1e-9)) << "row " << i;
    }
  }
}

TEST(PathCli, RedundancyAsAsked) {
  // a 7-joint arm: mid-range (the default), a gain, and the least motion each give the library's joints for them
  TempDir dir("path");
  const RobotModel r = load_robot("panda");
  Eigen::VectorXd start;
  std::vector<Eigen::Isometry3d> poses;
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", path_rows(r, 30, 50 * M_PI / 180, 9, &start, &poses));
  const std::vector<std::pair<std::vector<std::string>, PathOptions>> cases = [] {
    PathOptions half, none;
    half.redundancy_gain = 0.5;
    none.redundancy = Redundancy::None;
    return std::vector<std::pair<std::vector<std::string>, PathOptions>>{
        {{}, PathOptions{}}, {{"--redundancy-gain", "0.5"}, half}, {{"--redundancy", "none"}, none}};
  }();
  std::vector<std::vector<std::vector<std::string>>> outputs;
  for (const auto& [flags, po] : cases) {
    std::vector<std::string> a = {"path", "--robot", "panda", "--targets", (dir / "in.csv").string(), "--out", (dir / "out.csv").string(),
                                  "--start", joints_text(r, start)};
    a.insert(a.end(), flags.begin(), flags.end());
    const test::Process p = run_evoik(a);
    ASSERT_EQ(p.code, 0) << p;
    outputs.push_back(read_csv(dir / "out.csv"));
    SolverOptions o;
    PathSolver lib(r, o, [] { return make_threads_backend(0); }, po);
    const std::vector<PathPoint> want = lib.solve(poses, start);
    ASSERT_EQ(outputs.back().size(), want.size() + 1);
    for (size_t i = 0; i < want.size(); ++i)
      for (int j = 0; j < r.dof(); ++j)
        EXPECT_NEAR(std::stod(outputs.back()[i + 1][static_cast<size_t>(5 + j)]), want[i].result.joints[j], 1e-8) << flags.size() << " row " << i;
  }
  EXPECT_NE(outputs[0], outputs[2]) << "the least motion is another joint path than mid-range's";
  EXPECT_NE(outputs[0], outputs[1]) << "and the gain changes it";
}

TEST(PathCli, StepLimitsInTheRobotsUnits) {
  // the Panda declares rad: a path of about 0.035 rad steps is continuous
  // within 0.1 rad a step and searched (and jumps) within 0.01
  TempDir dir("path");
  const RobotModel r = load_robot("panda");
  Eigen::VectorXd start;
  std::vector<Eigen::Isometry3d> poses;
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", path_rows(r, 11, 0.35, 8, &start, &poses));
  const auto run = [&](const std::string& step) {
    return run_evoik({"path", "--robot", "panda", "--targets", (dir / "in.csv").string(), "--out", (dir / "out.csv").string(),
                      "--start", joints_text(r, start), "--max-step-angle", step, "--progress"});
  };
  const test::Process loose = run("0.1");
  EXPECT_EQ(loose.code, 0) << loose;
  EXPECT_NE(loose.err.find("evoik path: 11 waypoints (11 converged, 0 not continuous, 0 searched), largest step q"), std::string::npos) << loose;
  EXPECT_NE(loose.err.find(" rad in "), std::string::npos) << loose;
  const test::Process tight = run("0.01");
  EXPECT_EQ(tight.code, 1) << "some waypoints jump\n" << tight;
  const auto rows = read_csv(dir / "out.csv");
  int searched = 0, discontinuous = 0;
  for (size_t i = 1; i < rows.size(); ++i) searched += rows[i][3] == "true", discontinuous += rows[i][2] == "false";
  EXPECT_GE(searched, 5) << tight;
  EXPECT_GE(discontinuous, 5) << tight;
  EXPECT_EQ(loose.err.find("note:"), std::string::npos) << loose;
  // 30 on a robot in rad (degrees meant, likely): noted, and solved as given (it passed without a word)
  const test::Process turns = run("30");
  EXPECT_EQ(turns.code, 0) << turns;
  EXPECT_NE(turns.err.find("evoik: note: --max-step-angle 30 rad is more than a turn, so no revolute joint's step counts as a jump "
                           "(panda's angles are in rad; 30 deg would be 0.523599 rad)\n"),
            std::string::npos)
      << turns;
}

TEST(PathCli, StepLimitsInDegreesAndMillimetres) {
  // the Puma (deg): steps of at most 1.2 deg are continuous within 5 deg, not within 0.5
  TempDir dir("path");
  const RobotModel puma = load_robot("puma560");
  Eigen::VectorXd start;
  std::vector<Eigen::Isometry3d> poses;
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", path_rows(puma, 11, 12 * M_PI / 180, 6, &start, &poses));
  const auto run = [&](const std::string& robot, const std::string& start_text, std::vector<std::string> more) {
    std::vector<std::string> a = {"path", "--robot", robot, "--targets", (dir / "in.csv").string(), "--out", (dir / "out.csv").string(),
                                  "--start", start_text, "--progress"};
    a.insert(a.end(), more.begin(), more.end());
    return run_evoik(a);
  };
  EXPECT_EQ(run("puma560", joints_text(puma, start), {"--max-step-angle", "5"}).code, 0);
  const test::Process tight = run("puma560", joints_text(puma, start), {"--max-step-angle", "0.5"});
  EXPECT_EQ(tight.code, 1) << tight;
  EXPECT_NE(tight.err.find(" deg in "), std::string::npos) << tight;
  // the Scara's prismatic J3 (mm): a path lowering the quill 20 mm a waypoint
  const RobotModel scara = load_robot("scara");
  std::vector<std::string> rows;
  for (int i = 0; i <= 5; ++i) {
    Eigen::VectorXd q(4);
    q << 0.3, 0.5, -0.02 * i, 0.2;
    rows.push_back(test::pose_row(scara, tool_pose(scara, q)));
  }
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const std::string scara_start = joints_text(scara, Eigen::Vector4d(0.3, 0.5, 0, 0.2));
  const test::Process loose = run("scara", scara_start, {"--max-step-length", "25"});
  EXPECT_EQ(loose.code, 0) << loose;
  EXPECT_NE(loose.err.find("largest step q3 20"), std::string::npos) << loose;
  EXPECT_NE(loose.err.find(" mm in "), std::string::npos) << "a prismatic step in mm\n" << loose;
  const auto out = read_csv(dir / "out.csv");
  EXPECT_EQ(out[3][11], "3");
  EXPECT_NEAR(std::stod(out[3][12]), 20.0, 0.5) << "mm";
  EXPECT_EQ(run("scara", scara_start, {"--max-step-length", "15"}).code, 1);
}

TEST(PathCli, InputFormsStartAndStandardOutput) {
  TempDir dir("path");
  const RobotModel puma = load_robot("puma560");
  Eigen::VectorXd start;
  std::vector<Eigen::Isometry3d> poses;
  const std::vector<std::string> rows = path_rows(puma, 6, 0.2, 12, &start, &poses);
  // a byte order mark, CRLF line ends, a blank and a blank-looking line, no newline at the end
  std::string text = "\xEF\xBB\xBFx,y,z,a,b,c\r\n";
  for (size_t i = 0; i < rows.size(); ++i) text += rows[i] + (i == 2 ? "\r\n\r\n  \t \r\n" : i + 1 < rows.size() ? "\r\n" : "");
  std::ofstream(dir / "in.csv", std::ios::binary) << text;
  // no --start: from home, and the first waypoint has nothing to be continuous with
  const test::Process p = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out", "-"});
  EXPECT_EQ(p.code, 0) << p;
  std::istringstream lines(p.out);
  std::string line;
  std::vector<std::string> got;
  while (std::getline(lines, line)) got.push_back(line);
  ASSERT_EQ(got.size(), 7u) << p;
  EXPECT_EQ(got[1].substr(0, 16), "0,true,true,fals") << got[1];
  EXPECT_EQ(got[1].substr(got[1].size() - 2), ",,") << "no step for the first waypoint without a start: " << got[1];
  // the same to /dev/stdout; z-axis targets and ignored limits work too
  const test::Process z = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out", "/dev/stdout",
                                     "--start", joints_text(puma, start), "--orientation", "z-axis", "--ignore-limits"});
  EXPECT_EQ(z.code, 0) << z;
  EXPECT_EQ(std::count(z.out.begin(), z.out.end(), '\n'), 7) << z;
  // a bad row after good ones: nothing on stdout, not even the header
  std::ofstream(dir / "bad.csv") << "x,y,z,a,b,c\n" << rows[0] << "\n" << rows[1] << "\n1,2,abc,0,0,0\n";
  const test::Process bad = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "bad.csv").string(), "--out", "-"});
  EXPECT_EQ(bad.code, 2) << bad;
  EXPECT_EQ(bad.out, "") << bad;
  EXPECT_NE(bad.err.find("bad.csv:4: expected a number in column 3 (z), found 'abc'"), std::string::npos) << bad;
}

/// Five Puma waypoints a short step apart, the third 5 m up (out of reach); `start` the path's start.
std::vector<std::string> rows_with_one_out_of_reach(const RobotModel& r, Eigen::VectorXd& start) {
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::string> rows = path_rows(r, 5, 0.2, 2, &start, &poses);
  rows[2] = "0,0,5000,0,0,0";  // 5 m up
  return rows;
}

TEST(PathCli, AnUnreachableWaypointIsExitOne) {
  TempDir dir("path");
  const RobotModel r = load_robot("puma560");
  Eigen::VectorXd start;
  const std::vector<std::string> rows = rows_with_one_out_of_reach(r, start);
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const test::Process p = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                                     (dir / "out.csv").string(), "--start", joints_text(r, start), "--max-generations", "60"});
  EXPECT_EQ(p.code, 1) << p;
  const auto out = read_csv(dir / "out.csv");
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[3][1], "false");
  EXPECT_EQ(out[3][2], "false");
  EXPECT_EQ(out[3][13], "") << "no step for a waypoint not reached";
  EXPECT_EQ(out[3][14], "");
  for (size_t i : {1u, 2u, 4u, 5u}) EXPECT_EQ(out[i][2], "true") << "row " << i - 1;
  // the counts on stderr, as batch gives them where a row fails (exit 1 was silent without --progress)
  EXPECT_NE(p.err.find("evoik path: 5 waypoints (4 converged, 1 not continuous, 0 searched)"), std::string::npos) << p;
  EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << p;
}

// --status-column says how each waypoint's solve ended (converged said only true or false): out-of-reach for a
// waypoint 5 m up, generation-cap for one not reached in 1 generation, the others converged; the same columns before it.
TEST(PathCli, AStatusColumnSaysHowEachWaypointEnded) {
  TempDir dir("path");
  const RobotModel r = load_robot("puma560");
  Eigen::VectorXd start;
  std::vector<std::string> rows = rows_with_one_out_of_reach(r, start);
  rows.push_back("-280,360,700,30,15,-60");  // far from the one before: not reached in 1 generation
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const std::vector<std::string> args = {"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--start",
                                         joints_text(r, start), "--max-generations", "1", "--search-solutions", "2"};
  std::vector<std::string> with = args, without = args;
  with.insert(with.end(), {"--out", (dir / "with.csv").string(), "--status-column"});
  without.insert(without.end(), {"--out", (dir / "without.csv").string()});
  const test::Process a = run_evoik(with), b = run_evoik(without);
  EXPECT_EQ(a.code, 1) << a;
  EXPECT_EQ(b.code, 1) << b;
  const auto out = read_csv(dir / "with.csv"), plain = read_csv(dir / "without.csv");
  ASSERT_EQ(out.size(), 7u);
  ASSERT_EQ(plain.size(), 7u);
  EXPECT_EQ(out[0].back(), "status");
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_EQ(out[i].size(), plain[i].size() + 1) << "row " << i;
    EXPECT_EQ(std::vector<std::string>(out[i].begin(), out[i].end() - 1), plain[i]) << "row " << i;
    if (i == 0) continue;
    const std::string want = i == 3 ? "out-of-reach" : out[i][1] == "true" ? "converged" : "generation-cap";
    EXPECT_EQ(out[i].back(), want) << "row " << i;
  }
  EXPECT_EQ(out[6].back(), "generation-cap");
}

// --time-limit-ms bounds each waypoint's solve: with a limit over before the
// first generation ends, one generation each (two where the search ran), and
// a waypoint not reached in it is not converged (exit 1).
TEST(PathCli, TimeLimitPerWaypoint) {
  TempDir dir("path");
  const RobotModel r = load_robot("puma560");
  Eigen::VectorXd start;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::string> rows = path_rows(r, 12, 0.6, 4, &start, &poses);
  rows[6] = test::pose_row(r, tool_pose(r, r.home()));  // far from its neighbours: not in one generation
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const test::Process p = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                                     (dir / "out.csv").string(), "--start", joints_text(r, start), "--time-limit-ms", "0.000001"});
  EXPECT_EQ(p.code, 1) << p;
  const auto out = read_csv(dir / "out.csv");
  ASSERT_EQ(out.size(), rows.size() + 1);
  int converged = 0;
  EXPECT_EQ(out[1][4], "0") << "the first waypoint is the start's pose: the start, in generation 0";
  for (size_t i = 2; i < out.size(); ++i) {
    const int generations = std::stoi(out[i][4]);
    EXPECT_EQ(generations, out[i][3] == "true" ? 2 : 1) << "row " << i - 1 << " searched " << out[i][3];
    converged += out[i][1] == "true";
  }
  EXPECT_EQ(out[7][1], "false") << "home's pose, one generation from the waypoint before";
  EXPECT_GT(converged, 0);
  // without the limit, every waypoint converges
  const test::Process q = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                                     (dir / "free.csv").string(), "--start", joints_text(r, start)});
  const auto free = read_csv(dir / "free.csv");
  ASSERT_EQ(free.size(), rows.size() + 1) << q;
  for (size_t i = 1; i < free.size(); ++i) EXPECT_EQ(free[i][1], "true") << "row " << i - 1;

  // every step a jump (--max-step-angle 0.01): the first solve spends the whole budget, no search runs
  const test::Process s = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                                     (dir / "jumps.csv").string(), "--start", joints_text(r, start), "--max-step-angle", "0.01",
                                     "--time-limit-ms", "0.000001"});
  EXPECT_EQ(s.code, 1) << s;
  const auto jumps = read_csv(dir / "jumps.csv");
  ASSERT_EQ(jumps.size(), rows.size() + 1) << s;
  for (size_t i = 1; i < jumps.size(); ++i) {
    EXPECT_EQ(jumps[i][3], "false") << "row " << i - 1 << ": no time left to search";
    EXPECT_EQ(jumps[i][4], i == 1 ? "0" : "1") << "row " << i - 1;
  }
  // a search that would run a million generations (64 solutions of a 6-joint arm, which has 8 at most) ends with the
  // waypoint's 20 ms; without the limit each would take seconds
  const test::Process l = run_evoik({"path", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                                     (dir / "long.csv").string(), "--start", joints_text(r, start), "--max-step-angle", "0.01",
                                     "--search-solutions", "64", "--solution-generations", "1000000", "--max-generations", "100000000",
                                     "--time-limit-ms", "20"});
  const auto searched = read_csv(dir / "long.csv");
  ASSERT_EQ(searched.size(), rows.size() + 1) << l;
  int ran = 0;
  for (size_t i = 2; i < 5; ++i) {
    ran += searched[i][3] == "true";
    EXPECT_LT(std::stoi(searched[i][4]), 100000) << "row " << i - 1 << ": the search stops with the time limit";
  }
  EXPECT_GT(ran, 0) << l;
}

// Waypoints with quaternions (--rotation quat-xyzw): followed continuously, each answer at its pose by the
// reference FK; the same file read as ZYX angles is refused by its header.
TEST(PathCli, QuaternionWaypoints) {
  TempDir dir("path");
  const RobotModel r = load_robot("ur5");
  Eigen::VectorXd start;
  std::vector<Eigen::Isometry3d> poses;
  (void)path_rows(r, 15, 0.5, 8, &start, &poses);
  std::vector<std::string> rows;
  for (const Eigen::Isometry3d& T : poses) rows.push_back(test::quaternion_row(r, T));
  test::write_file(dir / "in.csv", "x,y,z,qx,qy,qz,qw", rows);
  const test::Process p = run_evoik({"path", "--robot", "ur5", "--targets", (dir / "in.csv").string(), "--out",
                                     (dir / "out.csv").string(), "--start", joints_text(r, start), "--rotation", "quat-xyzw"});
  EXPECT_EQ(p.code, 0) << p;
  const auto out = read_csv(dir / "out.csv");
  ASSERT_EQ(out.size(), rows.size() + 1);
  for (size_t i = 1; i < out.size(); ++i) {
    EXPECT_EQ(out[i][2], "true") << "row " << i - 1;
    Eigen::VectorXd q(r.dof());
    for (int j = 0; j < r.dof(); ++j) q[j] = std::stod(out[i][static_cast<size_t>(5 + j)]) * M_PI / 180;
    EXPECT_POSE_NEAR(tool_pose(r, q), poses[i - 1], 1e-3 * 1.001, 0.5 * M_PI / 180 * 1.001) << "row " << i - 1;
  }
  const test::Process bad = run_evoik({"path", "--robot", "ur5", "--targets", (dir / "in.csv").string(), "--out", (dir / "zyx.csv").string()});
  EXPECT_EQ(bad.code, 2) << bad;
  EXPECT_NE(bad.err.find("in.csv:1: expected a header line of 6 columns (x,y,z,a,b,c), found 7"), std::string::npos) << bad;
}

// path --help offers only what path takes: not --solutions, --order or
// --nearest, which it always refuses; the search flags say what they do in a
// path (the search where a joint jumps), not "with --solutions".
TEST(PathCli, HelpOffersOnlyWhatPathTakes) {
  const test::Process h = run_evoik({"path", "--help"});
  ASSERT_EQ(h.code, 0) << h;
  for (const char* absent : {"--solutions ", "--order", "--nearest", "with --solutions"})
    EXPECT_EQ(h.out.find(absent), std::string::npos) << absent << "\n" << h;
  for (const char* flag : {"--solution-generations", "--solution-separation"}) {
    const std::size_t at = h.out.find(flag);
    ASSERT_NE(at, std::string::npos) << flag << "\n" << h;
    EXPECT_NE(h.out.substr(at, 200).find("where a joint jumps"), std::string::npos) << flag << "\n" << h;
  }
  EXPECT_NE(h.out.find("--search-solutions"), std::string::npos) << h;
  // solve still offers them
  const test::Process s = run_evoik({"solve", "--help"});
  for (const char* flag : {"--solutions", "--order", "--nearest", "with --solutions"}) EXPECT_NE(s.out.find(flag), std::string::npos) << flag;
}

TEST(PathCli, BadInputIsExitTwoWithNoFileLeft) {
  TempDir dir("path");
  const fs::path out = dir / "out.csv";
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string good = write("good.csv", "x,y,z,a,b,c\n500,0,500,0,180,0\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--targets", write("cols.csv", "x,y,z,a,b,c\n500,0,500,0,180,0\n500,0,500,0,180\n")}, "cols.csv:3: expected 6 values (x,y,z,a,b,c), found 5"},
      {{"--targets", write("num.csv", "x,y,z,a,b,c\n500,0,500,0,180,0\n\n500,0,abc,0,180,0\n")},
       "num.csv:4: expected a number in column 3 (z), found 'abc'"},
      {{"--targets", write("hex.csv", "x,y,z,a,b,c\n0x10,0,500,0,180,0\n")}, "hex.csv:2: expected a number in column 1 (x), found '0x10'"},
      {{"--targets", write("nan.csv", "x,y,z,a,b,c\n500,0,nan,0,180,0\n")}, "nan.csv:2: expected a finite number in column 3 (z)"},
      {{"--targets", write("far.csv", "x,y,z,a,b,c\n2e9,0,0,0,0,0\n")}, "far.csv:2: expected a position within"},
      {{"--targets", write("head.csv", "x,y,z,a,b,c,q1\n500,0,500,0,180,0\n")}, "head.csv:1: expected a header line of 6 columns (x,y,z,a,b,c), found 7"},
      {{"--targets", write("nohead.csv", "500,0,500,0,180,0\n")}, "nohead.csv:1: expected a header line of 6 columns (x,y,z,a,b,c), found a row of numbers"},
      {{"--targets", write("empty.csv", "")}, "empty.csv: expected a header line, found an empty file"},
      {{"--targets", (dir / "missing.csv").string()}, "missing.csv: expected a readable CSV file, found no such file"},
      {{"--targets", good, "--solutions", "2"}, "--solutions: does not apply to path"},
      {{"--targets", good, "--order", "nearest"}, "--order: does not apply to path"},
      {{"--targets", good, "--nearest"}, "--nearest: does not apply to path"},
      {{"--targets", good, "--max-step-angle", "0"}, "--max-step-angle: expected a finite angle above 0 (deg), found 0"},
      {{"--targets", good, "--max-step-angle", "1e400"}, "--max-step-angle: expected a number a double holds, found '1e400', which is past a double's range (about 1.8e308 in magnitude)"},
      {{"--targets", good, "--max-step-length", "-1"}, "--max-step-length: expected a finite length above 0 (mm), found -1"},
      {{"--targets", write("nanhead.csv", "0,0,0,0,0,nan\n500,0,500,0,180,0\n")}, "nanhead.csv:1: expected a header line of 6 columns (x,y,z,a,b,c), found a row of numbers"},
      {{"--targets", good, "--search-solutions", "1"}, "--search-solutions: expected an integer from 2 to 64, found '1'"},
      {{"--targets", good, "--redundancy", "sideways"}, "--redundancy: expected mid-range or none, found 'sideways'"},
      {{"--targets", good, "--redundancy-gain", "0"}, "--redundancy-gain: expected a fraction above 0 and at most 1, found 0"},
      {{"--targets", good, "--redundancy-gain", "1.5"}, "--redundancy-gain: expected a fraction above 0 and at most 1, found 1.5"},
      {{"--targets", good, "--redundancy-gain", "0x1"}, "--redundancy-gain: expected a decimal number"},
      {{"--targets", good, "--redundancy", "none", "--redundancy-gain", "0.2"}, "--redundancy-gain: applies to --redundancy mid-range only"},
      {{"--targets", good, "--start", "0,0,0,0,0,999"}, "--start: expected q6 within"},
      {{"--targets", good, "--interpolate-length", "0"}, "--interpolate-length: expected a finite length above 0 (mm), found 0"},
      // a round count in digits (to_chars' shortest wrote 2e+07)
      {{"--targets", write("far3.csv", "x,y,z,a,b,c\n500,0,500,0,180,0\n500,200,500,0,180,0\n"), "--interpolate-length", "1e-5"},
       "--interpolate-length: expected at most 10000000 targets in a path, found 20000001 for 2 waypoints"},
      {{"--targets", write("far4.csv", "x,y,z,a,b,c\n500,0,500,0,180,0\n500,200,500,0,180,0\n"), "--interpolate-length", "1e-300"},
       "--interpolate-length: expected at most 10000000 targets in a path, found 2e+302 for 2 waypoints"},
      {{"--targets", good, "--interpolate-angle", "-5"}, "--interpolate-angle: expected a finite angle above 0 (deg), found -5"},
      {{"--targets", good, "--interpolate-angle", "5", "--orientation", "none"},
       "--interpolate-angle: does not apply with --orientation none (position only)"},
      // every target counted before any is solved: 1 km in steps of 1e-6 mm is no path to write
      {{"--targets", write("far2.csv", "x,y,z,a,b,c\n500,0,500,0,180,0\n-500,0,500,0,180,0\n"), "--interpolate-length", "1e-6",
        "--interpolate-angle", "1"},
       "--interpolate-length and --interpolate-angle: expected at most 10000000 targets in a path, found 1000000001 for 2 waypoints (give a coarser step)"},
  };
  for (const auto& [more, says] : cases) {
    std::vector<std::string> a = {"path", "--robot", "puma560", "--out", out.string()};
    a.insert(a.end(), more.begin(), more.end());
    const test::Process p = run_evoik(a);
    EXPECT_EQ(p.code, 2) << p;
    EXPECT_NE(p.err.find(says), std::string::npos) << "expected: " << says << "\n" << p;
    EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << "one line\n" << p;
    EXPECT_FALSE(fs::exists(out)) << p;
    for (const auto& e : fs::directory_iterator(dir.path()))
      EXPECT_NE(e.path().filename().string().rfind(".out.csv", 0), 0u) << "a temporary left: " << e.path() << "\n" << p;
  }
}

#if EVOIK_HAS_OPENCL
// A float backend on a robot without a reach bound: a waypoint too far out
// for --tol-pos is bad input naming its line, before any waypoint is solved or
// written, on standard output too (the rows before it were written).
TEST(PathCli, AToleranceTooFineFarOutIsRefusedBeforeSolving) {
  EVOIK_NEED_OPENCL();
  TempDir dir("path-float");
  test::write_file(dir / "lin.yaml", test::kRailRobot, {});
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", {"0.5,0,0.3,0,0,0", "0.5,0,0.4,0,0,0", "0.5,0,8000,0,0,0"});
  const test::Process p = run_evoik({"path", "--robot", (dir / "lin.yaml").string(), "--targets", (dir / "in.csv").string(), "--out", "-",
                                     "--orientation", "none", "--backend", "opencl", "--tol-pos", "0.01"});
  EXPECT_EQ(p.code, 2) << p;
  EXPECT_NE(p.err.find("in.csv:4: --tol-pos: 0.01 mm is finer than a float backend resolves on lin"), std::string::npos) << p;
  EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << p;
  EXPECT_EQ(p.out, "") << p;
}
#endif

}  // namespace
}  // namespace evoik
