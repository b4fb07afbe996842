// evoik reach: the map file, its summary, and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "batch_test_support.hpp"
#include "cli_process.hpp"
#include "evoik/reach.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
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

const std::vector<std::string> kHeader = {"ix", "iy", "iz", "x", "y", "z", "reached", "reachability"};

// The voxels solved are those whose centre lies within the reach bound (+ tol-pos) of frame 0's origin, which the
// summary gives: on a robot with a base off the origin too.
TEST(ReachCli, TheSummaryGivesTheBoundThatSaysWhichVoxelsWereSolved) {
  TempDir dir("reach-bound");
  std::ofstream(dir / "arm.yaml") << "name: arm\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
                                     "  - {type: revolute, a: 300, alpha: 0, d: 0, theta: 0}\n"
                                     "  - {type: revolute, a: 200, alpha: 0, d: 0, theta: 0}\n"
                                     "base: {xyz: [400, 0, 0], zyx: [0, 0, 0]}\n";
  const test::Process p = run_evoik({"reach", "--robot", (dir / "arm.yaml").string(), "--voxel", "100", "--orientation", "none",
                                     "--tol-pos", "2", "--threads", "1", "--out", (dir / "map.csv").string(), "--json"});
  ASSERT_EQ(p.code, 0) << p;
  const nlohmann::json j = nlohmann::json::parse(p.out);
  EXPECT_DOUBLE_EQ(j["reach_bound"].get<double>(), 500.0);
  EXPECT_EQ(j["reach_bound_centre"].dump(), "[400.0,0.0,0.0]");
  EXPECT_DOUBLE_EQ(j["tolerance_position_mm"].get<double>(), 2.0);
  const auto map = read_csv(dir / "map.csv");
  long within = 0;
  for (size_t i = 1; i < map.size(); ++i)
    within += std::hypot(std::stod(map[i][3]) - 400, std::stod(map[i][4]), std::stod(map[i][5])) <=
              j["reach_bound"].get<double>() + j["tolerance_position_mm"].get<double>();
  EXPECT_EQ(j["voxels_within_reach_bound"].get<long>(), within);
  EXPECT_GT(within, 0);
  EXPECT_LT(within, j["voxels"].get<long>());
}

TEST(ReachCli, WritesTheMapTheLibraryMakes) {
  // the UR5 declares metres: the voxel, the box and the centres are in metres
  TempDir dir("reach");
  const fs::path out = dir / "map.csv";
  const std::vector<std::string> args = {"reach", "--robot", "ur5", "--voxel", "0.25", "--box", "-0.9,-0.9,-0.4,0.9,0.9,1.0",
                                         "--directions", "5", "--rolls", "2", "--max-generations", "60", "--seed", "3",
                                         "--threads", "2", "--out", out.string()};
  const test::Process p = run_evoik(args);
  ASSERT_EQ(p.code, 0) << p;
  EXPECT_NE(p.out.find("grid          8 x 8 x 6 voxels of 0.25 m over [-0.9, 0.9] x [-0.9, 0.9] x [-0.4, 1] m"), std::string::npos) << p;
  EXPECT_NE(p.out.find("orientations  10 per voxel (5 tool z axes x 2 rolls)"), std::string::npos) << p;
  const auto rows = read_csv(out);
  ASSERT_EQ(rows.size(), 1u + 8 * 8 * 6);
  EXPECT_EQ(rows[0], kHeader);

  SolverOptions o;
  o.max_generations = 60;
  o.seed = 3;
  Solver solver(load_robot("ur5"), o, make_threads_backend(2));
  const ReachGrid grid({-0.9, -0.9, -0.4}, {0.9, 0.9, 1.0}, 0.25);
  ReachOptions ro;
  ro.directions = 5;
  ro.rolls = 2;
  size_t line = 1;
  int reached_voxels = 0;
  map_reach(solver, grid, ro, [&](const ReachCell& c) {
    ASSERT_LT(line, rows.size());
    const auto& r = rows[line++];
    ASSERT_EQ(r.size(), 8u);
    EXPECT_EQ(std::stoi(r[0]), c.cell[0]);
    EXPECT_EQ(std::stoi(r[1]), c.cell[1]);
    EXPECT_EQ(std::stoi(r[2]), c.cell[2]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(r[static_cast<size_t>(3 + k)]), c.centre[k], 1e-9) << "line " << line;
    EXPECT_EQ(std::stoi(r[6]), c.reached) << "line " << line;
    EXPECT_NEAR(std::stod(r[7]), c.reached / 10.0, 1e-9);
    reached_voxels += c.reached > 0;
  });
  EXPECT_GT(reached_voxels, 20);
  EXPECT_LT(reached_voxels, 8 * 8 * 6 - 20);
}

TEST(ReachCli, ReachedOnlyAndJson) {
  TempDir dir("reach");
  const std::vector<std::string> common = {"reach", "--robot", "puma560", "--voxel", "250", "--orientation", "z-axis",
                                           "--directions", "4", "--max-generations", "40"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> a = common;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const test::Process all = run_evoik(with({"--out", (dir / "all.csv").string()}));
  ASSERT_EQ(all.code, 0) << all;
  EXPECT_NE(all.out.find("orientations  4 per voxel (tool z axes, the rotation about them free)"), std::string::npos) << all;
  const test::Process some = run_evoik(with({"--out", (dir / "some.csv").string(), "--reached-only", "--json"}));
  ASSERT_EQ(some.code, 0) << some;
  const auto a = read_csv(dir / "all.csv"), s = read_csv(dir / "some.csv");
  std::vector<std::vector<std::string>> reached = {a[0]};
  long targets = 0;
  for (size_t i = 1; i < a.size(); ++i) {
    targets += std::stoi(a[i][6]);
    if (a[i][6] != "0") reached.push_back(a[i]);
  }
  EXPECT_EQ(s, reached) << "--reached-only: the lines of the reached voxels";
  ASSERT_GT(reached.size(), 10u);

  const auto j = nlohmann::json::parse(some.out);
  EXPECT_EQ(j["robot"], "puma560");
  EXPECT_EQ(j["orientation"], "z-axis");
  EXPECT_EQ(j["length_unit"], "mm");
  EXPECT_DOUBLE_EQ(j["voxel"].get<double>(), 250.0);
  EXPECT_EQ(j["orientations_per_voxel"], 4);
  EXPECT_EQ(j["max_generations"], 40);
  EXPECT_EQ(j["stall_generations"], 0);
  EXPECT_EQ(j["population"], 16);  // the method's default m, resolved
  EXPECT_EQ(j["parents"], 4);
  const auto grid = j["grid"].get<std::vector<int>>();
  ASSERT_EQ(grid.size(), 3u);
  EXPECT_EQ(j["voxels"].get<long>(), static_cast<long>(grid[0]) * grid[1] * grid[2]);
  EXPECT_EQ(j["voxels"].get<size_t>(), a.size() - 1);
  EXPECT_EQ(j["voxels_reached"].get<size_t>(), reached.size() - 1);
  EXPECT_EQ(j["targets_reached"].get<long>(), targets);
  EXPECT_NEAR(j["volume_reached_m3"].get<double>(), (reached.size() - 1) * 0.25 * 0.25 * 0.25, 1e-12);
  const double bound_mm = load_robot("puma560").reach_bound() * 1000;
  EXPECT_NEAR(j["box_min"][0].get<double>(), -bound_mm, 1e-6);
  EXPECT_NEAR(j["box_max"][2].get<double>(), bound_mm, 1e-6);
  // the bound and its centre, from which a map's reader tells the voxels not solved from those not reached
  EXPECT_NEAR(j["reach_bound"].get<double>(), bound_mm, 1e-6);
  EXPECT_EQ(j["reach_bound_centre"].dump(), "[0.0,0.0,0.0]");
  long within = 0;  // centres within the reach bound (+ the 1 mm tolerance), counted here
  for (size_t i = 1; i < a.size(); ++i)
    within += std::hypot(std::stod(a[i][3]), std::stod(a[i][4]), std::stod(a[i][5])) <= j["reach_bound"].get<double>() + 1.0;
  EXPECT_EQ(j["voxels_within_reach_bound"].get<long>(), within);
  EXPECT_LT(within, j["voxels"].get<long>());
  EXPECT_EQ(j["targets_solved"].get<long>(), 4 * j["voxels_within_reach_bound"].get<long>());
}

TEST(ReachCli, BadInputIsExitTwoWithNoMapLeft) {
  TempDir dir("reach");
  const fs::path out = dir / "map.csv";
  const std::string slide = (dir / "slide.yaml").string(), far = (dir / "far.yaml").string();
  std::ofstream(slide) << "name: slide\nconvention: standard\nunits: {length: mm, angle: deg}\n"
                          "joints:\n  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0}\n";
  std::ofstream(far) << "name: far\nconvention: standard\nunits: {length: m, angle: deg}\njoints:\n"
                        "  - {type: prismatic, a: 0, alpha: 90, d: 0, theta: 0, min: -9e5, max: 9e5}\n"
                        "  - {type: prismatic, a: 0, alpha: 90, d: 0, theta: 90, min: -9e5, max: 9e5}\n";
  const std::vector<std::string> robot_files = {"far.yaml", "slide.yaml"};
  const auto files = [&] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> base = {"reach", "--robot", "puma560", "--out", out.string()};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--voxel", "0"}, "--voxel: expected a length above 0 and at most 1e+09 mm, found 0"},
      {{"--voxel", "-5"}, "--voxel: expected a length above 0 and at most 1e+09 mm, found -5"},
      {{"--voxel", "2e9"}, "--voxel: expected a length above 0 and at most 1e+09 mm, found 2e+09"},
      {{"--voxel", "0x10"}, "--voxel: expected a decimal number, found '0x10'"},
      {{"--voxel", ""}, "--voxel: expected a decimal number, found ''"},
      {{"--voxel", "inf"}, "--voxel: expected a decimal number, found 'inf'"},
      {{"--voxel", "100", "--box", "0,0,0,1,1"}, "--box: expected 6 values"},
      {{"--voxel", "100", "--box", "0,0,0,1,-1,1"}, "--box: expected y0 <= y1, found 0 mm > -1 mm"},
      {{"--voxel", "100", "--box", "0,0,0,1,1,x"}, "--box: expected x0,y0,z0,x1,y1,z1 in mm, found 'x'"},
      {{"--voxel", "100", "--box", "0,0,0,2e9,1,1"}, "--box: expected coordinates within 1e+09 mm of the base, found 2e+09"},
      {{"--voxel", "0.001"}, "--voxel: expected at most 2147483647 voxels in the box, found 7.22e+18"},
      {{"--voxel", "10", "--directions", "1000"}, "--voxel: expected at most 4294967296 targets"},
      {{"--voxel", "100", "--directions", "0"}, "--directions: expected an integer from 1 to 100000, found '0'"},
      {{"--voxel", "100", "--directions", "1.5"}, "--directions: expected a decimal integer, found '1.5'"},
      {{"--voxel", "100", "--directions", "0x10"}, "--directions: expected a decimal integer, found '0x10'"},
      {{"--voxel", "100", "--directions", "1000", "--rolls", "101"}, "--directions x rolls: expected at most 100000 orientations per voxel, found 101000"},
      {{"--voxel", "100", "--rolls", "3601"}, "--rolls: expected an integer from 1 to 3600, found '3601'"},
      {{"--voxel", "100", "--chunk", "0"}, "--chunk: expected an integer from 1 to 16777216, found '0'"},
      {{"--voxel", "100", "--orientation", "z-axis", "--rolls", "2"}, "--rolls: applies to --orientation full"},
      {{"--voxel", "100", "--orientation", "none", "--directions", "4"}, "--directions: does not apply with --orientation none"},
      {{"--voxel", "100", "--solutions", "2"}, "--solutions: does not apply to reach"},
      {{"--voxel", "100", "--start", "0,0,0,0,0,999"}, "--start: expected q6 within"},
      {{"--voxel", "100", "--backend", "threads", "--device", "0"}, "--device: applies to the OpenCL backend"},
  };
  for (const auto& [more, says] : cases) {
    std::vector<std::string> a = base;
    a.insert(a.end(), more.begin(), more.end());
    const test::Process p = run_evoik(a);
    EXPECT_EQ(p.code, 2) << p;
    EXPECT_NE(p.err.find(says), std::string::npos) << "expected: " << says << "\n" << p;
    EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << "one line\n" << p;
    EXPECT_EQ(files(), robot_files) << "no map, no temporary\n" << p;
  }
  const test::Process unbounded = run_evoik({"reach", "--robot", slide, "--voxel", "10", "--out", out.string()});
  EXPECT_EQ(unbounded.code, 2) << unbounded;
  EXPECT_NE(unbounded.err.find("--box: slide's reach is unbounded (a prismatic joint without limits): give the box"), std::string::npos) << unbounded;
  const test::Process beyond = run_evoik({"reach", "--robot", far, "--voxel", "1000", "--out", out.string()});
  EXPECT_EQ(beyond.code, 2) << beyond;
  EXPECT_NE(beyond.err.find("--box: far's reach bound is beyond the 1e+06 m from the base that targets may lie within: give the box"),
            std::string::npos) << beyond;
  for (const std::string to : {"-", "/dev/stdout"}) {
    const test::Process json_out = run_evoik({"reach", "--robot", "scara", "--voxel", "100", "--json", "--out", to});
    EXPECT_EQ(json_out.code, 2) << json_out;
    EXPECT_NE(json_out.err.find("--json: prints to standard output, where --out " + to + " writes the map"), std::string::npos) << json_out;
  }
  EXPECT_EQ(files(), robot_files);
  // the generation cap's default is the map's, and --help says it
  const test::Process help = run_evoik({"reach", "--help"});
  EXPECT_EQ(help.code, 0) << help;
  EXPECT_NE(help.out.find("generation cap (default 100)"), std::string::npos) << help;
}

TEST(ReachCli, MapOnStandardOutputSummaryOnStderr) {
  for (const std::string to : {"-", "/dev/stdout"}) {
    const test::Process p = run_evoik({"reach", "--robot", "scara", "--voxel", "200", "--box", "-600,-600,0,600,600,0",
                                       "--orientation", "none", "--out", to, "--progress"});
    ASSERT_EQ(p.code, 0) << p;
    EXPECT_EQ(p.out.substr(0, p.out.find('\n')), "ix,iy,iz,x,y,z,reached,reachability") << p;
    EXPECT_EQ(std::count(p.out.begin(), p.out.end(), '\n'), 1 + 6 * 6) << "the map alone on stdout\n" << p;
    EXPECT_NE(p.err.find("orientations  1 per voxel (position only)"), std::string::npos) << p;
    EXPECT_NE(p.err.find("-> /dev/stdout\n"), std::string::npos) << "'-' named as its errors name it\n" << p;
    EXPECT_NE(p.err.find("evoik reach: 36 of 36 voxels (100.0 %)\n"), std::string::npos) << "--progress: the last line\n" << p;
  }
}

// Said before the work (a review): a voxel larger than the box along an axis (one voxel covers it, reaching past
// it), and a map of many millions of targets (here cut short: the note comes before the first solve).
TEST(ReachCli, NotesAVoxelPastTheBoxAndAMapOfManyMillions) {
  const test::Process wide = run_evoik({"reach", "--robot", "scara", "--voxel", "200", "--box", "-600,-600,0,600,-550,0",
                                        "--orientation", "none", "--out", "-"});
  ASSERT_EQ(wide.code, 0) << wide;
  EXPECT_NE(wide.err.find("evoik: note: --voxel 200 mm is larger than the box along y (50 mm): one voxel covers it, its centre the "
                          "box's middle\n"),
            std::string::npos) << wide;
  EXPECT_EQ(wide.err.find("along x"), std::string::npos) << wide;
  EXPECT_EQ(wide.err.find("along z"), std::string::npos) << "an extent of 0 is a plane, not a voxel too large\n" << wide;
  const test::TempDir dir("many");
  const test::Process many = run_evoik({"reach", "--robot", "puma560", "--voxel", "10", "--out", (dir / "map.csv").string()}, {},
                                       "timeout 3 ");
  EXPECT_NE(many.err.find("evoik: note: 189835984 targets (7301384 voxels x 26 orientations): a larger --voxel, fewer --directions or a smaller --box for a "
                          "quicker map\n"),
            std::string::npos) << many;
  const test::Process fine = run_evoik({"reach", "--robot", "scara", "--voxel", "200", "--box", "-600,-600,0,600,600,0",
                                        "--orientation", "none", "--out", "-"});
  EXPECT_EQ(fine.err.find("note"), std::string::npos) << fine;
}

TEST(ReachCli, CentresAndBoxInTheRobotsUnits) {
  // the Puma declares mm: --box and --voxel in mm, centres written in mm, and
  // integer flags read in decimal (010 is ten)
  TempDir dir("reach");
  const fs::path out = dir / "map.csv";
  const test::Process p = run_evoik({"reach", "--robot", "puma560", "--voxel", "300", "--box", "-600,-600,0,600,600,900",
                                     "--directions", "03", "--max-generations", "030", "--out", out.string()});
  ASSERT_EQ(p.code, 0) << p;
  EXPECT_NE(p.out.find("orientations  3 per voxel"), std::string::npos) << p;
  EXPECT_NE(p.out.find("cap 30)"), std::string::npos) << p;
  const auto rows = read_csv(out);
  SolverOptions o;
  o.max_generations = 30;
  Solver solver(load_robot("puma560"), o, make_threads_backend(2));
  ReachOptions ro;
  ro.directions = 3;
  size_t line = 1;
  int reached = 0;
  map_reach(solver, ReachGrid({-0.6, -0.6, 0}, {0.6, 0.6, 0.9}, 0.3), ro, [&](const ReachCell& c) {
    ASSERT_LT(line, rows.size());
    const auto& r = rows[line++];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(r[static_cast<size_t>(3 + k)]), c.centre[k] * 1000.0, 1e-6) << "line " << line;
    EXPECT_EQ(std::stoi(r[6]), c.reached) << "line " << line;
    reached += c.reached;
  });
  EXPECT_EQ(line, rows.size());
  EXPECT_EQ(rows.size(), 1u + 4 * 4 * 3);
  EXPECT_GT(reached, 0);
}

// reach --help offers only what reach takes: one answer per target, so none
// of the several-solutions flags (which it refuses where given).
TEST(ReachCli, HelpOffersOnlyWhatReachTakes) {
  const test::Process help = run_evoik({"reach", "--help"});
  ASSERT_EQ(help.code, 0) << help;
  for (const char* flag : {"--solutions", "--solution-generations", "--solution-separation", "--order", "--nearest", "--time-limit-ms"})
    EXPECT_EQ(help.out.find(flag), std::string::npos) << flag << " offered:\n" << help.out;
  EXPECT_NE(help.out.find("--voxel"), std::string::npos) << help.out;
  // batch refuses --time-limit-ms too, and does not offer it
  const test::Process batch = run_evoik({"batch", "--help"});
  ASSERT_EQ(batch.code, 0) << batch;
  EXPECT_EQ(batch.out.find("--time-limit-ms"), std::string::npos) << batch.out;
  EXPECT_NE(batch.out.find("--solutions"), std::string::npos) << batch.out;
  const test::Process two = run_evoik({"reach", "--robot", "puma560", "--voxel", "300", "--solutions", "2", "--out", "-"});
  EXPECT_EQ(two.code, 2) << two;
}

// Centres in the robot's unit are the box's numbers, without the rounding of
// the way through metres (150.00000000000014, -899.9999999999999 and, in
// metres, 0.04999999999999993 were printed; hunt).
TEST(ReachCli, CentresAreTheBoxsNumbers) {
  const test::Process mm = run_evoik({"reach", "--robot", "puma560", "--voxel", "300", "--box", "0,0,0,2100,300,300", "--orientation", "none",
                                      "--max-generations", "5", "--threads", "1", "--out", "-"});
  ASSERT_EQ(mm.code, 0) << mm;
  std::vector<std::string> xs;
  std::istringstream in(mm.out);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) xs.push_back(line.substr(6, line.find(',', 6) - 6));
  EXPECT_EQ(xs, (std::vector<std::string>{"150", "450", "750", "1050", "1350", "1650", "1950"})) << mm.out;
  const test::Process m = run_evoik({"reach", "--robot", "ur5", "--voxel", "0.1", "--box", "0,0,0,0.7,0.1,0.1", "--orientation", "none",
                                     "--max-generations", "5", "--threads", "1", "--out", "-"});
  ASSERT_EQ(m.code, 0) << m;
  EXPECT_NE(m.out.find("\n0,0,0,0.05,0.05,0.05,"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("\n1,0,0,0.15,0.05,0.05,"), std::string::npos) << m.out;
  // a centre near 0, the difference of larger numbers, to the digits of the box: -3.1, not -3.09999999999999 (a review)
  const test::Process near0 = run_evoik({"reach", "--robot", "puma560", "--voxel", "7", "--box", "-33.3,0,0,20.1,0,0", "--orientation",
                                         "none", "--max-generations", "5", "--threads", "1", "--out", "-"});
  ASSERT_EQ(near0.code, 0) << near0;
  xs.clear();
  std::istringstream in0(near0.out);
  std::getline(in0, line);
  while (std::getline(in0, line)) xs.push_back(line.substr(6, line.find(',', 6) - 6));
  EXPECT_EQ(xs, (std::vector<std::string>{"-31.1", "-24.1", "-17.1", "-10.1", "-3.1", "3.9", "10.9", "17.9"})) << near0.out;
}

#if EVOIK_HAS_OPENCL
// A float backend on a robot without a reach bound: a tolerance too fine at
// the grid's far corner is bad input before any voxel is solved, naming it.
TEST(ReachCli, AToleranceTooFineFarOutIsRefusedBeforeSolving) {
  EVOIK_NEED_OPENCL();
  TempDir dir("reach-float");
  test::write_file(dir / "lin.yaml", test::kRailRobot, {});
  const fs::path out = dir / "map.csv";
  const test::Process p = run_evoik({"reach", "--robot", (dir / "lin.yaml").string(), "--backend", "opencl", "--orientation", "none",
                                     "--tol-pos", "0.01", "--voxel", "2", "--box", "0.5,0,0,0.5,0,8000", "--chunk", "1", "--out",
                                     out.string()});
  EXPECT_EQ(p.code, 2) << p;
  EXPECT_NE(p.err.find("voxel (0, 0, 3999) at (0.5, 0, 7999) m: --tol-pos: 0.01 mm is finer than a float backend resolves on lin"),
            std::string::npos)
      << p;
  EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << p;
  EXPECT_FALSE(fs::exists(out));
  // the corner in the robot's length unit, as --box and the CSV give it
  std::string in_mm = test::kRailRobot;
  in_mm.replace(in_mm.find("length: m"), 9, "length: mm");
  in_mm.replace(in_mm.find("a: 0.5"), 6, "a: 500");
  test::write_file(dir / "lin_mm.yaml", in_mm, {});
  const test::Process mm = run_evoik({"reach", "--robot", (dir / "lin_mm.yaml").string(), "--backend", "opencl", "--orientation",
                                      "none", "--tol-pos", "0.01", "--voxel", "2000", "--box", "500,0,0,500,0,8000000", "--chunk",
                                      "1", "--out", out.string()});
  EXPECT_EQ(mm.code, 2) << mm;
  EXPECT_NE(mm.err.find("voxel (0, 0, 3999) at (500, 0, 7999000) mm: --tol-pos: 0.01 mm is finer"), std::string::npos) << mm;
  EXPECT_FALSE(fs::exists(out));
  // near the base the same tolerance is fine
  const test::Process near = run_evoik({"reach", "--robot", (dir / "lin.yaml").string(), "--backend", "opencl", "--orientation", "none",
                                        "--tol-pos", "0.01", "--voxel", "0.5", "--box", "0,0,0,1,1,1", "--out", out.string()});
  EXPECT_EQ(near.code, 0) << near;
}
#endif

}  // namespace
}  // namespace evoik
