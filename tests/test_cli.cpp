// The evoik CLI (host/cli), run as a process: stdout, stderr and exit codes.
// Exit codes: 0 success / converged, 1 not converged, 2 bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "cli_process.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
constexpr double kDeg = M_PI / 180.0;

const std::string kCli = EVOIK_CLI;
const std::string kSourceDir = EVOIK_SOURCE_DIR;

using CliRun = test::Process;

/// Runs the CLI with `args` in working directory `cwd` (default: the current one).
CliRun run_cli(const std::vector<std::string>& args, const std::string& cwd = "") {
  return test::run_evoik(args, {}, cwd.empty() ? "" : "cd " + test::shell_quote(cwd) + " && ");
}

bool one_line(const std::string& s) { return !s.empty() && s.back() == '\n' && s.find('\n') == s.size() - 1; }

json parse_json(const CliRun& r) {
  try {
    return json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON (" << e.what() << ")\n" << r;
    return json();
  }
}

Eigen::Vector3d vec3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

/// Each (arguments, stderr) case: exit 2, that one line on stderr, nothing on stdout.
void expect_refused(const std::vector<std::pair<std::vector<std::string>, std::string>>& cases) {
  for (const auto& [args, says] : cases) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(r.err, says) << r;
    EXPECT_EQ(r.out, "") << r;
  }
}

// Without a subcommand the message says which there are and what was found
// instead (CLI11's was "A subcommand is required", for a mistyped one too).
TEST(Cli, AMissingOrUnknownSubcommandNamesTheSubcommands) {
  const std::string names = "(robots, fk, solve, devices, batch, reach, path or serve; evoik --help says what each does)";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "evoik: expected a subcommand " + names + ", found none\n"},
      {{"slove", "--robot", "puma560"}, "evoik: expected a subcommand " + names + ", found 'slove'\n"},
      {{"--robot", "puma560"}, "evoik: expected a subcommand " + names + ", found '--robot', an option evoik does not take\n"},
  };
  expect_refused(cases);
}

// Arguments a subcommand does not take are named as given, each quoted, and
// before a required option that is missing or one another needs (CLI11 checks
// those first: "--robot is required" for `solve --bogus`, and for `solve
// --robto puma560`; and it listed unknown arguments backwards, "x --bogus").
TEST(Cli, AnUnknownArgumentIsNamedBeforeAMissingRequiredOne) {
  const std::string help = " (evoik solve --help lists what it takes)\n";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"solve", "--bogus"}, "evoik: solve does not take '--bogus'" + help},
      {{"solve", "--robto", "puma560", "--target", "0.4,0,0.3,0,0,0"}, "evoik: solve does not take '--robto' 'puma560'" + help},
      {{"solve", "--bogus", "", "a b", "\x1b"}, "evoik: solve does not take '--bogus' '' 'a b' '\\x1b'" + help},
      {{"fk", "--robot", "puma560", "--joints", "0,0,0,0,0,0", "--bogus", "x"},
       "evoik: fk does not take '--bogus' 'x' (evoik fk --help lists what it takes)\n"},
      {{"fk", "--robot", "puma560", "--joints-fle", "j.csv", "--progress"},  // not "--progress requires --joints-file"
       "evoik: fk does not take '--joints-fle' 'j.csv' (evoik fk --help lists what it takes)\n"},
      {{"batch", "--robot", "puma560", "--target", "x.csv"},
       "evoik: batch does not take '--target' 'x.csv' (evoik batch --help lists what it takes)\n"},
      {{"robots", "--", "puma560", "x"}, "evoik: robots does not take 'x' (evoik robots --help lists what it takes)\n"},
      {{"solve", "--target", "0.4,0,0.3,0,0,0"}, "evoik: --robot is required\n"},  // nothing unknown: what is missing
  };
  expect_refused(cases);
}

// ---------------------------------------------------------------------------
// robots

TEST(CliRobots, ListsTheWholeCatalog) {
  const CliRun r = run_cli({"robots"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
  for (const std::string& name : catalog_names()) {
    const RobotModel m = load_catalog_robot(name);
    // one row per robot: name, DoF, joint types, convention
    std::istringstream lines(r.out);
    std::string line;
    bool found = false;
    while (std::getline(lines, line)) {
      std::istringstream words(line);
      std::string n, dof, types, conv;
      std::string units;
      words >> n >> dof >> types >> conv;
      std::getline(words >> std::ws, units);
      if (n != name) continue;
      found = true;
      EXPECT_EQ(dof, std::to_string(m.dof())) << line;
      EXPECT_EQ(types, m.joint_types_string()) << line;
      EXPECT_EQ(conv, m.convention() == DhConvention::Standard ? "standard" : "modified") << line;
      EXPECT_EQ(units, m.declared_units().length_name() + ", " + m.declared_units().angle_name()) << line;
    }
    EXPECT_TRUE(found) << name << " missing\n" << r;
  }
  EXPECT_EQ(catalog_names().size(), 7u);
}

// An empty name (an empty "$ROBOT") is no request for the catalog: it listed it, exit 0 (a review). A catalog
// name that is also a file here is the catalog's, and a note says how to name the file.
TEST(CliRobots, AnEmptyNameIsRefusedAndACatalogNameBesideAFileIsNoted) {
  const CliRun empty = run_cli({"robots", ""});
  EXPECT_EQ(empty.code, 2) << empty;
  EXPECT_EQ(empty.out, "") << empty;
  EXPECT_NE(empty.err.find("found ''"), std::string::npos) << empty;
  const test::TempDir dir("beside");
  std::ofstream(dir / "kuka") << "name: mine\n";
  const CliRun beside = run_cli({"robots", "kuka"}, (dir / "").string());
  EXPECT_EQ(beside.code, 0) << beside;
  EXPECT_NE(beside.out.find("kuka: 6 joints"), std::string::npos) << beside;
  EXPECT_EQ(beside.err, "evoik: note: 'kuka' is the catalog's robot; for the file of that name here, give ./kuka\n") << beside;
  EXPECT_EQ(run_cli({"robots", "kuka"}).err, "") << "no note without such a file";
  const test::TempDir folder("beside-folder");
  std::filesystem::create_directory(folder / "kuka");
  EXPECT_EQ(run_cli({"robots", "kuka"}, (folder / "").string()).err, "") << "a folder of that name is no robot file (a review)";
}

TEST(CliRobots, JsonListHasAllSeven) {
  const CliRun r = run_cli({"robots", "--json"});
  ASSERT_EQ(r.code, 0) << r;
  const json j = parse_json(r);
  ASSERT_TRUE(j.is_array()) << r;
  std::vector<std::string> names;
  for (const auto& e : j) names.push_back(e.at("name").get<std::string>());
  EXPECT_EQ(names, catalog_names());
}

TEST(CliRobots, PrintsTheKukaTable) {
  const CliRun r = run_cli({"robots", "kuka"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("kuka: 6 joints (RRRRRR), standard D-H"), std::string::npos) << r;
  EXPECT_NE(r.out.find("lengths in mm, angles in deg"), std::string::npos) << r;
  // Table I(b): the six rows, in order, with a, alpha, d, theta, min, max, home
  const std::vector<std::vector<std::string>> rows = {
      {"1", "revolute", "750.0000", "-90.0000", "700.0000", "0.0000"},
      {"2", "revolute", "1250.0000", "0.0000", "0.0000", "0.0000"},
      {"3", "revolute", "-55.0000", "-90.0000", "0.0000", "0.0000"},
      {"4", "revolute", "0.0000", "90.0000", "1500.0000", "0.0000"},
      {"5", "revolute", "0.0000", "90.0000", "0.0000", "0.0000"},
      {"6", "revolute", "0.0000", "180.0000", "-230.0000", "0.0000"},
  };
  std::istringstream lines(r.out);
  std::string line;
  size_t next = 0;
  while (std::getline(lines, line) && next < rows.size()) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.size() >= 6 && w[0] == rows[next][0]) {
      EXPECT_EQ(std::vector<std::string>(w.begin(), w.begin() + 6), rows[next]) << line;
      ++next;
    }
  }
  EXPECT_EQ(next, rows.size()) << r;
}

TEST(CliRobots, TakesTheRobotAsEveryCommandDoesToo) {
  // `robots --robot FILE`, as the other commands take it, was refused ("robots does not take '--robot'"; a review)
  const CliRun positional = run_cli({"robots", "kuka"});
  const CliRun named = run_cli({"robots", "--robot", "kuka"});
  ASSERT_EQ(named.code, 0) << named;
  EXPECT_EQ(named.out, positional.out);
  const CliRun both = run_cli({"robots", "kuka", "--robot", "ur5"});
  EXPECT_EQ(both.code, 2) << "one robot: " << both;
  // told as given (it said "--robot: expected once, found 2 times" of a --robot typed once; a review)
  EXPECT_EQ(both.err, "evoik: robots: expected one robot, as its first argument or as --robot, found 2\n") << both;
}

TEST(CliRobots, PrintsARobotFileAndRejectsABadOne) {
  const CliRun good = run_cli({"robots", kSourceDir + "/tests/data/good_rrp.yaml"});
  EXPECT_EQ(good.code, 0) << good;
  EXPECT_NE(good.out.find("good-rrp: 3 joints (RRP)"), std::string::npos) << good;
  {  // one joint, in the singular (and its column q1, not q1..q1)
    const test::TempDir dir("one-joint");
    std::ofstream(dir / "one.yaml") << "name: one\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
                                      "  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0}\n";
    const CliRun one = run_cli({"robots", (dir / "one.yaml").string()});
    EXPECT_NE(one.out.find("one: 1 joint (R)"), std::string::npos) << one;
    std::ofstream(dir / "t.csv") << "x,y,z\n";
    const CliRun header = run_cli({"batch", "--robot", (dir / "one.yaml").string(), "--targets", (dir / "t.csv").string(), "--out",
                                   (dir / "o.csv").string()});
    EXPECT_NE(header.err.find("or 7 (x,y,z,a,b,c,q1)"), std::string::npos) << header;
    std::ofstream(dir / "home.yaml") << "name: one\nconvention: standard\nunits: {length: mm, angle: deg}\nhome: 3\njoints:\n"
                                       "  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0}\n";
    const CliRun home = run_cli({"robots", (dir / "home.yaml").string()});
    EXPECT_NE(home.err.find("expected a list of 1 number for home"), std::string::npos) << home;
  }
  const std::string bad = kSourceDir + "/tests/data/bad_alpha_typo.yaml";
  const CliRun r = run_cli({"robots", bad});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(r.out, "") << r;
  EXPECT_TRUE(one_line(r.err)) << r;
  EXPECT_NE(r.err.find(bad + ":7: expected a key in joint 2 (one of: a, alpha, d, max, min, theta, type), found 'alpah'"), std::string::npos) << r;
}

// A value a hair past a bound in degrees (57295779.513082325 deg is 1000000.0000000001 rad) is refused on its
// line, saying the bound to the digits that tell (it was "FILE:1: robot 'edge': expected |joint 1 alpha| <= 1e+06
// rad, found 1e+06", from the model).
TEST(CliRobots, AnAngleAHairPastTheBoundNamesItsLine) {
  const std::string bad = kSourceDir + "/tests/data/bad_angle_past_bound.yaml";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"robots", bad}, {"solve", "--robot", bad, "--target", "0,0,0,0,0,0"}}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_EQ(r.err, "evoik: " + bad + ":6: expected |joint 1 alpha| <= 1e+06 rad (57295779.51308232 deg), found 57295779.513082325\n") << r;
  }
}

// A robot file of one comma: yaml-cpp's LoadAll read it as empty documents without end, and `evoik robots`
// took all memory (run here within 20 s and 1 GB).
TEST(CliRobots, ACommaWhereAValueMayBeginIsASyntaxError) {
  const test::TempDir dir("comma");
  const std::string file = (dir / "comma.yaml").string();
  std::ofstream(file) << "- 1\n,\n";
  // (a sanitizer's runtime does not start under ulimit -v: there the 20 s alone)
  const CliRun r = test::run_evoik({"robots", file}, {}, test::kSanitizerRuntime ? "timeout 20 " : "ulimit -v 1000000; timeout 20 ");
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(r.err, "evoik: " + file + ":2: expected valid YAML, found a syntax error: ',' where a value was expected\n") << r;
}

TEST(CliRobots, JsonWritesNoNegativeZero) {
  const test::TempDir dir("neg0");
  const std::string file = (dir / "z.yaml").string();
  std::ofstream(file) << "name: z\nconvention: standard\nunits: {length: m, angle: rad}\njoints:\n"
                         "  - {type: revolute, a: -0, alpha: -0, d: -0, theta: -0, min: -0, max: 1}\nhome: [-0]\n"
                         "tool: {xyz: [-0, 0, 0]}\n";
  const CliRun r = run_cli({"robots", file, "--json"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.out.find("-0"), std::string::npos) << r;
  // nor the text: its table, tool line and home (they printed -0.0000), and fk's pose (a y of -1e-17 did)
  const CliRun text = run_cli({"robots", file});
  ASSERT_EQ(text.code, 0) << text;
  EXPECT_EQ(text.out.find("-0"), std::string::npos) << text;
  const CliRun fk = run_cli({"fk", "--robot", "scara", "--joints", "0,0,0,0"});
  ASSERT_EQ(fk.code, 0) << fk;
  EXPECT_NE(fk.out.find("position   600.0000, 0.0000, -114.5000  (mm)"), std::string::npos) << fk;
}

// Messages are one line whatever a name or a value holds: a newline in a
// robot file's path, a control character in a flag's value (CLI11 quoted it
// as typed).
TEST(CliRobots, MessagesAreOneLineWhateverTheyQuote) {
  const CliRun path = run_cli({"robots", "/tmp/no\nsuch.yaml"});
  EXPECT_EQ(path.code, 2) << path;
  EXPECT_TRUE(one_line(path.err)) << path;
  EXPECT_NE(path.err.find("/tmp/no\\x0asuch.yaml: expected a readable robot file, found no such file"), std::string::npos) << path;
  const CliRun flag = run_cli({"solve", "--robot", "puma560", "--target", "1,2,3,4,5,6", "--method", "evoik\nsecond"});
  EXPECT_EQ(flag.code, 2) << flag;
  EXPECT_TRUE(one_line(flag.err)) << flag;
  EXPECT_NE(flag.err.find("--method: expected evoik or paper, found 'evoik\\x0asecond'"), std::string::npos) << flag;
}

// Text output gives a quantity the decimals its unit needs: 4 in mm and deg,
// 6 in m and rad (the UR5's d1 = 0.089159 m was shown as 0.0892, and metre
// positions to 0.1 mm).
TEST(CliRobots, TextDecimalsFollowTheUnits) {
  const CliRun ur5 = run_cli({"robots", "ur5"});
  EXPECT_NE(ur5.out.find("   0.000000    90.0000   0.089159     0.0000  -360.0000"), std::string::npos) << ur5;
  const CliRun fk = run_cli({"fk", "--robot", "ur5", "--joints", "10,20,30,40,50,60"});
  EXPECT_NE(fk.out.find("position   -0.520253, -0.256286, -0.419726  (m)"), std::string::npos) << fk;
  EXPECT_NE(fk.out.find("zyx        -146.1413, "), std::string::npos) << fk;
  const CliRun kuka = run_cli({"robots", "kuka"});
  EXPECT_NE(kuka.out.find("reach bound: 4060.9142 mm"), std::string::npos) << kuka;
  const CliRun panda = run_cli({"solve", "--robot", "panda", "--target", "0.4,0.1,0.5,3.14159,0,0", "--threads", "1"});
  EXPECT_EQ(panda.code, 0) << panda;
  const size_t at = panda.out.find("joints       ");
  ASSERT_NE(at, std::string::npos) << panda;
  const std::string first = panda.out.substr(at + 13, panda.out.find(',', at) - at - 13);
  EXPECT_EQ(first.size() - first.find('.') - 1, 6u) << "six decimals in rad: " << first;
}

// A robot smaller than its length unit shows its lengths to four significant
// digits, and errors show two digits past their tolerance's first: a 2 um arm
// in m printed its positions as 0.000001 m, its slide as 0.000000 and its
// error at a 1e-5 mm tolerance as 0.0000 mm.
TEST(CliRobots, TextShowsTheDigitsOfARobotSmallerThanItsUnit) {
  const test::TempDir dir("tiny-text");
  std::ofstream(dir / "tiny.yaml") << "name: tiny\nconvention: standard\nunits: {length: m, angle: deg}\njoints:\n"
                                     "  - {type: revolute, a: 1e-6, alpha: 90, d: 0, theta: 0, min: -170, max: 170}\n"
                                     "  - {type: prismatic, a: 0, alpha: -90, d: 0, theta: 0}\n"
                                     "  - {type: revolute, a: 1e-6, alpha: 0, d: 0, theta: 0, min: -170, max: 170}\n";
  const std::string file = (dir / "tiny.yaml").string();
  const CliRun table = run_cli({"robots", file});
  EXPECT_NE(table.out.find("  1   revolute 0.000001000    90.0000 0.000000000"), std::string::npos) << table;
  const CliRun fk = run_cli({"fk", "--robot", file, "--joints", "0,1.5e-6,0"});
  EXPECT_NE(fk.out.find("position   0.000002000, -0.000001500, 0.000000000  (m)"), std::string::npos) << fk;
  const CliRun solve = run_cli({"solve", "--robot", file, "--target", "0.000002,-0.0000015,0,0,0,0", "--orientation", "none",
                                "--tol-pos", "1e-5", "--threads", "1"});
  EXPECT_EQ(solve.code, 0) << solve;
  const size_t j = solve.out.find("joints       ");
  ASSERT_NE(j, std::string::npos) << solve;
  const size_t slide = solve.out.find(", ", j) + 2;
  const std::string q2 = solve.out.substr(slide, solve.out.find(',', slide) - slide);
  EXPECT_EQ(q2.size() - q2.find('.') - 1, 9u) << "the slide to 1 nm: " << q2 << "\n" << solve;
  EXPECT_NE(q2, "0.000000000") << solve;
  const size_t at = solve.out.find("error        ");
  ASSERT_NE(at, std::string::npos) << solve;
  EXPECT_EQ(solve.out.substr(at + 13, 10), "0.0000000 ") << "seven decimals at 1e-5 mm\n" << solve;
  const CliRun puma = run_cli({"solve", "--robot", "puma560", "--target", "400,150,480,0,0,0", "--threads", "1"});
  EXPECT_NE(puma.out.find(" mm, "), std::string::npos) << puma;
  const size_t e = puma.out.find("error        ");
  ASSERT_NE(e, std::string::npos) << puma;
  EXPECT_EQ(puma.out.find('.', e) + 5, puma.out.find(" mm", e)) << "four decimals at 1 mm\n" << puma;
}

// The D-H table keeps its columns apart whatever the magnitudes: a length of
// 1e5 or more in the file's unit (d = -399999.7 m, as the URDF converter writes
// for nearly parallel axes) ran into the column before it ("0.0001-399999.700000").
TEST(CliRobots, TableColumnsStayApartWhateverTheMagnitude) {
  const test::TempDir dir("wide");
  const std::string file = (dir / "wide.yaml").string();
  std::ofstream(file) << "name: wide\nconvention: standard\nunits: {length: m, angle: deg}\njoints:\n"
                         "  - {type: revolute, a: 0, alpha: 0.0001, d: -399999.7, theta: 90, min: -171.8873, max: 171.8873}\n"
                         "  - {type: revolute, a: -999999.5, alpha: -123456.5, d: 400000, theta: -99999.25, min: -1000000, max: 999999}\n"
                         "  - {type: prismatic, a: 0.3, alpha: 0, d: 0, theta: 0, min: -999999.999, max: 0}\n";
  const CliRun r = run_cli({"robots", file});
  ASSERT_EQ(r.code, 0) << r;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);  // "wide: 3 joints ..."
  std::vector<std::vector<std::string>> table;
  std::size_t length = 0;
  while (std::getline(lines, line) && line.rfind("tool:", 0) != 0) {
    std::istringstream fields(line);
    std::vector<std::string> row;
    for (std::string f; fields >> f;) row.push_back(f);
    EXPECT_EQ(row.size(), 9u) << "columns run together in '" << line << "'\n" << r;
    if (length == 0) length = line.size();
    EXPECT_EQ(line.size(), length) << "the columns line up: '" << line << "'\n" << r;
    table.push_back(row);
  }
  ASSERT_EQ(table.size(), 4u) << r;
  EXPECT_EQ(table[0], (std::vector<std::string>{"#", "type", "a", "alpha", "d", "theta", "min", "max", "home"}));
  EXPECT_EQ(table[1][3], "0.0001") << r;
  EXPECT_EQ(table[1][4], "-399999.700000") << r;
  EXPECT_EQ(table[2][2], "-999999.500000") << r;
  EXPECT_EQ(table[2][3], "-123456.5000") << r;
  EXPECT_EQ(table[2][5], "-99999.2500") << r;
  EXPECT_EQ(table[2][6], "-1000000.0000") << r;
  EXPECT_EQ(table[3][6], "-999999.999000") << r;
  // a table of usual values prints as before: 3 characters for '#', 11 for every other column
  const CliRun kuka = run_cli({"robots", "kuka"});
  EXPECT_NE(kuka.out.find("\n  #       type          a      alpha          d      theta        min        max       home\n"),
            std::string::npos) << kuka;
}

// robots prints the reach bound (frame 0 to the tool point, the file's length
// unit): the Puma's a and d summed as the bound sums them, none where a
// prismatic joint has no limits.
TEST(CliRobots, TheReachBound) {
  const RobotModel puma = load_catalog_robot("puma560");
  double mm = 0;
  for (const Joint& j : puma.joints()) mm += std::hypot(j.a, j.d) * 1000;
  const CliRun table = run_cli({"robots", "puma560"});
  ASSERT_EQ(table.code, 0) << table;
  std::ostringstream line;
  line << std::fixed << std::setprecision(4) << "reach bound: " << mm << " mm from frame 0's origin";
  EXPECT_NE(table.out.find(line.str()), std::string::npos) << line.str() << "\n" << table;
  EXPECT_NEAR(parse_json(run_cli({"robots", "puma560", "--json"})).at("reach_bound").get<double>(), mm, 1e-9);
  const test::TempDir dir("reach");
  const std::string file = (dir / "free.yaml").string();
  std::ofstream(file) << "name: free\nconvention: standard\nunits: {length: m, angle: deg}\njoints:\n"
                         "  - {type: revolute, a: 0.3, alpha: 0, d: 0, theta: 0}\n  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0}\n";
  EXPECT_NE(run_cli({"robots", file}).out.find("reach bound: none (a prismatic joint without limits)"), std::string::npos);
  EXPECT_TRUE(parse_json(run_cli({"robots", file, "--json"})).at("reach_bound").is_null());
}

// A robot file with a base: the Kuka on a 500 mm pedestal, turned 90 degrees
// about z. robots prints the base, fk gives base-frame poses (the Kuka's,
// moved), solve takes base-frame targets.
TEST(CliRobots, ARobotOnABase) {
  const test::TempDir dir("base");
  const std::string file = (dir / "kuka-pedestal.yaml").string();
  std::ofstream(file) << catalog_yaml("kuka") << "base: {xyz: [0, 0, 500], zyx: [90, 0, 0]}\n";
  const CliRun table = run_cli({"robots", file});
  ASSERT_EQ(table.code, 0) << table;
  EXPECT_NE(table.out.find("base: xyz [0.0000, 0.0000, 500.0000] mm, zyx [90.0000, 0.0000, 0.0000] deg"), std::string::npos) << table;
  const CliRun j = run_cli({"robots", file, "--json"});
  ASSERT_EQ(j.code, 0) << j;
  const json base = parse_json(j).at("base");
  EXPECT_EQ(base.at("xyz"), json::parse("[0.0, 0.0, 500.0]")) << j;
  EXPECT_NEAR(base.at("zyx")[0].get<double>(), 90.0, 1e-12) << j;
  EXPECT_EQ(parse_json(run_cli({"robots", "kuka", "--json"})).at("base"), json::parse(R"({"xyz": [0.0, 0.0, 0.0], "zyx": [0.0, 0.0, 0.0]})"));

  const std::string q = "10,-100,20,30,40,50";
  const json plain = parse_json(run_cli({"fk", "--robot", "kuka", "--joints", q, "--json"}));
  const CliRun moved = run_cli({"fk", "--robot", file, "--joints", q, "--json"});
  ASSERT_EQ(moved.code, 0) << moved;
  const json p = parse_json(moved);
  // (x, y, z) -> (-y, x, z + 500); the yaw turns by 90 degrees
  EXPECT_NEAR(p.at("position")[0].get<double>(), -plain.at("position")[1].get<double>(), 1e-9) << moved;
  EXPECT_NEAR(p.at("position")[1].get<double>(), plain.at("position")[0].get<double>(), 1e-9) << moved;
  EXPECT_NEAR(p.at("position")[2].get<double>(), plain.at("position")[2].get<double>() + 500.0, 1e-9) << moved;
  EXPECT_NEAR(std::remainder(p.at("zyx")[0].get<double>() - plain.at("zyx")[0].get<double>() - 90.0, 360.0), 0.0, 1e-9) << moved;
  EXPECT_NEAR(p.at("zyx")[1].get<double>(), plain.at("zyx")[1].get<double>(), 1e-9) << moved;

  std::ostringstream target;
  target << std::setprecision(12);
  for (int i = 0; i < 3; ++i) target << p.at("position")[i].get<double>() << ",";
  for (int i = 0; i < 3; ++i) target << p.at("zyx")[i].get<double>() << (i < 2 ? "," : "");
  const CliRun solve = run_cli({"solve", "--robot", file, "--target", target.str(), "--json", "--threads", "1"});
  EXPECT_EQ(solve.code, 0) << solve;
  EXPECT_TRUE(parse_json(solve).at("converged").get<bool>()) << solve;
}

// ---------------------------------------------------------------------------
// fk

struct KukaRow {
  const char* joints;
  double x, y, z, a, b, c;
};

// Table II(b) of the paper: joint solutions and the poses they were found for.
const KukaRow kKukaTableII[] = {
    {"123.12,-163.63,68.77,159.31,120.49,74.31", -560, 730, 1300, 45, -30, 30},
    {"40.04,174.40,65.23,-71.62,-61.03,142.04", 560, 720, 1400, 30, 15, -60},
    {"78.96,-136.20,70.48,11.59,-104.05,-44.84", 280, 1200, 1120, -60, 0, -15},
    {"-161.98,131.60,99.47,147.37,87.36,104.31", -920, -430, 822, 75, -15, 45},
};

TEST(CliFk, KukaTableIIRow1AsJson) {
  const CliRun r = run_cli({"fk", "--robot", "kuka", "--joints", "123.12,-163.63,68.77,159.31,120.49,74.31", "--json"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
  const json j = parse_json(r);
  EXPECT_EQ(j.at("robot"), "kuka");
  EXPECT_EQ(j.at("units").at("length"), "mm");
  EXPECT_EQ(j.at("units").at("angle"), "deg");
  const Eigen::Vector3d p = vec3(j.at("position"));
  EXPECT_LE((p - Eigen::Vector3d(-560, 730, 1300)).norm(), 1.0) << "position " << p.transpose() << "\n" << r;
  // the matrix: 4 rows, translation column equals the position (mm), last row 0 0 0 1
  const json& m = j.at("matrix");
  ASSERT_EQ(m.size(), 4u);
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(m.at(i).size(), 4u);
    for (int k = 0; k < 4; ++k) M(i, k) = m.at(i).at(k).get<double>();
  }
  EXPECT_MATRIX_NEAR(Eigen::Vector3d(M.block<3, 1>(0, 3)), p, 1e-9);
  EXPECT_MATRIX_NEAR(M.row(3), Eigen::RowVector4d(0, 0, 0, 1), 0.0);
  // zyx is the rotation block, in degrees
  const Eigen::Vector3d zyx = vec3(j.at("zyx")) * kDeg;
  const Eigen::Matrix3d R = M.topLeftCorner(3, 3);
  EXPECT_MATRIX_NEAR(rotation_from_zyx(zyx[0], zyx[1], zyx[2]), R, 1e-9);
  // and it is the library's FK
  const RobotModel kuka = load_catalog_robot("kuka");
  Eigen::VectorXd q(6);
  q << 123.12, -163.63, 68.77, 159.31, 120.49, 74.31;
  const Eigen::Isometry3d T = tool_pose(kuka, kuka.joints_from_declared(q));
  EXPECT_MATRIX_NEAR(p, T.translation() * 1000.0, 1e-9);
}

TEST(CliFk, ReproducesEveryKukaTableIIPose) {
  for (const KukaRow& row : kKukaTableII) {
    const CliRun r = run_cli({"fk", "--robot", "kuka", "--joints=" + std::string(row.joints), "--json"});
    ASSERT_EQ(r.code, 0) << r;
    const json j = parse_json(r);
    const Eigen::Vector3d p = vec3(j.at("position"));
    EXPECT_LE((p - Eigen::Vector3d(row.x, row.y, row.z)).norm(), 1.0) << "position " << p.transpose() << "\n" << r;
    const Eigen::Vector3d zyx = vec3(j.at("zyx")) * kDeg;
    const double deg = rotation_distance(rotation_from_zyx(zyx[0], zyx[1], zyx[2]),
                                         rotation_from_zyx(row.a * kDeg, row.b * kDeg, row.c * kDeg)) / kDeg;
    // row 1 is 1.15 deg off in the paper itself (it prints 0.54 deg)
    EXPECT_LE(deg, 1.2) << "zyx " << (zyx / kDeg).transpose() << "\n" << r;
  }
}

TEST(CliFk, PlainTextOutput) {
  const CliRun r = run_cli({"fk", "--robot", "puma560", "--joints=-85.4,-97.5,-23.19,122.12,92.59,3.47"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("robot      puma560"), std::string::npos) << r;
  EXPECT_NE(r.out.find("quaternion "), std::string::npos) << r;
  EXPECT_NE(r.out.find("position   163.8898, 415.4621, 165.2179  (mm)"), std::string::npos) << r;
  EXPECT_NE(r.out.find("zyx"), std::string::npos) << r;
}

struct BadFk {
  const char* name;
  std::vector<std::string> args;
  std::string says;
};

void PrintTo(const BadFk& b, std::ostream* os) { *os << b.name; }

class CliFkError : public ::testing::TestWithParam<BadFk> {};

TEST_P(CliFkError, ExitsWithCode2AndAOneLineMessage) {
  const CliRun r = run_cli(GetParam().args);
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(r.out, "") << r;
  EXPECT_TRUE(one_line(r.err)) << r;
  EXPECT_NE(r.err.find(GetParam().says), std::string::npos) << "expected \"" << GetParam().says << "\"\n" << r;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliFkError,
    ::testing::Values(
        BadFk{"TooFewJoints", {"fk", "--robot", "kuka", "--joints", "1,2,3"}, "--joints: expected 6 values"},
        BadFk{"TooManyJoints", {"fk", "--robot", "kuka", "--joints", "1,2,3,4,5,6,7"}, "--joints: expected 6 values"},
        BadFk{"NotANumber", {"fk", "--robot", "kuka", "--joints", "1,2,3,4,5,x"}, "found 'x'"},
        BadFk{"NotFinite", {"fk", "--robot", "kuka", "--joints", "1,2,3,4,5,nan"}, "found 'nan'"},
        BadFk{"TrailingComma", {"fk", "--robot", "kuka", "--joints", "1,2,3,4,5,6,"}, "trailing comma"},
        BadFk{"OutsideLimits", {"fk", "--robot", "kuka", "--joints", "1,2,3,4,500,6"}, "--joints: expected q5 within [-125, 125] deg, found 500"},
        BadFk{"PrismaticOutsideLimits", {"fk", "--robot", "scara", "--joints", "0,0,150,0"}, "--joints: expected q3 within [-550, 100] mm, found 150"},
        BadFk{"PrismaticOutsideLimitsIgnoringRevolute", {"fk", "--robot", "scara", "--joints", "0,0,150,0", "--ignore-limits"},
              "--joints: expected q3 within [-550, 100] mm, found 150"},
        BadFk{"UnknownRobot", {"fk", "--robot", "puma600", "--joints", "1"}, "or a path to a robot file, found 'puma600'"},
        BadFk{"BadRobotFile",
              {"fk", "--robot", EVOIK_SOURCE_DIR "/tests/data/bad_min_max.yaml", "--joints", "0,0,0"},
              EVOIK_SOURCE_DIR "/tests/data/bad_min_max.yaml:8: expected joint 3 min < max"},
        BadFk{"MissingRobotFile", {"fk", "--robot", "/nonexistent/robot.yaml", "--joints", "0"}, "/nonexistent/robot.yaml: expected a readable robot file"},
        BadFk{"MissingJointsFlag", {"fk", "--robot", "kuka"}, "--joints"},
        BadFk{"UnknownSubcommand", {"frobnicate"}, "evoik: "}),
    [](const ::testing::TestParamInfo<BadFk>& info) { return std::string(info.param.name); });

// A joint past its bound is shown with as many digits as tell it from the
// bound: at 6 significant digits a joint without limits said "expected q1
// within 5.72958e+07 deg of 0 ..., found 5.72958e+07".
TEST(CliFk, AJointPastItsBoundIsShownApartFromIt) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--robot", "kuka", "--ignore-limits", "--joints", "57295780,0,0,0,0,0"},
       "--joints: expected q1 within 57295779.5 deg of 0 (a joint without limits), found 57295780"},
      {{"--robot", "kuka", "--ignore-limits", "--joints", "0,-57295779.6,0,0,0,0"},
       "--joints: expected q2 within 57295779.5 deg of 0 (a joint without limits), found -57295779.6"},
      {{"--robot", "kuka", "--ignore-limits", "--joints", "1e17,0,0,0,0,0"},
       "--joints: expected q1 within 5.72958e+07 deg of 0 (a joint without limits), found 1e+17"},
      {{"--robot", "panda", "--ignore-limits", "--joints", "1000000.5,0,0,-1,0,1,0"},
       "--joints: expected q1 within 1000000 rad of 0 (a joint without limits), found 1000000.5"},
      {{"--robot", "kuka", "--joints", "0,0,0,0,125.0000001,0"}, "--joints: expected q5 within [-125, 125] deg, found 125.0000001"},
      {{"--robot", "kuka", "--joints", "0,0,0,0,-125.00001,0"}, "--joints: expected q5 within [-125, 125] deg, found -125.00001"},
      {{"--robot", "kuka", "--joints", "0,0,0,0,500,0"}, "--joints: expected q5 within [-125, 125] deg, found 500\n"},
  };
  for (const auto& [flags, says] : cases) {
    std::vector<std::string> args{"fk"};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << "expected \"" << says << "\"\n" << r;
  }
}

// Within kLimitSlack (1e-9 rad) of a limit counts as within it, as the solver
// takes a start (2e-8 deg is 3.5e-10 rad; the command line refused it).
TEST(CliFk, AJointWithinTheSlackOfALimitIsTaken) {
  const CliRun fk = run_cli({"fk", "--robot", "kuka", "--joints", "0,0,0,0,125.00000002,0"});
  EXPECT_EQ(fk.code, 0) << fk;
  const CliRun solve = run_cli({"solve", "--robot", "kuka", "--target", "500,100,800,0,90,0", "--start", "0,0,0,0,-125.00000002,0"});
  EXPECT_LE(solve.code, 1) << solve;
  EXPECT_EQ(solve.err.find("expected q5"), std::string::npos) << solve;
}

// --ignore-limits covers revolute joints wherever joints are given: fk's
// --joints, solve's --start (and batch's, test_batch_cli.cpp).
TEST(CliFk, IgnoreLimitsAcceptsRevoluteJointsOutsideThem) {
  const CliRun r = run_cli({"fk", "--robot", "kuka", "--joints", "1,2,3,4,400,6", "--ignore-limits", "--json"});
  ASSERT_EQ(r.code, 0) << r;
  const CliRun wrapped = run_cli({"fk", "--robot", "kuka", "--joints", "1,2,3,4,40,6", "--json"});
  ASSERT_EQ(wrapped.code, 0) << wrapped;
  // 400 deg is 40 deg a turn on: the same pose
  const json a = json::parse(r.out), b = json::parse(wrapped.out);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a["position"][i].get<double>(), b["position"][i].get<double>(), 1e-9) << r << wrapped;
  const CliRun s = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--start", "170,0,0,0,0,0",
                            "--ignore-limits", "--threads", "1"});
  EXPECT_EQ(s.code, 0) << s;
  const CliRun checked = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--start", "170,0,0,0,0,0"});
  EXPECT_EQ(checked.code, 2) << checked;
  EXPECT_NE(checked.err.find("--start: expected q1 within [-160, 160] deg, found 170"), std::string::npos) << checked;
}

TEST(CliFk, WorksFromAnotherWorkingDirectory) {
  // the catalog is embedded: no files needed from /tmp
  const CliRun catalog = run_cli({"fk", "--robot", "kuka", "--joints", "0,0,0,0,0,0", "--json"}, "/tmp");
  ASSERT_EQ(catalog.code, 0) << catalog;
  EXPECT_EQ(parse_json(catalog).at("robot"), "kuka");
  // an absolute path works from anywhere
  const CliRun file = run_cli({"fk", "--robot", kSourceDir + "/tests/data/good_rrp.yaml", "--joints", "10,20,30", "--json"}, "/tmp");
  ASSERT_EQ(file.code, 0) << file;
  const json j = parse_json(file);
  EXPECT_EQ(j.at("robot"), "good-rrp");
  const RobotModel m = load_robot(kSourceDir + "/tests/data/good_rrp.yaml");
  const Eigen::Vector3d expected = tool_pose(m, m.joints_from_declared(Eigen::Vector3d(10, 20, 30))).translation() * 1000.0;
  EXPECT_MATRIX_NEAR(vec3(j.at("position")), expected, 1e-9);
  // a relative path is relative to the working directory
  const CliRun rel = run_cli({"fk", "--robot", "data/good_rrp.yaml", "--joints", "10,20,30"}, kSourceDir + "/tests");
  EXPECT_EQ(rel.code, 0) << rel;
  const CliRun wrong_dir = run_cli({"fk", "--robot", "data/good_rrp.yaml", "--joints", "10,20,30"}, "/tmp");
  EXPECT_EQ(wrong_dir.code, 2) << wrong_dir;
  EXPECT_NE(wrong_dir.err.find("data/good_rrp.yaml: expected a readable robot file, found no such file"), std::string::npos) << wrong_dir;
}

// A file of joints, one pose per row: rows of the robot's units, a blank line
// and CRLF line ends; the output is a file of targets that batch solves.
TEST(CliFk, JointsFileGivesAPoseForEveryRowThatBatchTakesAsTargets) {
  const RobotModel r = load_robot("ur5");  // m, deg
  const test::TempDir dir("fk-file");
  std::mt19937_64 rng(12);
  std::vector<Eigen::VectorXd> qs;
  {
    std::ofstream in(dir / "q.csv", std::ios::binary);
    in << "q1,q2,q3,q4,q5,q6\r\n";
    for (int i = 0; i < 40; ++i) {
      qs.push_back(test::random_joints(r, rng));
      const Eigen::VectorXd d = r.joints_to_declared(qs.back());
      in << std::setprecision(17) << d[0] << "," << d[1] << "," << d[2] << "," << d[3] << "," << d[4] << "," << d[5] << (i % 2 ? "\n" : "\r\n");
      if (i == 10) in << "\n";
    }
  }
  const std::string in = (dir / "q.csv").string(), out = (dir / "p.csv").string(), quat = (dir / "pq.csv").string();
  const CliRun zyx = run_cli({"fk", "--robot", "ur5", "--joints-file", in, "--out", out});
  ASSERT_EQ(zyx.code, 0) << zyx;
  const CliRun xyzw = run_cli({"fk", "--robot", "ur5", "--joints-file", in, "--out", quat, "--rotation", "quat-xyzw"});
  ASSERT_EQ(xyzw.code, 0) << xyzw;
  std::ifstream a(out), b(quat);
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  EXPECT_EQ(la, "x,y,z,a,b,c");
  EXPECT_EQ(lb, "x,y,z,qx,qy,qz,qw");
  for (std::size_t i = 0; i < qs.size(); ++i) {
    ASSERT_TRUE(std::getline(a, la) && std::getline(b, lb)) << "row " << i;
    std::vector<double> va, vb;
    for (const auto& [line, v] : {std::pair<const std::string&, std::vector<double>&>{la, va}, {lb, vb}}) {
      std::stringstream ss(line);
      std::string f;
      while (std::getline(ss, f, ',')) v.push_back(std::stod(f));
    }
    ASSERT_EQ(va.size(), 6u);
    ASSERT_EQ(vb.size(), 7u);
    const Eigen::Isometry3d T = tool_pose(r, qs[i]);
    const Eigen::Isometry3d Ta = pose_from_xyz_zyx(Eigen::Vector3d(va[0], va[1], va[2]), Eigen::Vector3d(va[3], va[4], va[5]) * kDeg);
    EXPECT_POSE_NEAR(Ta, T, 1e-9, 1e-9) << "row " << i << ": " << la;
    EXPECT_GE(vb[6], 0.0) << lb;
    Eigen::Isometry3d Tb = Eigen::Isometry3d::Identity();
    Tb.linear() = Eigen::Quaterniond(vb[6], vb[3], vb[4], vb[5]).normalized().toRotationMatrix();
    Tb.translation() << vb[0], vb[1], vb[2];
    EXPECT_POSE_NEAR(Tb, T, 1e-9, 1e-9) << "row " << i << ": " << lb;
  }
  EXPECT_FALSE(std::getline(a, la)) << "one pose per row";
  for (const auto& [file, rotation] : {std::pair{out, "zyx"}, {quat, "quat-xyzw"}}) {
    const CliRun batch = run_cli({"batch", "--robot", "ur5", "--targets", file, "--out", "-", "--rotation", rotation, "--threads", "2"});
    EXPECT_EQ(batch.code, 0) << batch;
    EXPECT_EQ(std::count(batch.out.begin(), batch.out.end(), '\n'), 41) << batch;
  }
}

TEST(CliFk, JointsFileErrorsAreBadInputWithNoOutputLeft) {
  const test::TempDir dir("fk-file-bad");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  };
  const std::string out = (dir / "p.csv").string();
  const std::string header = "q1,q2,q3,q4,q5,q6\n";
  const struct {
    std::string text, message;
  } cases[] = {
      {header + "0,0,0,0,0,0\n1,2,x,4,5,6\n", ":3: expected a number in column 3 (q3), found 'x'"},
      {header + "0,0,0,0,0,0\n1,2,3\n", ":3: expected 6 values (q1..q6), found 3"},
      {"x,y,z,a,b,c\n0,0,0,0,0,0\n", ":1: expected a header line of joints (q1..q6), found the pose columns of --rotation zyx"},
      {header + "0,0,0,0,0,500\n", ":2: expected q6 within [-266, 266] deg, found 500"},
      {header + "0,0,0,0,nan,0\n", ":2: expected a finite number in column 5 (q5), found 'nan'"},
      {header + "0,0,0,0,1e-400,0\n", ":2: expected a number in column 5 (q5), found '1e-400', which underflows a double to 0 (write 0 for zero)"},
      {header + "0,0,0,0,1e400,0\n", ":2: expected a number in column 5 (q5), found '1e400', which is past a double's range (about 1.8e308 in magnitude)"},
      {"1,2,3,4,5,6\n", ":1: expected a header line of 6 columns (q1..q6), found a row of numbers"},
      {"", ": expected a header line, found an empty file"},
  };
  for (const auto& c : cases) {
    const std::string in = write("q.csv", c.text);
    const CliRun r = run_cli({"fk", "--robot", "puma560", "--joints-file", in, "--out", out});
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(in + c.message), std::string::npos) << r;
    EXPECT_FALSE(fs::exists(out)) << "no partial output: " << r;
  }
  // revolute limits dropped where asked, as with --joints
  const std::string beyond = write("q.csv", header + "0,0,0,0,0,500\n");
  const CliRun ignored = run_cli({"fk", "--robot", "puma560", "--joints-file", beyond, "--out", out, "--ignore-limits"});
  EXPECT_EQ(ignored.code, 0) << ignored;
  const std::string quill = write("s.csv", "q1,q2,q3,q4\n0,0,200,0\n");  // the Scara's quill: 200 mm past its stroke
  const CliRun prismatic = run_cli({"fk", "--robot", "scara", "--joints-file", quill, "--out", out, "--ignore-limits"});
  EXPECT_EQ(prismatic.code, 2) << prismatic;
  EXPECT_NE(prismatic.err.find("(--ignore-limits drops revolute joints' limits only)"), std::string::npos) << prismatic;
  // the flags
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"fk", "--robot", "puma560"},
        {"fk", "--robot", "puma560", "--joints-file", beyond},
        {"fk", "--robot", "puma560", "--joints", "0,0,0,0,0,0", "--joints-file", beyond, "--out", out},
        {"fk", "--robot", "puma560", "--joints-file", beyond, "--out", out, "--json"},
        {"fk", "--robot", "puma560", "--joints", "0,0,0,0,0,0", "--out", out},
        {"fk", "--robot", "puma560", "--joints", "0,0,0,0,0,0", "--rotation", "quat-xyzw"},
        {"fk", "--robot", "puma560", "--joints", ""}}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_TRUE(one_line(r.err)) << r;
  }
}

// ---------------------------------------------------------------------------
// solve

// The JSON says the m that ran: the method's default, or --population.
TEST(CliSolve, JsonSaysThePopulationThatRan) {
  for (const auto& [flags, m] : std::vector<std::pair<std::vector<std::string>, int>>{
           {{}, 16}, {{"--method", "paper"}, 24}, {{"--population", "12"}, 12}, {{"--method", "paper", "--population", "8"}, 8}}) {
    std::vector<std::string> args{"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--json", "--max-generations", "50"};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliRun r = run_cli(args);
    ASSERT_LE(r.code, 1) << r;
    EXPECT_EQ(parse_json(r).at("population"), m) << r;
  }
}

TEST(CliSolve, KukaTargetConvergesWithAllJsonFields) {
  const CliRun r = run_cli({"solve", "--robot", "kuka", "--target", "-560,730,1300,45,-30,30", "--json", "--threads", "2"});
  ASSERT_EQ(r.code, 0) << r;
  const json j = parse_json(r);
  for (const char* field : {"robot", "backend", "precision", "method", "population", "parents", "orientation", "converged",
                            "generations", "joints", "position_error_mm", "orientation_error_deg", "time_ms"})
    EXPECT_TRUE(j.contains(field)) << "missing field " << field << "\n" << r;
  EXPECT_EQ(j.at("robot"), "kuka");
  EXPECT_EQ(j.at("backend"), "threads");
  EXPECT_EQ(j.at("precision"), "double");
  EXPECT_EQ(j.at("method"), "evoik");
  EXPECT_EQ(j.at("population"), 16);  // the method's default m, resolved
  EXPECT_EQ(j.at("parents"), 4);
  EXPECT_EQ(j.at("orientation"), "full");
  EXPECT_EQ(j.at("converged"), true);
  EXPECT_TRUE(j.at("generations").is_number_integer());
  EXPECT_GE(j.at("generations").get<int>(), 1);
  EXPECT_LE(j.at("position_error_mm").get<double>(), 1.0);
  EXPECT_LE(j.at("orientation_error_deg").get<double>(), 0.5);
  EXPECT_GE(j.at("time_ms").get<double>(), 0.0);
  // the errors as the float they are, as CSV writes them: at most 9 significant digits (JSON wrote the float
  // widened: 0.027757791802287102)
  for (const char* field : {"position_error_mm", "orientation_error_deg"}) {
    std::string text = j.at(field).dump();
    const std::size_t e = text.find_first_of("eE");
    text = text.substr(0, e);
    const std::size_t digits = static_cast<std::size_t>(std::count_if(text.begin(), text.end(), ::isdigit));
    const std::size_t lead = text.find_first_not_of("0.-");
    EXPECT_LE(digits - (lead == std::string::npos ? digits : std::count_if(text.begin(), text.begin() + static_cast<long>(lead), ::isdigit)), 9u)
        << field << " " << j.at(field).dump();
  }
  // a converged answer's printed errors are within its tolerances, a tolerance of many digits too: 7 digits
  // rounded 0.0010984255932 up to 0.001098426 against 0.001098425758 (a review's target)
  const std::string tol = "0.001098425758";
  const CliRun fine = run_cli({"solve", "--robot", "puma560", "--target", "255,107,274,-82,-15,14", "--tol-pos", tol, "--json", "--threads", "1"});
  ASSERT_EQ(fine.code, 0) << fine;
  const json f = parse_json(fine);
  EXPECT_LE(f.at("position_error_mm").get<double>(), std::stod(tol)) << f.dump();
  const test::TempDir dir("tol-digits");
  const std::string in = (dir / "targets.csv").string(), out = (dir / "out.csv").string();
  {
    std::ofstream t(in);
    t << "x,y,z,a,b,c\n255,107,274,-82,-15,14\n";
  }
  const CliRun batch = run_cli({"batch", "--robot", "puma560", "--targets", in, "--out", out, "--tol-pos", tol, "--threads", "1"});
  ASSERT_EQ(batch.code, 0) << batch;
  std::ifstream o(out);
  std::string header, row;
  std::getline(o, header);
  std::getline(o, row);
  const std::string pos = row.substr(0, row.rfind(',')).substr(row.substr(0, row.rfind(',')).rfind(',') + 1);
  EXPECT_LE(std::stod(pos), std::stod(tol)) << row;
  // an error measured in double (a start that meets the target: 0 generations), rounded to a float, read above
  // its tolerance too (0.0010001299 against 0.00100012985; a review's target): rounded toward zero
  const std::string tol2 = "0.00100012985";
  const CliRun start = run_cli({"solve", "--robot", "puma560", "--target", "411.5010001297942,149.09,489.32000000000005",
                                "--orientation", "none", "--start", "0,0,0,0,0,0", "--tol-pos", tol2, "--json"});
  ASSERT_EQ(start.code, 0) << start;
  const json s = parse_json(start);
  EXPECT_EQ(s.at("generations"), 0) << s.dump();
  EXPECT_LE(s.at("position_error_mm").get<double>(), std::stod(tol2)) << s.dump();
  EXPECT_GT(s.at("position_error_mm").get<double>(), 0.00100012) << s.dump();
  ASSERT_EQ(j.at("joints").size(), 6u);
  // The printed joints (deg) really reach the target, by the reference FK.
  const RobotModel kuka = load_catalog_robot("kuka");
  Eigen::VectorXd q(6);
  for (int i = 0; i < 6; ++i) q[i] = j.at("joints").at(static_cast<size_t>(i)).get<double>();
  const Eigen::VectorXd q_si = kuka.joints_from_declared(q);
  EXPECT_TRUE(kuka.within_limits(q_si, 1e-9)) << q.transpose();
  const Eigen::Isometry3d T = tool_pose(kuka, q_si);
  const Eigen::Isometry3d target = pose_from_xyz_zyx(Eigen::Vector3d(-0.560, 0.730, 1.300), Eigen::Vector3d(45, -30, 30) * kDeg);
  EXPECT_POSE_NEAR(T, target, 1.0e-3 * 1.01, 0.5 * kDeg * 1.01);
}

TEST(CliSolve, UnreachableTargetExitsWith1AndFiniteErrors) {
  const CliRun r = run_cli({"solve", "--robot", "kuka", "--target", "100000,730,1300,45,-30,30", "--json", "--threads", "2"});
  EXPECT_EQ(r.code, 1) << r;
  const json j = parse_json(r);
  EXPECT_EQ(j.at("converged"), false) << r;
  const double pos = j.at("position_error_mm").get<double>(), ori = j.at("orientation_error_deg").get<double>();
  EXPECT_TRUE(std::isfinite(pos) && std::isfinite(ori)) << r;
  // the arm reaches about 3.4 m at most
  EXPECT_GT(pos, 90000.0) << r;
  EXPECT_GE(ori, 0.0);
  EXPECT_LE(ori, 180.0);
  for (const auto& q : j.at("joints")) EXPECT_TRUE(std::isfinite(q.get<double>())) << r;
}

// --time-limit-ms: a target not reached in time is a result (exit 1,
// status time-limit, the best pose); batch and reach, which solve chunks of
// targets at once, refuse it.
TEST(CliSolve, TimeLimitEndsTheSolveWithItsBestPose) {
  // inside the reach bound, an orientation the wrist cannot take there: it never converges
  const std::vector<std::string> never = {"solve", "--robot", "puma560", "--target", "0,0,0,0,0,0", "--json", "--threads", "1"};
  std::vector<std::string> args = never;
  args.insert(args.end(), {"--time-limit-ms", "0.000001"});
  CliRun r = run_cli(args);
  EXPECT_EQ(r.code, 1) << r;
  json j = parse_json(r);
  EXPECT_EQ(j.at("status"), "time-limit") << r;
  EXPECT_EQ(j.at("generations"), 1) << r;
  for (const auto& q : j.at("joints")) EXPECT_TRUE(std::isfinite(q.get<double>())) << r;
  args = never;
  args.insert(args.end(), {"--time-limit-ms", "30", "--max-generations", "100000000"});
  r = run_cli(args);
  EXPECT_EQ(r.code, 1) << r;
  j = parse_json(r);
  EXPECT_EQ(j.at("status"), "time-limit") << r;
  EXPECT_GT(j.at("generations").get<int>(), 1) << r;
  EXPECT_LT(j.at("time_ms").get<double>(), 3000.0) << r << "30 ms, not 30 s";
  // a limit that does not run out changes nothing
  const std::vector<std::string> kuka = {"solve", "--robot", "kuka", "--target=-560,730,1300,45,-30,30", "--json", "--threads", "1"};
  const CliRun plain = run_cli(kuka);
  for (const char* ample : {"600000", "1e308"}) {  // (1e308 ms once overflowed the clock: a deadline already past)
    args = kuka;
    args.insert(args.end(), {"--time-limit-ms", ample});
    r = run_cli(args);
    EXPECT_EQ(r.code, 0) << r;
    EXPECT_EQ(parse_json(r).at("joints"), parse_json(plain).at("joints")) << r << plain;
    EXPECT_EQ(parse_json(r).at("status"), "converged") << r;
  }
  for (const std::vector<std::string>& other :
       {std::vector<std::string>{"batch", "--robot", "puma560", "--targets", "in.csv", "--out", "out.csv", "--time-limit-ms", "5"},
        std::vector<std::string>{"reach", "--robot", "puma560", "--voxel", "100", "--out", "map.csv", "--time-limit-ms", "5"}}) {
    r = run_cli(other);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find("--time-limit-ms: does not apply to " + other[0] + " (the limit is per solve"), std::string::npos) << r;
  }
}

// --stall N: a target that makes no progress for N generations is a result
// too (exit 1, status stalled, the best pose), long before --max-generations;
// one that converges is answered as without it.
TEST(CliSolve, StallGivesUpOnATargetThatMakesNoProgress) {
  const std::vector<std::string> never = {"solve", "--robot", "puma560", "--target", "0,0,0,0,0,0", "--json", "--threads", "1"};
  std::vector<std::string> args = never;
  args.insert(args.end(), {"--stall", "20"});
  CliRun r = run_cli(args);
  EXPECT_EQ(r.code, 1) << r;
  json j = parse_json(r);
  EXPECT_EQ(j.at("status"), "stalled") << r;
  EXPECT_EQ(j.at("converged"), false) << r;
  EXPECT_GE(j.at("generations").get<int>(), 21) << r;
  EXPECT_LT(j.at("generations").get<int>(), 1000) << r;
  for (const auto& q : j.at("joints")) EXPECT_TRUE(std::isfinite(q.get<double>())) << r;
  // the text says why it stopped
  r = run_cli({"solve", "--robot", "puma560", "--target", "0,0,0,0,0,0", "--threads", "1", "--stall", "20"});
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_NE(r.out.find("status       stalled after " + std::to_string(j.at("generations").get<int>()) +
                       " generations (the best fitness fell by less than 0.1 % in the last 20)\n"),
            std::string::npos) << r;
  r = run_cli(never);
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(parse_json(r).at("status"), "generation-cap") << r;
  EXPECT_EQ(parse_json(r).at("generations"), 1000) << r;
  const std::vector<std::string> kuka = {"solve", "--robot", "kuka", "--target=-560,730,1300,45,-30,30", "--json", "--threads", "1"};
  const CliRun plain = run_cli(kuka);
  args = kuka;
  args.insert(args.end(), {"--stall", "3"});
  r = run_cli(args);
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(parse_json(r).at("joints"), parse_json(plain).at("joints")) << r << plain;
  EXPECT_EQ(parse_json(r).at("generations"), parse_json(plain).at("generations")) << r << plain;
  for (const auto& [bad, says] : std::vector<std::pair<std::string, std::string>>{
           {"-1", "--stall: expected an integer from 0 to 2147483647, found '-1'"},
           {"1.5", "--stall: expected a decimal integer, found '1.5'"},
           {"", "--stall: expected a decimal integer, found ''"}}) {
    args = kuka;
    args.insert(args.end(), {"--stall", bad});
    r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << "expected \"" << says << "\"\n" << r;
  }
}

// --rotation quat-xyzw / quat-wxyz: fk's quaternion (checked against its
// matrix with the quaternion's rotation formula) solved back to the pose; the
// same quaternion in either order, or negated, gives the same answer.
TEST(CliSolve, QuaternionTargets) {
  const RobotModel puma = load_catalog_robot("puma560");
  const Eigen::VectorXd q_deg = (Eigen::VectorXd(6) << 10, -40, 30, 70, -50, 160).finished();
  const CliRun f = run_cli({"fk", "--robot", "puma560", "--joints", "10,-40,30,70,-50,160", "--json"});
  ASSERT_EQ(f.code, 0) << f;
  const json j = parse_json(f);
  const double x = j["quaternion_xyzw"][0], y = j["quaternion_xyzw"][1], z = j["quaternion_xyzw"][2], w = j["quaternion_xyzw"][3];
  EXPECT_GE(w, 0.0);
  Eigen::Matrix3d R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),   //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  const Eigen::Isometry3d T = tool_pose(puma, q_deg * kDeg);
  EXPECT_TRUE(test::matrix_near(R, T.linear(), 1e-12));
  std::ostringstream p, xyzw, wxyz, negated;
  p << std::setprecision(17) << j["position"][0].get<double>() << "," << j["position"][1].get<double>() << "," << j["position"][2].get<double>();
  xyzw << std::setprecision(17) << p.str() << "," << x << "," << y << "," << z << "," << w;
  wxyz << std::setprecision(17) << p.str() << "," << w << "," << x << "," << y << "," << z;
  negated << std::setprecision(17) << p.str() << "," << -x << "," << -y << "," << -z << "," << -w;
  const CliRun a = run_cli({"solve", "--robot", "puma560", "--target", xyzw.str(), "--rotation", "quat-xyzw", "--json", "--threads", "1"});
  const CliRun b = run_cli({"solve", "--robot", "puma560", "--target", wxyz.str(), "--rotation", "quat-wxyz", "--json", "--threads", "1"});
  const CliRun c = run_cli({"solve", "--robot", "puma560", "--target", negated.str(), "--rotation", "quat-xyzw", "--json", "--threads", "1"});
  ASSERT_EQ(a.code, 0) << a;
  EXPECT_EQ(parse_json(a)["joints"], parse_json(b)["joints"]) << a << b;
  EXPECT_EQ(parse_json(a)["joints"], parse_json(c)["joints"]) << a << c;
  Eigen::VectorXd answer(6);
  for (int i = 0; i < 6; ++i) answer[i] = parse_json(a)["joints"][static_cast<size_t>(i)].get<double>() * kDeg;
  EXPECT_POSE_NEAR(tool_pose(puma, answer), T, 1e-3 * 1.001, 0.5 * kDeg * 1.001);
  // a quaternion a little off unit length (printed digits) is normalised; farther off is bad input
  std::ostringstream near_unit;
  near_unit << std::setprecision(17) << p.str() << "," << x * 1.0004 << "," << y * 1.0004 << "," << z * 1.0004 << "," << w * 1.0004;
  EXPECT_EQ(run_cli({"solve", "--robot", "puma560", "--target", near_unit.str(), "--rotation", "quat-xyzw"}).code, 0);
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"--target", "100,200,300,0.5,0.5,0.5,0.6", "--rotation", "quat-xyzw"},
       "--target: expected a unit quaternion (qx,qy,qz,qw, norm 1 within 0.001), found norm 1.05357"},
      // the norm as it is, not overflowed or underflowed (inf and 0 once)
      {{"--target", "100,200,300,1e200,1e200,0,0", "--rotation", "quat-xyzw"},
       "--target: expected a unit quaternion (qx,qy,qz,qw, norm 1 within 0.001), found norm 1.41421e+200"},
      {{"--target", "100,200,300,1e-200,0,0,0", "--rotation", "quat-xyzw"},
       "--target: expected a unit quaternion (qx,qy,qz,qw, norm 1 within 0.001), found norm 1e-200"},
      {{"--target", "100,200,300,0,0,0", "--rotation", "quat-wxyz"},
       "--target: expected 7 values (x,y,z (mm),qw,qx,qy,qz (unit quaternion)), found 6"},
      {{"--target", "100,200,300,0,0,0,1"}, "--target: expected 6 values (x,y,z (mm),a,b,c (deg, ZYX)), found 7"},
      {{"--target", "100,200,300,0,0,0,1", "--rotation", "xyzw"}, "--rotation: expected zyx, quat-xyzw or quat-wxyz, found 'xyzw'"},
  };
  for (const auto& [flags, says] : bad) {
    std::vector<std::string> args{"solve", "--robot", "puma560"};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << "expected \"" << says << "\"\n" << r;
  }
  // position only: x,y,z alone is enough with a quaternion format too
  for (const char* rotation : {"quat-wxyz", "quat-xyzw"}) {
    const CliRun pos = run_cli({"solve", "--robot", "puma560", "--target", p.str(), "--rotation", rotation, "--orientation", "none"});
    EXPECT_EQ(pos.code, 0) << pos;
  }
}

TEST(CliSolve, BadTargetsExitWith2AndOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1,2,3,4,5", "--target: expected 6 values"},
      {"abc", "--target: expected x,y,z (mm),a,b,c (deg, ZYX), found 'abc'"},
      {"1,2,3,4,5,inf", "found 'inf'"},
      {"-560,730,1300,45,-30,0x10", "found '0x10'"},  // read as 16 before
      {"1e39,0,0,0,0,0", "--target: expected a position within 1e+06 m of the base, found 1e+36 m"},
      // as many digits as tell it from the bound (it said "found 1e+06 m", as the bound reads)
      {"1e9,100000,0,0,0,0", "--target: expected a position within 1e+06 m of the base, found 1000000.01 m"},
      {"", "--target: expected 6 values"},
  };
  for (const auto& [target, says] : cases) {
    const CliRun r = run_cli({"solve", "--robot", "kuka", "--target", target});
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << "expected \"" << says << "\"\n" << r;
  }
}

// Solver flags out of range are bad input, found before any work starts
// (--threads 100000 once started 100,000 threads).
TEST(CliSolve, BadSolverFlagsExitWith2AndOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--threads", "100000"}, "--threads: expected an integer from 0 (all cores) to 1024, found '100000'"},
      {{"--threads", "-1"}, "--threads: expected an integer from 0 (all cores) to 1024, found '-1'"},
      {{"--threads", "99999999999"}, "--threads: expected an integer from 0 (all cores) to 1024, found '99999999999'"},
      {{"--seed", "-1"}, "--seed: expected an integer from 0 to 18446744073709551615, found '-1'"},
      {{"--seed", "18446744073709551616"}, "--seed: expected an integer from 0 to 18446744073709551615, found '18446744073709551616'"},
      {{"--seed", "0x10"}, "--seed: expected an integer"},
      {{"--noise", "2"}, "--noise: applies to --method paper"},
      {{"--alpha-floor", "1"}, "--alpha-floor: applies to --method paper (the evoik method has no step attenuation)"},
      {{"--method", "paper", "--alpha-decay", "0"}, "--alpha-decay: expected a value in (0, 1], found 0"},
      {{"--device", "0"}, "--device: applies to the OpenCL backend, and the threads backend was chosen (add --backend opencl)"},
      {{"--device", "", "--backend", "opencl"}, "--device: expected a device index or a name substring (evoik devices lists them), found ''"},
      {{"--device", " ", "--backend", "auto"}, "--device: expected a device index or a name substring (evoik devices lists them), found ' '"},
      {{"--orientation", "y-axis"}, "--orientation: expected full, z-axis or none, found 'y-axis'"},
      {{"--orientation", "none", "--tol-ori", "1"}, "--tol-ori: does not apply with --orientation none (position only)"},
      {{"--orientation", "none", "--weight-ori", "1"}, "--weight-ori: does not apply with --orientation none (position only)"},
      {{"--orientation", "none", "--weight-pos", "0"}, "--weight-pos: expected a value > 0 with orientation none (position only), found 0"},
      // numbers in decimal only (CLI11 alone reads 0x10 as 16, 010 as 8, 0x1p-1 as 0.5)
      {{"--population", "0x10"}, "--population: expected a decimal integer, found '0x10'"},
      {{"--max-generations", "0b11"}, "--max-generations: expected a decimal integer, found '0b11'"},
      {{"--parents", "2.5"}, "--parents: expected a decimal integer, found '2.5'"},
      // each integer flag's own range in its first message (not int's -2147483648 to 2147483647), flags named with their dashes
      {{"--solutions", "99999999999"}, "--solutions: expected an integer from 1 to 64, found '99999999999'"},
      {{"--solutions", "0"}, "--solutions: expected an integer from 1 to 64, found '0'"},
      {{"--solutions", "2", "--solution-generations", "99999999999"},
       "--solution-generations: expected an integer from 1 to 2147483647, found '99999999999'"},
      {{"--solutions", "2", "--solution-generations", "0"}, "--solution-generations: expected an integer from 1 to 2147483647, found '0'"},
      {{"--population", "0"}, "--population: expected an integer from 1 to 4096, found '0'"},
      {{"--population", "4097"}, "--population: expected an integer from 1 to 4096, found '4097'"},
      {{"--parents", "-3"}, "--parents: expected an integer from 1 to 4096 (and at most --population), found '-3'"},
      {{"--parents", "30"}, "--parents: expected 1 to population (16, the method's default), found 30"},
      {{"--parents", "30", "--method", "paper"}, "--parents: expected 1 to population (24, the method's default), found 30"},
      {{"--parents", "20", "--population", "12"}, "--parents: expected 1 to population (12), found 20"},
      {{"--population", "3"}, "--parents: expected 1 to population (3), found 4, its default (give --parents too)"},
      {{"--population", "3", "--parents", "4"}, "--parents: expected 1 to population (3), found 4"},
      {{"--max-generations", "0"}, "--max-generations: expected an integer from 1 to 2147483647, found '0'"},
      {{"--max-generations", "-99999999999"}, "--max-generations: expected an integer from 1 to 2147483647, found '-99999999999'"},
      {{"--tol-pos", "0"}, "--tol-pos: expected a finite value > 0 (mm), found 0"},
      {{"--tol-ori", "-1"}, "--tol-ori: expected a finite value > 0 (deg), found -1"},
      {{"--weight-pos", "0", "--weight-ori", "0"}, "--weight-pos and --weight-ori: expected values from 0 to 1e6, not both 0, found weight-pos 0 and weight-ori 0"},
      {{"--solutions", "2", "--solution-separation", "0"}, "--solution-separation: expected a finite value > 0 (deg or mm), found 0"},
      {{"--method", "paper", "--noise", "-1"}, "--noise: expected a finite value >= 0, found -1"},
      {{"--tol-pos", "0x1p-1"}, "--tol-pos: expected a decimal number, found '0x1p-1'"},
      {{"--weight-ori", "nan"}, "--weight-ori: expected a decimal number, found 'nan'"},
      {{"--solution-separation", ""}, "--solution-separation: expected a decimal number, found ''"},
      {{"--time-limit-ms", "-1"}, "--time-limit-ms: expected 0 (no limit) or at least 0.000001 milliseconds (1 ns), found -1"},
      {{"--time-limit-ms", "1e-322"}, "--time-limit-ms: expected 0 (no limit) or at least 0.000001 milliseconds (1 ns), found 1e-322"},
      {{"--time-limit-ms", "inf"}, "--time-limit-ms: expected a decimal number, found 'inf'"},
      {{"--time-limit-ms", "1e309"}, "--time-limit-ms: expected a number a double holds, found '1e309', which is past a double's range (about 1.8e308 in magnitude)"},
      {{"--tol-pos", "-1e400"}, "--tol-pos: expected a number a double holds, found '-1e400', which is past a double's range (about 1.8e308 in magnitude)"},
      // a literal that is not 0 read as 0: "found 0" named what was not written
      {{"--tol-pos", "1e-400"}, "--tol-pos: expected a number a double holds, found '1e-400', which underflows a double to 0 (write 0 for zero)"},
      {{"--start", "0,0,0,0,-1e-999,0"},
       "--start: expected joint values q1,...,q6 in deg (revolute), found '-1e-999', which underflows a double to 0 (write 0 for zero) in '0,0,0,0,-1e-999,0'"},
      {{"--start", "0,0,1e999,0,0,0"},
       "--start: expected joint values q1,...,q6 in deg (revolute), found '1e999', which is past a double's range (about 1.8e308 in magnitude)"},
      // CLI11's own count messages in evoik's words ("At Most 1 required but received 2", "1 required FLOAT missing")
      {{"--seed", "1", "--seed", "2"}, "--seed: expected once, found 2 times"},
      {{"--backend", "gpu"}, "--backend: expected threads, opencl or auto, found 'gpu'"},
      {{"--tol-pos"}, "--tol-pos: expected a number after it, found none"},
      {{"--threads"}, "--threads: expected an integer after it, found none"},
      {{"--device"}, "--device: expected a value after it, found none"},
      {{"--orientation"}, "--orientation: expected full, z-axis or none after it, found none"},
      // the several-solutions flags without --solutions (taken and ignored before)
      {{"--solution-generations", "5"}, "--solution-generations: applies to --solutions 2 or more"},
      {{"--solution-separation", "5"}, "--solution-separation: applies to --solutions 2 or more"},
      // lists too (strtod alone read 0x10 as 16)
      {{"--start", "0x0,0,0,0,0,0"}, "--start: expected joint values q1,...,q6 in deg (revolute), found '0x0' in '0x0,0,0,0,0,0'"},
      {{"--start", "0,0,0,0,0,0X1P-1"}, "--start: expected joint values q1,...,q6 in deg (revolute), found '0X1P-1'"},
  };
  for (const auto& [flags, says] : cases) {
    std::vector<std::string> args{"solve", "--robot", "kuka", "--target", "-560,730,1300,45,-30,30"};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << "expected \"" << says << "\"\n" << r;
  }
}

// Threads the system will not start (here: 64 MiB stacks in 1 GB of address
// space) are bad input naming the count, not a hang (the pool once waited
// forever on workers it had not stopped).
TEST(CliSolve, ThreadsTheSystemRefusesAreAnError) {
  if (test::kSanitizerRuntime) GTEST_SKIP() << "a sanitizer's runtime does not start under ulimit -v";
  const test::Process p = test::run_evoik({"solve", "--robot", "puma560", "--target=-280,360,700,30,15,-60", "--threads", "1024"}, {},
                                          "ulimit -s 65536; ulimit -v 1000000; timeout 60 ");
  EXPECT_EQ(p.code, 2) << p;
  EXPECT_NE(p.err.find("1024 worker threads: the system started only"), std::string::npos) << p;
}

// --orientation z-axis: a five-joint arm (tests/data/puma5.yaml) reaches a
// pose of its own turned by 70 deg about the tool's z axis by that axis
// (reference FK), not as a whole pose; none: the Kuka's position alone, given
// as x,y,z.
TEST(CliSolve, OrientationZAxisAndPositionOnly) {
  const std::string puma5_file = kSourceDir + "/tests/data/puma5.yaml";
  const RobotModel puma5 = load_robot(puma5_file);
  Eigen::Isometry3d turned = tool_pose(puma5, puma5.joints_from_declared((Eigen::VectorXd(5) << 20, -100, 80, 30, 40).finished()));
  turned.linear() = turned.linear() * Eigen::AngleAxisd(70 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p_mm = turned.translation() * 1000.0, zyx = zyx_from_rotation(turned.linear()) / kDeg;
  std::ostringstream t;
  t << std::setprecision(17) << p_mm[0] << "," << p_mm[1] << "," << p_mm[2] << "," << zyx[0] << "," << zyx[1] << "," << zyx[2];
  const auto joints_of = [](const RobotModel& r, const json& j) {
    Eigen::VectorXd q(r.dof());
    for (int i = 0; i < r.dof(); ++i) q[i] = j.at("joints").at(static_cast<size_t>(i)).get<double>();
    return r.joints_from_declared(q);
  };
  const CliRun z = run_cli({"solve", "--robot", puma5_file, "--target", t.str(), "--orientation", "z-axis", "--json"});
  ASSERT_EQ(z.code, 0) << z;
  const json jz = parse_json(z);
  EXPECT_EQ(jz.at("orientation"), "z-axis");
  const Eigen::Isometry3d Tz = tool_pose(puma5, joints_of(puma5, jz));
  EXPECT_LE((Tz.translation() - turned.translation()).norm(), 1.01e-3);
  EXPECT_LE(test::reference_orientation_error_deg(Tz, turned, Orientation::ZAxis), 0.5 * 1.01) << z;
  EXPECT_NEAR(jz.at("orientation_error_deg").get<double>(), test::reference_orientation_error_deg(Tz, turned, Orientation::ZAxis), 1e-3);
  EXPECT_GT(test::reference_orientation_error_deg(Tz, turned, Orientation::Full), 10.0) << "the turn about z is free";
  const CliRun full = run_cli({"solve", "--robot", puma5_file, "--target", t.str(), "--max-generations", "100"});
  EXPECT_EQ(full.code, 1) << "five joints do not reach the whole pose\n" << full;
  const CliRun text = run_cli({"solve", "--robot", puma5_file, "--target", t.str(), "--orientation", "z-axis"});
  EXPECT_NE(text.out.find(" deg (z axis)"), std::string::npos) << text;

  const RobotModel kuka = load_catalog_robot("kuka");
  const Eigen::Isometry3d target = pose_from_xyz_zyx(Eigen::Vector3d(-0.560, 0.730, 1.300), Eigen::Vector3d(45, -30, 30) * kDeg);
  const CliRun p = run_cli({"solve", "--robot", "kuka", "--target", "-560,730,1300", "--orientation", "none", "--json"});
  ASSERT_EQ(p.code, 0) << p;
  const json jp = parse_json(p);
  EXPECT_EQ(jp.at("orientation"), "none");
  EXPECT_EQ(jp.at("orientation_error_deg").get<double>(), 0.0);
  EXPECT_LE((tool_pose(kuka, joints_of(kuka, jp)).translation() - target.translation()).norm(), 1.01e-3);
  const CliRun two = run_cli({"solve", "--robot", "kuka", "--target", "-560,730", "--orientation", "none"});
  EXPECT_EQ(two.code, 2) << two;
  EXPECT_TRUE(one_line(two.err)) << two;
  EXPECT_NE(two.err.find("--target: expected 3 values (x,y,z in mm) or 6"), std::string::npos) << two;
  const CliRun three = run_cli({"solve", "--robot", "kuka", "--target", "-560,730,1300"});
  EXPECT_EQ(three.code, 2) << "x,y,z only with --orientation none\n" << three;
}

// --solutions K lists up to K distinct solutions (JSON "solutions"), each
// reaching the target by the reference FK; the first is the answer.
TEST(CliSolve, SeveralSolutionsAreListed) {
  const CliRun r = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--solutions", "8", "--json"});
  ASSERT_EQ(r.code, 0) << r;
  const json j = json::parse(r.out);
  const json& all = j.at("solutions");
  ASSERT_GE(all.size(), 4u) << r.out;
  ASSERT_LE(all.size(), 8u) << r.out;
  EXPECT_EQ(all[0].at("joints"), j.at("joints"));
  const RobotModel puma = load_catalog_robot("puma560");
  const Eigen::Isometry3d target = pose_from_xyz_zyx(Eigen::Vector3d(-0.280, 0.360, 0.700), Eigen::Vector3d(30, 15, -60) * M_PI / 180);
  for (const json& x : all) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = x.at("joints")[i].get<double>() * M_PI / 180;
    const Eigen::Isometry3d T = tool_pose(puma, q);
    EXPECT_LE((T.translation() - target.translation()).norm() * 1000, 1.0 + 1e-3) << x;
    EXPECT_LE(x.at("position_error_mm").get<double>(), 1.0) << x;
    EXPECT_GE(x.at("generation").get<int>(), 1) << x;
  }
  const CliRun text = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--solutions", "3"});
  ASSERT_EQ(text.code, 0) << text;
  EXPECT_NE(text.out.find("solutions    3 distinct (of 3 asked)"), std::string::npos) << text;
  const CliRun nearest = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--nearest"});
  EXPECT_EQ(nearest.code, 2) << nearest;
  EXPECT_NE(nearest.err.find("--nearest: applies to --solutions 2 or more"), std::string::npos) << nearest;
  // --order: the solutions by Yoshikawa's measure, recomputed here as sqrt(det(J J^T))
  const CliRun manip = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--solutions", "6", "--order",
                                "manipulability", "--json", "--threads", "1"});
  ASSERT_EQ(manip.code, 0) << manip;
  double previous = std::numeric_limits<double>::infinity();
  const json listed = parse_json(manip);  // (a loop over parse_json(...).at(...) once ran over a destroyed temporary: no check)
  ASSERT_EQ(listed.at("solutions").size(), 6u) << manip;
  int checked = 0;
  for (const json& x : listed.at("solutions")) {
    ++checked;
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = x.at("joints")[i].get<double>() * M_PI / 180;
    const Eigen::MatrixXd J = geometric_jacobian(puma, q);
    const double m = std::sqrt(std::max(0.0, (J * J.transpose()).determinant()));
    EXPECT_LE(m, previous * (1 + 2e-3)) << manip << "(measures within about 0.1 % of each other count as equal)";
    previous = m;
  }
  EXPECT_EQ(checked, 6);
  EXPECT_EQ(parse_json(manip).at("solutions")[0].at("joints"), parse_json(manip).at("joints"));
  const CliRun same = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--solutions", "3", "--nearest",
                               "--order", "nearest"});
  EXPECT_EQ(same.code, 0) << same;
  for (const auto& [flags, says] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--order", "isotropy"}, "--order: applies to --solutions 2 or more"},
           {{"--solutions", "3", "--nearest", "--order", "isotropy"}, "--nearest: is --order nearest, and --order isotropy was given"},
           {{"--solutions", "3", "--order", "best"}, "--order: expected found, nearest, manipulability or isotropy, found 'best'"}}) {
    std::vector<std::string> args{"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60"};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << "expected \"" << says << "\"\n" << r;
  }
  for (const char* bad : {"0", "65"}) {
    const CliRun b = run_cli({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--solutions", bad});
    EXPECT_EQ(b.code, 2) << b;
    EXPECT_NE(b.err.find(std::string("evoik: --solutions: expected an integer from 1 to 64, found '") + bad + "'"), std::string::npos) << b;
  }
}

// Target angles (ZYX, the robot's angle unit) beyond 1e6 rad are bad input at
// every entry point, as joint values are: a yaw of 1e17 deg was taken and read
// as -84.4 deg (1e17 mod 360 is -80), the answer "converged" 4.4 deg off.
TEST(CliSolve, TargetAnglesBeyondAMillionRadiansAreBadInput) {
  const std::string far = "expected ZYX angle a within 5.72958e+07 deg (1e6 rad) of 0 (beyond, a turn's fraction is lost to rounding), found 1e+17";
  for (const auto& [target, says] : std::vector<std::pair<std::string, std::string>>{
           {"400,100,300,1e17,0,0", "--target: " + far},
           {"400,100,300,0,57295780,0", "--target: expected ZYX angle b within 57295779.5 deg (1e6 rad) of 0"},
           {"400,100,300,0,0,-1e300", "--target: expected ZYX angle c within 5.72958e+07 deg (1e6 rad) of 0"}}) {
    const CliRun r = run_cli({"solve", "--robot", "puma560", "--target", target, "--threads", "1"});
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_TRUE(one_line(r.err)) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << "expected \"" << says << "\"\n" << r;
  }
  // in rad; --orientation none too (the angles are read, as a quaternion's norm is checked)
  const CliRun rad = run_cli({"solve", "--robot", "panda", "--target", "0.4,0.1,0.5,0,0,-1000000.5", "--orientation", "none"});
  EXPECT_EQ(rad.code, 2) << rad;
  EXPECT_NE(rad.err.find("--target: expected ZYX angle c within 1000000 rad of 0 (beyond, a turn's fraction is lost to rounding), found -1000000.5"),
            std::string::npos) << rad;
  // up to the bound, a target as any other (57295779 deg is 1e6 rad less a hair, 279 deg a turn's fraction)
  EXPECT_EQ(run_cli({"solve", "--robot", "puma560", "--target", "400,100,300,57295779,0,0", "--threads", "1"}).code, 0);

  const test::TempDir dir("angles");
  const std::string in = (dir / "in.csv").string();
  std::ofstream(in) << "x,y,z,a,b,c\n400,100,300,1e17,0,0\n400,100,300,10,0,0\n";
  // batch: the row is invalid, reported, and the run goes on
  const CliRun batch = run_cli({"batch", "--robot", "puma560", "--targets", in, "--out", "-", "--threads", "1"});
  EXPECT_NE(batch.out.find("\n0,invalid,"), std::string::npos) << batch;
  EXPECT_NE(batch.out.find("\n1,true,"), std::string::npos) << batch;
  EXPECT_NE(batch.err.find(in + ":2: " + far), std::string::npos) << batch;
  // path: bad input, no output
  const CliRun path = run_cli({"path", "--robot", "puma560", "--targets", in, "--out", "-", "--threads", "1"});
  EXPECT_EQ(path.code, 2) << path;
  EXPECT_EQ(path.out, "") << path;
  EXPECT_EQ(path.err, "evoik: " + in + ":2: " + far + "\n") << path;
  // serve: the request's error, and the server goes on
  const std::string requests = (dir / "req.jsonl").string();
  std::ofstream(requests) << "{\"id\":1,\"target\":{\"position\":[400,100,300],\"zyx\":[1e17,0,0]}}\n"
                             "{\"id\":2,\"target\":{\"position\":[400,100,300],\"zyx\":[10,0,0]}}\n";
  const CliRun serve = test::run_evoik({"serve", "--robot", "puma560", "--threads", "1"}, {}, "", requests);
  EXPECT_EQ(serve.code, 0) << serve;
  EXPECT_NE(serve.out.find("{\"error\":\"stdin:1: target: " + far + "\",\"id\":1}"), std::string::npos) << serve;
  EXPECT_NE(serve.out.find("\"id\":2,"), std::string::npos) << serve;
}

TEST(CliSolve, ARobotOfFewerThanSixJointsNotReachingAFullPoseIsToldWhatElseToAsk) {
  // the Scara keeps its tool vertical: a tilted target runs to the cap, and the note names --orientation (a
  // 2-joint arm's user saw 1000 generations and a generation-cap, and no hint; a review)
  const CliRun tilted = run_cli({"solve", "--robot", "scara", "--target", "460,350,85,40,30,180", "--max-generations", "30", "--threads", "1"});
  EXPECT_EQ(tilted.code, 1) << tilted;
  EXPECT_EQ(tilted.err, "evoik: note: scara has 4 joints: a full pose has 6 coordinates, and only poses its joints give are reached "
                        "(--orientation z-axis asks for 5, none for the position's 3)\n") << tilted;
  const CliRun position = run_cli({"solve", "--robot", "scara", "--target", "460,350,85,40,30,180", "--orientation", "none", "--threads", "1"});
  EXPECT_EQ(position.code, 0) << position;
  EXPECT_EQ(position.err, "") << position;
  const CliRun far = run_cli({"solve", "--robot", "scara", "--target", "3000,200,-300,0,30,0", "--threads", "1"});
  EXPECT_EQ(far.code, 1) << far;
  EXPECT_EQ(far.err, "") << "beyond the reach no orientation helps: " << far;
  const CliRun puma = run_cli({"solve", "--robot", "puma560", "--target", "300,200,-300,0,30,0", "--max-generations", "5", "--threads", "1"});
  EXPECT_EQ(puma.err, "") << "six joints: " << puma;
}

// A target angle past a turn on a robot in rad is noted on stderr (degrees
// typed for radians, likely: 180 was solved as 180 rad without a word; a
// review), and solved as given; within a turn, or in deg, nothing is said.
TEST(CliSolve, AnAnglePastATurnOnARadianRobotIsNoted) {
  const CliRun past = run_cli({"solve", "--robot", "panda", "--target", "0.4,0.1,0.5,0,180,0", "--threads", "1"});
  EXPECT_EQ(past.code, 0) << "solved as given\n" << past;
  EXPECT_EQ(past.err, "evoik: note: --target's b = 180 rad is past a turn (panda's angles are in rad; 180 deg is 3.14159 rad)\n") << past;
  const CliRun rad = run_cli({"solve", "--robot", "panda", "--target", "0.4,0.1,0.5,0,3.14159,0", "--threads", "1"});
  EXPECT_EQ(rad.err, "") << rad;
  const CliRun deg = run_cli({"solve", "--robot", "puma560", "--target", "400,150,480,0,180,0", "--threads", "1"});
  EXPECT_EQ(deg.err, "") << deg;
}

TEST(CliSolve, LargestSeedIsTaken) {
  const CliRun r = run_cli({"solve", "--robot", "kuka", "--target", "-560,730,1300,45,-30,30", "--seed", "18446744073709551615"});
  EXPECT_EQ(r.code, 0) << r;
  // what a user may reasonably type: a '+', blanks
  const CliRun plus = run_cli({"solve", "--robot", "kuka", "--target", "-560,730,1300,45,-30,30", "--seed", " +7 ", "--json"});
  const CliRun seven = run_cli({"solve", "--robot", "kuka", "--target", "-560,730,1300,45,-30,30", "--seed", "7", "--json"});
  ASSERT_EQ(plus.code, 0) << plus;
  EXPECT_EQ(json::parse(plus.out).at("joints"), json::parse(seven.out).at("joints"));
}

// --precision on the threads backend: double by default (its reference
// arithmetic), float when asked (packs of 8 floats): the answer line and the
// JSON name it, and the float answer converges.
TEST(CliSolve, PrecisionFloatRunsTheThreadsBackendInFloat) {
  const std::vector<std::string> solve{"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116"};
  const CliRun plain = run_cli(solve);
  ASSERT_EQ(plain.code, 0) << plain;
  EXPECT_NE(plain.out.find("(backend threads ("), std::string::npos) << plain;
  EXPECT_NE(plain.out.find(", double, "), std::string::npos) << plain;
  std::vector<std::string> f = solve;
  f.insert(f.end(), {"--precision", "float"});
  const CliRun single = run_cli(f);
  ASSERT_EQ(single.code, 0) << single;
  EXPECT_NE(single.out.find(", float, "), std::string::npos) << single;
  f.push_back("--json");
  const json j = json::parse(run_cli(f).out);
  EXPECT_EQ(j.at("precision"), "float") << j.dump();
  EXPECT_EQ(j.at("status"), "converged") << j.dump();
}

TEST(Cli, VersionAndHelpExitWith0) {
  const CliRun v = run_cli({"--version"});
  EXPECT_EQ(v.code, 0) << v;
  EXPECT_NE(v.out.find("evoik"), std::string::npos) << v;
  const CliRun h = run_cli({"fk", "--help"});
  EXPECT_EQ(h.code, 0) << h;
  EXPECT_NE(h.out.find("--joints"), std::string::npos) << h;
}

}  // namespace
}  // namespace evoik
