// Robot description files (host/src/robot_file.cpp) and the catalog.
//
// Every validation error of the file format is a one-line InputError
// "ORIGIN:LINE: what was expected, what was found". Each case below names the
// line it must point at; the base file starts with two comment lines so that
// "line of the enclosing mapping" is not simply line 1.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <clocale>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <algorithm>
#include <locale>
#include <functional>
#include <cmath>
#include <filesystem>
#include <random>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/robot_model.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

const std::string kSourceDir = EVOIK_SOURCE_DIR;
const std::string kDataDir = kSourceDir + "/tests/data";

// Line numbers of the base file, used by the cases below.
const char* kBase =
    "# a 3-joint test robot\n"                                                              // 1
    "\n"                                                                                     // 2
    "name: test\n"                                                                           // 3
    "convention: standard\n"                                                                 // 4
    "units: {length: mm, angle: deg}\n"                                                      // 5
    "joints:\n"                                                                              // 6
    "  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, min: -160, max: 160}\n"          // 7
    "  - {type: revolute, a: 431.8, alpha: 0, d: 149.09, theta: 0, min: -225, max: 45}\n"    // 8
    "  - {type: prismatic, a: 0, alpha: 0, d: 10, theta: 0, min: 0, max: 300}\n"             // 9
    "home: [0, 0, 10]\n"                                                                     // 10
    "tool: {xyz: [0, 0, 10], zyx: [0, 0, 0]}\n";                                             // 11

const char* kJointsBlock =
    "joints:\n"
    "  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, min: -160, max: 160}\n"
    "  - {type: revolute, a: 431.8, alpha: 0, d: 149.09, theta: 0, min: -225, max: 45}\n"
    "  - {type: prismatic, a: 0, alpha: 0, d: 10, theta: 0, min: 0, max: 300}\n";

/// The base file with `from` (which must occur exactly once) replaced by `to`.
std::string edit(const std::string& from, const std::string& to, std::string text = kBase) {
  const size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
    throw std::logic_error("test bug: '" + from + "' must occur exactly once");
  return text.replace(at, from.size(), to);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The message of the InputError that parse() throws, or a failure.
template <typename F>
::testing::AssertionResult input_error(F&& parse, const std::string& prefix, const std::vector<std::string>& parts,
                                       std::string* message = nullptr) {
  std::string what;
  try {
    parse();
    return ::testing::AssertionFailure() << "no exception; expected \"" << prefix << "...\"";
  } catch (const InputError& e) {
    what = e.what();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "not an InputError: " << e.what();
  }
  if (message) *message = what;
  if (what.rfind(prefix, 0) != 0)
    return ::testing::AssertionFailure() << "message \"" << what << "\" does not start with \"" << prefix << "\"";
  for (const std::string& p : parts)
    if (what.find(p) == std::string::npos)
      return ::testing::AssertionFailure() << "message \"" << what << "\" does not contain \"" << p << "\"";
  if (what.find('\n') != std::string::npos) return ::testing::AssertionFailure() << "message is not one line: \"" << what << "\"";
  return ::testing::AssertionSuccess() << what;
}

TEST(RobotFile, TheBaseFileIsValid) {
  const RobotModel r = parse_robot_yaml(kBase, "base.yaml");
  EXPECT_EQ(r.name(), "test");
  EXPECT_EQ(r.dof(), 3);
  EXPECT_EQ(r.joint_types_string(), "RRP");
  EXPECT_NEAR(r.joint(1).a, 0.4318, 1e-15);
  EXPECT_NEAR(r.joint(0).alpha, -M_PI / 2, 1e-15);
  EXPECT_NEAR(r.joint(1).d, 0.14909, 1e-15);
  EXPECT_TRUE(r.joint(0).limited);
  EXPECT_NEAR(r.joint(1).min, -225 * kDeg, 1e-15);
  EXPECT_NEAR(r.joint(2).max, 0.3, 1e-15) << "prismatic limits are lengths";
  EXPECT_NEAR(r.home()[2], 0.01, 1e-15) << "prismatic home is a length";
  EXPECT_NEAR(r.T_flange_tool().translation().z(), 0.01, 1e-15);
}

// ---------------------------------------------------------------------------
// One case per validation error: the file, the line, and what the message says.

struct BadFile {
  std::string name;  // gtest name
  std::string text;
  int line;
  std::vector<std::string> says;  // substrings of the message after "ORIGIN:LINE: "
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.name; }

std::string many_joints(int n) {
  std::string s = "name: many\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n";
  for (int i = 0; i < n; ++i) s += "  - {type: revolute, a: 10, alpha: 0, d: 0, theta: 0}\n";
  return s;
}

std::vector<BadFile> bad_files() {
  const std::string J2 = "  - {type: revolute, a: 431.8, alpha: 0, d: 149.09, theta: 0, min: -225, max: 45}";
  return {
      // missing required fields: "expected field ..., found none" on the line of the mapping that lacks them
      {"MissingName", edit("name: test\n", ""), 3, {"expected field 'name' in the robot (name, convention, units, joints are required), found none"}},
      {"MissingConvention", edit("convention: standard\n", ""), 3, {"expected field 'convention' in the robot (name, convention, units, joints are required), found none"}},
      {"MissingUnits", edit("units: {length: mm, angle: deg}\n", ""), 3, {"expected field 'units' in the robot (name, convention, units, joints are required), found none"}},
      {"MissingJoints", edit(kJointsBlock, ""), 3, {"expected field 'joints' in the robot (name, convention, units, joints are required), found none"}},
      {"MissingUnitsLength", edit("{length: mm, angle: deg}", "{angle: deg}"), 5, {"expected field 'length' in units (length, angle are required), found none"}},
      {"MissingUnitsAngle", edit("{length: mm, angle: deg}", "{length: mm}"), 5, {"expected field 'angle' in units (length, angle are required), found none"}},
      {"MissingJointType", edit("{type: revolute, a: 431.8", "{a: 431.8"), 8, {"expected field 'type' in joint 2 (type, a, alpha, d, theta are required), found none"}},
      {"MissingJointA", edit("a: 431.8, ", ""), 8, {"expected field 'a' in joint 2 (type, a, alpha, d, theta are required), found none"}},
      {"MissingJointAlpha", edit("alpha: 0, d: 149.09", "d: 149.09"), 8, {"expected field 'alpha' in joint 2 (type, a, alpha, d, theta are required), found none"}},
      {"MissingJointD", edit("d: 149.09, ", ""), 8, {"expected field 'd' in joint 2 (type, a, alpha, d, theta are required), found none"}},
      {"MissingJointTheta", edit("d: 10, theta: 0, ", "d: 10, "), 9, {"expected field 'theta' in joint 3 (type, a, alpha, d, theta are required), found none"}},
      {"MissingFieldInBlockStyleJoint",
       edit("  - {type: prismatic, a: 0, alpha: 0, d: 10, theta: 0, min: 0, max: 300}\n",
            "  - type: prismatic\n    a: 0\n    alpha: 0\n    theta: 0\n"),
       9, {"expected field 'd' in joint 3 (type, a, alpha, d, theta are required), found none"}},
      // unknown keys: a typo must not silently default
      {"UnknownJointKeyTypo", edit("alpha: 0, d: 149.09", "alpah: 0, d: 149.09"), 8, {"expected a key in joint 2 (one of: a, alpha, d, max, min, theta, type), found 'alpah'"}},
      {"UnknownTopLevelKey", edit("home: [0, 0, 10]\n", "home: [0, 0, 10]\nmass: 12\n"), 11,
       {"expected a key in the robot (one of: base, convention, home, joints, name, tool, units), found 'mass'"}},
      {"UnknownUnitsKey", edit("{length: mm, angle: deg}", "{length: mm, angle: deg, time: s}"), 5,
       {"expected a key in units (one of: angle, length), found 'time'"}},
      {"UnknownToolKey", edit("zyx: [0, 0, 0]", "rpy: [0, 0, 0]"), 11, {"expected a key in tool (one of: xyz, zyx), found 'rpy'"}},
      {"UnknownBaseKey", edit("home: [0, 0, 10]\n", "home: [0, 0, 10]\nbase: {xyz: [0, 0, 1], rpy: [0, 0, 0]}\n"), 11,
       {"expected a key in base (one of: xyz, zyx), found 'rpy'"}},
      {"BaseNotAMap", edit("home: [0, 0, 10]\n", "home: [0, 0, 10]\nbase: [0, 0, 1]\n"), 11, {"base"}},
      {"BaseXyzTooLarge", edit("home: [0, 0, 10]\n", "home: [0, 0, 10]\nbase: {xyz: [2e9, 0, 0]}\n"), 11,
       {"expected |base xyz's x| <= 1e+06 m (1e+09 mm), found 2e+09"}},
      {"BaseZyxWrongLength", edit("home: [0, 0, 10]\n", "home: [0, 0, 10]\nbase: {zyx: [0, 90]}\n"), 11,
       {"expected 3 numbers for base zyx, found 2"}},
      {"DuplicateJointKey", edit("alpha: 0, d: 149.09", "alpha: 0, alpha: 90, d: 149.09"), 8, {"expected each key once in joint 2", "'alpha' again"}},
      {"DuplicateTopLevelKey", std::string(kBase) + "name: other\n", 12, {"expected each key once in the robot", "'name' again (first on line 3)"}},
      // a quote never closed: yaml-cpp read it to the end of the file ("expected field 'convention'")
      {"QuoteNotClosed", edit("name: test\n", "name: \"test\n"), 3,
       {"expected the closing quote (\") on the line where the quoted text starts, found none"}},
      {"SingleQuoteNotClosed", edit("name: test\n", "name: 'it''s\n"), 3, {"expected the closing quote (') on the line"}},
      {"QuoteClosedOnTheNextLine", edit("name: test\n", "name: \"te\\\"st\n  more\"\n"), 3, {"expected the closing quote"}},
      // after a UTF-8 byte order mark (whose 3 bytes yaml-cpp's marks do not count), an anchor or a tag
      {"QuoteNotClosedAfterAByteOrderMark", "\xEF\xBB\xBF" + edit("name: test\n", "name: \"test\n"), 3, {"expected the closing quote (\")"}},
      {"QuoteNotClosedAfterAnAnchor", edit("name: test\n", "name: &n \"test\n"), 3, {"expected the closing quote (\")"}},
      {"QuoteNotClosedAfterATag", edit("name: test\n", "name: !!str 'test\n"), 3, {"expected the closing quote (')"}},
      // numbers
      {"NonNumericNumber", edit("d: 149.09", "d: 149.09mm"), 8, {"expected a number for joint 2 d, found '149.09mm'"}},
      {"NonNumericWord", edit("a: 431.8", "a: long"), 8, {"expected a number for joint 2 a, found 'long'"}},
      {"NumberIsAList", edit("a: 431.8", "a: [1, 2]"), 8, {"expected a number for joint 2 a, found a list"}},
      {"NumberIsEmpty", edit("a: 431.8", "a: "), 8, {"expected a number for joint 2 a, found nothing"}},
      // text is not a number, nor is hexadecimal (strtod alone read 0x10 as 16, "100" as 100)
      {"NumberIsQuoted", edit("a: 431.8", "a: \"431.8\""), 8, {"expected a number for joint 2 a, found the quoted text '431.8'"}},
      {"NumberIsTaggedText", edit("a: 431.8", "a: !!str 431.8"), 8,
       {"expected a number for joint 2 a, found a scalar tagged !!str: '431.8'"}},
      // !!int says whole: 1.5 tagged so read as 1.5 before
      {"NumberTaggedIntIsNotWhole", edit("a: 431.8", "a: !!int 431.8"), 8,
       {"expected an integer for joint 2 a (it is tagged !!int), found '431.8'"}},
      // the quotes are the mistake whatever they hold (a quoted 1e400 was told it overflows, a quoted .nan not finite)
      {"QuotedOverflow", edit("a: 431.8", "a: \"1e400\""), 8, {"expected a number for joint 2 a, found the quoted text '1e400'"}},
      {"QuotedNan", edit("a: 431.8", "a: '.nan'"), 8, {"expected a number for joint 2 a, found the quoted text '.nan'"}},
      {"TaggedTextNan", edit("a: 431.8", "a: !!str .nan"), 8,
       {"expected a number for joint 2 a, found a scalar tagged !!str: '.nan'"}},
      // text: a number's tag on a word, or only blanks, was loaded as it was
      {"TextTaggedInt", edit("type: revolute, a: 431.8", "type: !!int revolute, a: 431.8"), 8,
       {"expected a joint type as text, found a scalar tagged !!int: 'revolute'"}},
      {"NameTaggedFloat", edit("name: test\n", "name: !!float abc\n"), 3, {"expected a robot name as text, found a scalar tagged !!float: 'abc'"}},
      {"BlankName", edit("name: test\n", "name: '  '\n"), 3, {"expected a robot name, found only blanks: '  '"}},
      {"NumberIsHexadecimal", edit("a: 431.8", "a: 0x1p3"), 8, {"expected a number for joint 2 a, found '0x1p3'"}},
      {"NonNumericHomeInBlockList", edit("home: [0, 0, 10]\n", "home:\n  - 0\n  - zero\n  - 10\n"), 12,
       {"expected a number for joint 2's home, found 'zero'"}},
      {"NonFiniteYamlInf", edit("a: 0, alpha: -90", "a: .inf, alpha: -90"), 7, {"expected a finite number for joint 1 a, found '.inf'"}},
      {"NonFiniteYamlMinusInf", edit("max: 300", "max: -.inf"), 9, {"expected a finite number for joint 3 max, found '-.inf'"}},
      {"NonFiniteYamlNan", edit("theta: 0, min: -225", "theta: .nan, min: -225"), 8, {"expected a finite number for joint 2 theta, found '.nan'"}},
      {"NonFiniteNan", edit("min: -160", "min: nan"), 7, {"expected a finite number for joint 1 min, found 'nan'"}},
      {"NonFiniteOverflow", edit("d: 149.09", "d: 1e999"), 8, {"expected a number within a double's range (about 1.8e308 in magnitude) for joint 2 d, found '1e999'"}},
      // a literal that underflows to 0 was read as 0 (a review): refused; the smallest subnormal is a number
      {"Underflow", edit("d: 149.09", "d: 1e-400"), 8, {"expected a number a double holds for joint 2 d, found '1e-400', which underflows to 0 (write 0 for zero)"}},
      {"UnderflowInAList", edit("xyz: [0, 0, 10]", "xyz: [0, 0.0, -2.5e-999]"), 11, {"for tool xyz's z, found '-2.5e-999', which underflows to 0"}},
      {"NonFiniteHome", edit("home: [0, 0, 10]", "home: [0, .inf, 10]"), 10, {"expected a finite number for joint 2's home, found '.inf'"}},
      // magnitudes: at most 1e6 m and 1e6 rad (in the declared unit), so no finite value overflows a float
      {"LengthTooLarge", edit("a: 431.8", "a: 1e308"), 8, {"expected |joint 2 a| <= 1e+06 m (1e+09 mm), found 1e+308"}},
      {"LengthTooLargeInMetres", edit("d: 149.09", "d: -1000000.5", edit("length: mm", "length: m")), 8,
       {"expected |joint 2 d| <= 1e+06 m, found -1000000.5"}},
      {"PrismaticLimitTooLarge", edit("min: 0, max: 300", "min: 0, max: 2e9"), 9, {"expected |joint 3 max| <= 1e+06 m (1e+09 mm), found 2e+09"}},
      {"RevoluteLimitTooLarge", edit("min: -160, max: 160", "min: -1e8, max: 160"), 7,
       {"expected |joint 1 min| <= 1e+06 rad (5.72958e+07 deg), found -1e+08"}},
      {"AlphaTooLarge", edit("alpha: -90", "alpha: -1e300"), 7, {"expected |joint 1 alpha| <= 1e+06 rad (5.72958e+07 deg), found -1e+300"}},
      {"PrismaticThetaTooLarge", edit("d: 10, theta: 0", "d: 10, theta: 6e7"), 9,
       {"expected |joint 3 theta| <= 1e+06 rad (5.72958e+07 deg), found 6e+07"}},
      {"AngleTooLargeInRadians", edit("theta: 0, min: -225", "theta: 1000001, min: -225", edit("angle: deg", "angle: rad")), 8,
       {"expected |joint 2 theta| <= 1e+06 rad, found 1000001"}},
      {"HomeTooLarge", edit("home: [0, 0, 10]", "home: [0, 0, 1e300]"), 10, {"expected |joint 3's home| <= 1e+06 m (1e+09 mm), found 1e+300"}},
      {"ToolXyzTooLarge", edit("xyz: [0, 0, 10]", "xyz: [0, -1e10, 10]"), 11, {"expected |tool xyz's y| <= 1e+06 m (1e+09 mm), found -1e+10"}},
      {"ToolZyxTooLarge", edit("zyx: [0, 0, 0]", "zyx: [0, 0, 1e20]"), 11, {"expected |tool zyx's angle about x| <= 1e+06 rad (5.72958e+07 deg), found 1e+20"}},
      // a hair past the bound: 57295779.513082325 deg, the double nearest 1e6 rad in degrees, is 1000000.0000000001 rad
      // (it was refused as past 1e6 rad by the model, on line 1, "found 1e+06"); the bound is shown to the digits that tell
      {"AlphaJustPastTheBound", edit("alpha: -90", "alpha: -57295779.513082325"), 7,
       {"expected |joint 1 alpha| <= 1e+06 rad (57295779.51308232 deg), found -57295779.513082325"}},
      {"RevoluteLimitJustPastTheBound", edit("min: -225, max: 45", "min: -57295779.513082325, max: 45"), 8,
       {"expected |joint 2 min| <= 1e+06 rad (57295779.51308232 deg), found -57295779.513082325"}},
      {"HomeJustPastTheBound", edit("home: [0, 0, 10]", "home: [57295779.513082325, 0, 10]"), 10,
       {"expected |joint 1's home| <= 1e+06 rad (57295779.51308232 deg), found 57295779.513082325"}},
      {"PrismaticThetaJustPastTheBound", edit("d: 10, theta: 0", "d: 10, theta: 57295779.51308233"), 9,
       {"expected |joint 3 theta| <= 1e+06 rad (57295779.51308232 deg), found 57295779.51308233"}},
      // limits and home
      {"MinAboveMax", edit("min: 0, max: 300", "min: 300, max: 0"), 9, {"expected joint 3 min < max, found min 300 >= max 0"}},
      {"MinEqualsMax", edit("min: -160, max: 160", "min: 5, max: 5"), 7, {"expected joint 1 min < max, found min 5 >= max 5"}},
      // to the digits that tell the two apart (at 6, "found min 90 >= max 90" and "[-90, 90], found 90")
      {"MinJustAboveMax", edit("min: -160, max: 160", "min: 90.0000001, max: 90"), 7, {"expected joint 1 min < max, found min 90.0000001 >= max 90"}},
      {"HomeJustPastALimit", edit("home: [0, 0, 10]", "home: [160.0000001, 0, 10]"), 10,
       {"expected joint 1's home within its limits [-160, 160], found 160.0000001"}},
      {"PrismaticHomeJustPastALimit", edit("home: [0, 0, 10]", "home: [0, 0, -0.000002]"), 10,
       {"expected joint 3's home within its limits [0, 300], found -2e-06"}},
      {"OnlyMin", edit("min: -160, max: 160", "min: -160"), 7, {"expected both 'min' and 'max' or neither in joint 1, found only 'min'"}},
      {"OnlyMax", edit(", min: -225, max: 45", ", max: 45"), 8, {"expected both 'min' and 'max' or neither in joint 2, found only 'max'"}},
      {"HomeOutsideRevoluteLimits", edit("home: [0, 0, 10]", "home: [170, 0, 10]"), 10,
       {"expected joint 1's home within its limits [-160, 160], found 170"}},
      {"HomeOutsidePrismaticLimitsBlockList", edit("home: [0, 0, 10]\n", "home:\n  - 0\n  - 0\n  - 301\n"), 13,
       {"expected joint 3's home within its limits [0, 300], found 301"}},
      {"DefaultHomeOutsideRevoluteLimits", edit("home: [0, 0, 10]\n", "", edit("min: -160, max: 160", "min: 10, max: 20")), 7,
       {"expected joint 1's limits [10, 20] (deg) to contain 0, the default home; give a home: within the limits"}},
      {"DefaultHomeOutsidePrismaticLimitsBlockStyle",
       edit("home: [0, 0, 10]\n", "",
            edit("  - {type: prismatic, a: 0, alpha: 0, d: 10, theta: 0, min: 0, max: 300}\n",
                 "  - type: prismatic\n    a: 0\n    alpha: 0\n    d: 10\n    theta: 0\n    min: -300\n    max: -5\n")),
       9, {"expected joint 3's limits [-300, -5] (mm) to contain 0, the default home; give a home: within the limits"}},
      {"HomeTooShort", edit("home: [0, 0, 10]", "home: [0, 0]"), 10, {"expected 3 numbers for home, found 2"}},
      {"HomeTooLong", edit("home: [0, 0, 10]", "home: [0, 0, 10, 0]"), 10, {"expected 3 numbers for home, found 4"}},
      {"HomeNotAList", edit("home: [0, 0, 10]", "home: 0"), 10, {"expected a list of 3 numbers for home, found '0'"}},
      {"ToolXyzWrongLength", edit("xyz: [0, 0, 10]", "xyz: [0, 10]"), 11, {"expected 3 numbers for tool xyz, found 2"}},
      // joint count
      {"ZeroJoints", "name: none\nconvention: standard\nunits: {length: mm, angle: deg}\njoints: []\n", 4,
       {"expected 1 to 32 joints, found 0"}},
      {"ThirtyThreeJoints", many_joints(33), 5, {"expected 1 to 32 joints, found 33"}},  // where the list starts
      // unknown names
      {"UnknownJointType", edit("{type: revolute, a: 431.8", "{type: rotary, a: 431.8"), 8,
       {"expected joint type 'revolute' or 'prismatic', found 'rotary'"}},
      {"UnknownConvention", edit("convention: standard", "convention: craig"), 4,
       {"expected convention 'standard' or 'modified', found 'craig'"}},
      {"UnknownLengthUnit", edit("length: mm", "length: inch"), 5, {"expected length unit 'mm' or 'm', found 'inch'"}},
      {"UnknownAngleUnit", edit("angle: deg", "angle: grad"), 5, {"expected angle unit 'deg' or 'rad', found 'grad'"}},
      // wrong shapes
      {"TopLevelIsAList", "# a list\n- name: test\n- convention: standard\n", 2,
       {"expected a robot description as a YAML mapping, found a list"}},
      {"TopLevelIsAScalar", "# just a name\npuma560\n", 2, {"expected a robot description as a YAML mapping, found 'puma560'"}},
      {"OnlyComments", "# nothing here\n# at all\n", 1, {"expected a robot description as a YAML mapping, found nothing"}},
      {"UnitsNotAMapping", edit("units: {length: mm, angle: deg}", "units: mm"), 5, {"expected units as a mapping, found 'mm'"}},
      {"UnitsEmptyValue", edit("units: {length: mm, angle: deg}", "units:"), 5, {"expected units as a mapping, found nothing"}},
      {"JointsNotAList", edit(kJointsBlock, "joints: {type: revolute}\n"), 6, {"expected 'joints' as a list, found a mapping"}},
      {"JointNotAMapping", edit("  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, min: -160, max: 160}", "  - revolute"), 7,
       {"expected joint 1 as a mapping, found 'revolute'"}},
      {"EmptyName", edit("name: test", "name: ''"), 3, {"expected a robot name, found ''"}},
      // one YAML document: a second one was silently ignored
      {"SecondDocument", std::string(kBase) + "---\nname: other\n", 12, {"expected one YAML document, found another"}},
      {"SecondDocumentEmpty", std::string(kBase) + "---\n", 12, {"expected one YAML document, found another"}},
      {"SecondDocumentAfterEndMarker", std::string(kBase) + "...\n---\n# other\nname: other\n", 13,
       {"expected one YAML document, found another"}},
      {"RobotInTheSecondDocument", "---\n---\n" + std::string(kBase), 2, {"expected one YAML document, found another"}},
      // the name goes into JSON: UTF-8 without control characters; what a message echoes is escaped, one line
      // (bytes that are not UTF-8 are the file's error now, before the name's: see NotUtf8...)
      {"NameNotUtf8", edit("name: test", "name: caf\xe9"), 3, {"found the byte 0xe9 at byte 10 of the line, which is not UTF-8"}},
      {"NameTruncatedUtf8", edit("name: test", "name: \xc3"), 3, {"found the byte 0xc3 at byte 7 of the line"}},
      {"NameOverlongUtf8", edit("name: test", "name: a\xc0\xaf" "b"), 3, {"found the byte 0xc0 at byte 8 of the line"}},
      {"NameSurrogateUtf8", edit("name: test", "name: \xed\xa0\x80"), 3, {"found the byte 0xed at byte 7 of the line"}},
      {"NameWithTab", edit("name: test", "name: \"a\\tb\""), 3, {"expected a UTF-8 name without control characters, found 'a\\x09b'"}},
      {"NameWithNewline", edit("name: test", "name: \"two\\nlines\""), 3, {"found 'two\\x0alines'"}},
      {"NameWithC1Control", edit("name: test", "name: \"a\\x85b\""), 3, {"found 'a\\xc2\\x85b'"}},
      {"NameWithDel", edit("name: test", "name: \"a\\x7fb\""), 3, {"found 'a\\x7fb'"}},
      // invisible format characters too: a right-to-left override shows the rest reversed, a line separator breaks it
      {"NameWithBidiOverride", edit("name: test", "name: \"a\xe2\x80\xae" "b\""), 3, {"found 'a\\xe2\\x80\\xaeb'"}},
      {"NameWithLineSeparator", edit("name: test", "name: \"a\xe2\x80\xa8" "b\""), 3, {"found 'a\\xe2\\x80\\xa8b'"}},
      {"NameWithZeroWidthSpace", edit("name: test", "name: \"a\xe2\x80\x8b" "b\""), 3, {"found 'a\\xe2\\x80\\x8bb'"}},
      {"NameWithByteOrderMark", edit("name: test", "name: \"a\xef\xbb\xbf" "b\""), 3, {"found 'a\\xef\\xbb\\xbfb'"}},
      {"EchoedKeyIsEscaped", edit("alpha: 0, d: 149.09", "\"al\\npha\\\\\": 0, d: 149.09"), 8, {"'al\\x0apha\\\\'"}},
      {"EchoedValueIsEscaped", edit("convention: standard", "convention: \"caf\\e\""), 4, {"found 'caf\\x1b'"}},
      {"EchoedValueIsCut", edit("convention: standard", "convention: " + std::string(1000, 'x')), 4,
       {"found '" + std::string(100, 'x') + "...'"}},
      // empty files
      {"EmptyFile", "", 1, {"expected a robot description, found an empty file"}},
      {"WhitespaceOnlyFile", "  \n\t\n   \n", 1, {"expected a robot description, found an empty file"}},
      // YAML syntax errors: the line where the parser noticed
      {"SyntaxErrorMapValue", edit("convention: standard", "convention: standard: extra"), 4, {"expected valid YAML, found a syntax error"}},
      {"SyntaxErrorFlowEnd", edit("home: [0, 0, 10]", "home: [0, 0, 10]]"), 10, {"expected valid YAML, found a syntax error"}},
      {"SyntaxErrorTab", edit("convention: standard", "\tconvention: standard"), 4, {"expected valid YAML, found a syntax error", "tab"}},
      // a key past yaml-cpp's 1024 characters was told "illegal map value" alone; one of 1024 is read (and refused by name)
      {"KeyTooLongForYaml", edit("convention: standard", "convention: standard\n" + std::string(1100, 'k') + ": 1"), 5,
       {"expected valid YAML, found a syntax error: illegal map value (a key of 1100 characters: YAML's keys written key: value end within 1024)"}},
      {"KeyOf1024", edit("convention: standard", "convention: standard\n" + std::string(1024, 'k') + ": 1"), 5, {"expected a key in the robot (one of: "}},
      // a ',' where a value may begin, outside [ ] and { }: yaml-cpp's LoadAll read it as empty documents without end
      // (all memory taken)
      {"OnlyAComma", ",\n", 1, {"expected valid YAML, found a syntax error: ',' where a value was expected"}},
      {"ACommaAfterAFlowRobot", "{name: x, convention: standard}\n,\n", 2, {"expected valid YAML, found a syntax error: ',' where a value was expected"}},
      {"ACommaAfterAnEndMarker", std::string(kBase) + "... ,\n", 12, {"expected valid YAML, found a syntax error: ',' where a value was expected"}},
      // the parser's message quotes the byte after a backslash: escaped, as what the messages echo (it was raw: an ESC, a non-UTF-8 byte)
      {"SyntaxErrorEscapeEchoedEscaped", edit("name: test", "name: \"a\\\x1b[31m\""), 3,
       {"expected valid YAML, found a syntax error: unknown escape character: \\x1b"}},
      // bytes that are not UTF-8 (Latin-1, a binary file without NULs): named at their line (yaml-cpp named a carriage
      // return alone, a second document or a syntax error, or took a comment's bytes; a review)
      {"NotUtf8AfterABackslash", edit("name: test", "name: \"a\\\xc0\""), 3,
       {"expected UTF-8 (or ASCII) text, found the byte 0xc0 at byte 10 of the line, which is not UTF-8 (Latin-1 or another encoding, or a binary file?)"}},
      {"NotUtf8Latin1Name", edit("name: test", "name: t\xe9st"), 3, {"found the byte 0xe9 at byte 8 of the line, which is not UTF-8"}},
      {"NotUtf8InAComment", edit("home: [0, 0, 10]\n", "home: [0, 0, 10]  # \xff\xfe\n"), 10, {"found the byte 0xff at byte 21 of the line"}},
      {"NotUtf8OnTheFirstLine", "\x80" + std::string(kBase), 1, {"found the byte 0x80 at byte 1 of the line"}},
      // the byte counted after a byte order mark (no column in an editor); old Mac line ends named first (such a
      // file, often MacRoman too, was named at byte 426 of line 1; the diff's review)
      {"NotUtf8AfterAByteOrderMark", "\xEF\xBB\xBF#\xe9\n" + std::string(kBase), 1, {"found the byte 0xe9 at byte 2 of the line"}},
      {"NotUtf8WithOldMacLineEnds", edit("name: test\n", "name: t\xe9st\r"), 3, {"expected lines that end in LF or CR LF, found a carriage return alone"}},
      // tool: {} said nothing and was taken as none (a review); either key alone is the other at zero
      {"ToolEmpty", edit("tool: {xyz: [0, 0, 10], zyx: [0, 0, 0]}", "tool: {}"), 11, {"expected xyz or zyx (or both) in tool, found neither (leave tool out for none)"}},
      // limits one value in SI units (5e-324 mm is 0 m): the joint's line and the file's values (it named line 1 and 0 >= 0)
      {"LimitsOneValueInSi",
       "name: t\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0}\n"
       "  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, min: 0, max: 5e-324}\n",
       6, {"expected joint 2 min < max in SI units too, found min 0 and max 4.9406564584124654e-324 mm, both 0 m"}},
      // a key that is no name: said so (it read '?')
      {"AListAsAKey", edit("name: test", "[a]: 1\nname: test"), 3, {"expected a key in the robot (one of: ", "found a list as a key"}},
      // a NUL byte (UTF-16, a binary file): said so, not yaml-cpp's "unknown escape character: \x0a" (a review)
      {"ANulByte", edit("name: test", std::string("name: test\0", 11)), 3, {"expected UTF-8 (or ASCII) text, found a NUL byte"}},
      // a carriage return alone (old Mac line ends): named at its line, not yaml-cpp's "illegal map value" on line 1 (a review)
      {"ACarriageReturnAlone", edit("name: test\n", "name: test\r"), 3,
       {"expected lines that end in LF or CR LF, found a carriage return alone"}},
      // a tab that indents: yaml-cpp's "illegal map value", and the reason
      {"ATabIndents", edit("units: {length: mm, angle: deg}", "units:\n\tlength: mm\n\tangle: deg"), 6,
       {"illegal map value (line 6 is indented with a tab: YAML indents with spaces)"}},
  };
}

class BadRobotFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadRobotFile, IsAOneLineErrorNamingOriginAndLine) {
  const BadFile& b = GetParam();
  const std::string origin = "robots/" + b.name + ".yaml";
  EXPECT_TRUE(input_error([&] { parse_robot_yaml(b.text, origin); }, origin + ":" + std::to_string(b.line) + ": ", b.says))
      << "file:\n" << b.text;
}

INSTANTIATE_TEST_SUITE_P(Cases, BadRobotFile, ::testing::ValuesIn(bad_files()),
                         [](const ::testing::TestParamInfo<BadFile>& info) { return info.param.name; });

// yaml-cpp's "illegal map value" for a key past 1024 characters names the key,
// in a list item and before a ':' that ends its line too; where the line is
// wrong whatever its key's length (a mapping under a scalar), no hint (a review)
TEST(RobotFile, ALongKeyIsNamedOnlyWhereItIsTheCause) {
  const auto message = [](const std::string& text) {
    try {
      parse_robot_yaml(text, "k.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  const std::string item = message(edit("  - {type: prismatic, a: 0, alpha: 0, d: 10, theta: 0, min: 0, max: 300}",
                                        "  - " + std::string(1100, 'k') + ":\n    type: prismatic"));
  EXPECT_NE(item.find("illegal map value (a key of 1100 characters: YAML's keys written key: value end within 1024)"), std::string::npos)
      << item;
  const std::string under = message(edit("convention: standard", "convention: standard\n  " + std::string(1100, 'v') + ": b"));
  EXPECT_NE(under.find("k.yaml:5: expected valid YAML, found a syntax error: illegal map value"), std::string::npos) << under;
  EXPECT_EQ(under.find("a key of"), std::string::npos) << under;
}

TEST(RobotFile, UnicodeNamesAreAllowed) {
  const std::string name = "Greifarm caf\xc3\xa9 \xe2\x86\x92 \xf0\x9f\xa4\x96";  // é, →, a robot face
  EXPECT_EQ(parse_robot_yaml(edit("name: test", "name: " + name), "utf8").name(), name);
  // the zero-width non-joiner (Persian spelling) and joiner (emoji sequences) are letters' business, not controls
  const std::string joined = "\xd9\x85\xdb\x8c\xe2\x80\x8c\xd8\xae \xf0\x9f\xa4\x96\xe2\x80\x8d\xf0\x9f\x94\xa7";
  EXPECT_EQ(parse_robot_yaml(edit("name: test", "name: \"" + joined + "\""), "utf8").name(), joined);
}

// UTF-16 with its byte order mark is YAML (yaml-cpp decodes it): its NUL bytes are no binary file's
TEST(RobotFile, Utf16WithItsByteOrderMarkIsRead) {
  // (quoted, after a comment with a quote in it: the quote check, whose marks do not index a UTF-16 file's bytes,
  // refused such files where the mark fell on a quote)
  const std::string text = "#" + std::string(40, ' ') + "\"\n" + edit("name: test", "name:" + std::string(36, ' ') + "\"wide\"");
  std::string le = "\xFF\xFE", be = "\xFE\xFF";
  for (char c : text) {
    le += std::string{c, '\0'};
    be += std::string{'\0', c};
  }
  EXPECT_EQ(parse_robot_yaml(le, "utf16le").name(), "wide");
  EXPECT_EQ(parse_robot_yaml(be, "utf16be").name(), "wide");
}

// Lists or mappings nested past yaml-cpp's depth guard: it said "bad file"
TEST(RobotFile, NestingTooDeepIsNamed) {
  for (const auto& [open, close] : {std::pair<std::string, std::string>{"[", "]"}, {"{a: ", "}"}}) {
    std::string deep = "name: x\njoints: ";
    for (int i = 0; i < 5000; ++i) deep += open;
    for (int i = 0; i < 5000; ++i) deep += close;
    EXPECT_TRUE(input_error([&] { parse_robot_yaml(deep + "\n", "deep"); }, "deep:2: ",
                            {"expected valid YAML, found lists or mappings nested deeper than the YAML parser takes"}));
  }
}

TEST(RobotFile, OneDocumentMayHaveItsMarkers) {
  EXPECT_EQ(parse_robot_yaml("---\n" + std::string(kBase) + "...\n", "markers").name(), "test");
}

TEST(RobotFile, QuotedTextClosedOnItsLineIsText) {
  EXPECT_EQ(parse_robot_yaml(edit("name: test\n", "name: \"a \\\"b\\\" c\"  # \"\n"), "quotes").name(), "a \"b\" c");
  EXPECT_EQ(parse_robot_yaml(edit("name: test\n", "name: 'it''s'\n"), "quotes").name(), "it's");
  // a value on the line after its key, behind a comment that holds a quote, after a byte order mark (the marks,
  // 3 bytes short there, once pointed at the comment's quote)
  EXPECT_EQ(parse_robot_yaml("\xEF\xBB\xBF" + edit("name: test\n", "name:  #\"\n  \"arm\"\n"), "quotes").name(), "arm");
  EXPECT_EQ(parse_robot_yaml(edit("name: test\n", "name: &n !!str \"arm\"\n"), "quotes").name(), "arm");
}

TEST(RobotFile, NumbersTaggedIntOrFloatAreNumbers) {
  const RobotModel r = parse_robot_yaml(edit("d: 149.09", "d: !!int 149", edit("a: 431.8", "a: !!float 431.8")), "tags");
  EXPECT_NEAR(r.joint(1).a, 0.4318, 1e-15);
  EXPECT_NEAR(r.joint(1).d, 0.149, 1e-15);
}

TEST(RobotFile, ThirtyTwoJointsAreAllowed) {
  EXPECT_EQ(parse_robot_yaml(many_joints(32), "many").dof(), 32);
}

TEST(RobotFile, MagnitudesUpToTheBoundAreAllowed) {
  // 1e6 m and 1e6 rad, in mm/deg and in m/rad; unlimited joints so home may be anywhere within the bound.
  const RobotModel mm = parse_robot_yaml(
      "name: big\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
      "  - {type: revolute, a: 1e9, alpha: -57295779.5, d: -1e9, theta: 57295779.5}\n"
      "  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, min: -1e9, max: 1e9}\n"
      "home: [-57295779.5, 1e9]\ntool: {xyz: [1e9, -1e9, 1e9], zyx: [57295779.5, 0, -57295779.5]}\n",
      "big-mm");
  EXPECT_EQ(mm.joint(0).a, 1e6);
  EXPECT_EQ(mm.joint(1).max, 1e6);
  const RobotModel m = parse_robot_yaml(
      "name: big\nconvention: standard\nunits: {length: m, angle: rad}\njoints:\n"
      "  - {type: revolute, a: 1e6, alpha: 1e6, d: -1e6, theta: -1e6, min: -1e6, max: 1e6}\n"
      "home: [1e6]\ntool: {xyz: [1e6, 0, -1e6], zyx: [1e6, -1e6, 0]}\n",
      "big-m");
  EXPECT_EQ(m.joint(0).d, -1e6);
  EXPECT_TRUE(std::isfinite(m.reach_bound()));
}

TEST(RobotFile, AnglesToTheLastDoubleWithinTheBoundAreAllowed) {
  // 57295779.51308232 deg is the largest double whose value in radians (times pi / 180) is within 1e6 rad
  const RobotModel r = parse_robot_yaml(
      "name: big\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
      "  - {type: revolute, a: 0, alpha: 57295779.51308232, d: 0, theta: -57295779.51308232}\n"
      "  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0, min: -57295779.51308232, max: 57295779.51308232}\n"
      "  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0}\n"
      "home: [0, 57295779.51308232, -57295779.51308232]\ntool: {zyx: [57295779.51308232, 0, 0]}\n",
      "big-deg");
  EXPECT_LE(r.joint(0).alpha, kMaxAngle);
  EXPECT_GT(std::nextafter(57295779.51308232, HUGE_VAL) * (M_PI / 180), kMaxAngle) << "not the last double within the bound";
  EXPECT_EQ(r.joint(1).max, r.home()[1]);
  EXPECT_TRUE(r.within_limits(r.home()));
}

TEST(RobotFile, JointsWithoutLimitsAreContinuousAndHomeDefaultsToZero) {
  const RobotModel r = parse_robot_yaml(
      "name: free\nconvention: modified\nunits: {length: m, angle: rad}\njoints:\n"
      "  - {type: revolute, a: 0, alpha: 0, d: 0.1, theta: 0}\n"
      "  - {type: revolute, a: 0.2, alpha: 1.5707963267948966, d: 0, theta: 0}\n",
      "free");
  EXPECT_FALSE(r.joint(0).limited);
  EXPECT_FALSE(r.joint(1).limited);
  EXPECT_EQ(r.convention(), DhConvention::Modified);
  EXPECT_MATRIX_NEAR(r.home(), Eigen::VectorXd::Zero(2), 0.0);
  EXPECT_TRUE(r.within_limits(Eigen::Vector2d(100.0, -100.0)));
  EXPECT_MATRIX_NEAR(r.T_flange_tool().matrix(), Eigen::Matrix4d::Identity(), 0.0);
}

// A host that sets a locale with a decimal comma (a GUI, a Python program's
// setlocale(LC_ALL, "")) once made "431.8" a bad number.
TEST(RobotFile, NumbersReadTheSameInACommaLocale) {
  const std::string comma = test::comma_locale();
  if (comma.empty()) GTEST_SKIP() << "no de_DE.UTF-8 locale and no localedef to make one";
  const RobotModel plain = parse_robot_yaml(kBase, "test:base");
  const std::string previous = std::setlocale(LC_ALL, nullptr);
  ASSERT_NE(std::setlocale(LC_ALL, comma.c_str()), nullptr);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f", 0.5);
  EXPECT_STREQ(buf, "0,5") << "the locale is in effect";
  RobotModel inside = plain;
  std::string error;
  try {
    inside = parse_robot_yaml(kBase, "test:base");
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::setlocale(LC_ALL, previous.c_str());
  EXPECT_EQ(error, "");
  EXPECT_EQ(inside.joint(1).a, plain.joint(1).a);
  EXPECT_EQ(inside.joint(1).d, plain.joint(1).d);
}

// A C++ host's global locale with a decimal comma (std::locale::global) wrote
// "1,25" and "20.000,5" into the library's messages: they read the "C" way.
TEST(RobotFile, MessagesReadTheSameUnderAHostsGlobalCommaLocale) {
  const std::string comma = test::comma_locale();
  if (comma.empty()) GTEST_SKIP() << "no de_DE.UTF-8 locale and no localedef to make one";
  const std::locale previous = std::locale::global(std::locale(comma));
  std::ostringstream check;
  check << 1.25;
  const std::string in_effect = check.str();
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string file = message([] { parse_robot_yaml(edit("min: -160, max: 160", "min: 1000.25, max: 1000"), "t.yaml"); });
  Joint j;
  j.a = 0.1;
  j.limited = true;
  j.min = -1;
  j.max = 1;
  Eigen::VectorXd home(1);
  home << 1.25;
  const std::string model = message([&] { RobotModel("x", DhConvention::Standard, Units{}, {j}, home); });
  std::locale::global(previous);
  EXPECT_EQ(in_effect, "1,25") << "the locale is in effect";
  EXPECT_NE(file.find("found min 1000.25 >= max 1000"), std::string::npos) << file;
  EXPECT_NE(model.find("within its limits [-1, 1] rad, found 1.25"), std::string::npos) << model;
}

TEST(RobotFile, UnitsAreConvertedToSi) {
  // The same arm in mm/deg and in m/rad.
  const RobotModel mm = parse_robot_yaml(
      "name: u\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
      "  - {type: revolute, a: 250, alpha: 180, d: 100, theta: 30, min: -90, max: 90}\n"
      "  - {type: prismatic, a: 0, alpha: 0, d: 50, theta: 45, min: -200, max: 100}\n"
      "home: [10, -20]\ntool: {xyz: [1, 2, 3], zyx: [10, 20, 30]}\nbase: {xyz: [100, -200, 300], zyx: [90, 0, 180]}\n",
      "u-mm");
  const RobotModel m = parse_robot_yaml(
      "name: u\nconvention: standard\nunits: {length: m, angle: rad}\njoints:\n"
      "  - {type: revolute, a: 0.25, alpha: 3.141592653589793, d: 0.1, theta: 0.5235987755982988, min: -1.5707963267948966, max: 1.5707963267948966}\n"
      "  - {type: prismatic, a: 0, alpha: 0, d: 0.05, theta: 0.7853981633974483, min: -0.2, max: 0.1}\n"
      "home: [0.17453292519943295, -0.02]\ntool: {xyz: [0.001, 0.002, 0.003], zyx: [0.17453292519943295, 0.3490658503988659, 0.5235987755982988]}\n"
      "base: {xyz: [0.1, -0.2, 0.3], zyx: [1.5707963267948966, 0, 3.141592653589793]}\n",
      "u-m");
  EXPECT_EQ(mm.declared_units().length, LengthUnit::Millimetre);
  EXPECT_EQ(mm.declared_units().angle, AngleUnit::Degree);
  EXPECT_EQ(m.declared_units().length, LengthUnit::Metre);
  EXPECT_EQ(m.declared_units().angle, AngleUnit::Radian);
  for (int i = 0; i < 2; ++i) {
    const Joint &a = mm.joint(i), &b = m.joint(i);
    EXPECT_NEAR(a.a, b.a, 1e-15);
    EXPECT_NEAR(a.alpha, b.alpha, 1e-15);
    EXPECT_NEAR(a.d, b.d, 1e-15);
    EXPECT_NEAR(a.theta, b.theta, 1e-15);
    EXPECT_NEAR(a.min, b.min, 1e-15);
    EXPECT_NEAR(a.max, b.max, 1e-15);
  }
  EXPECT_MATRIX_NEAR(mm.home(), m.home(), 1e-15);
  EXPECT_MATRIX_NEAR(mm.T_flange_tool().matrix(), m.T_flange_tool().matrix(), 1e-15);
  // base: Rz(90) Rx(180) at (0.1, -0.2, 0.3) m, written out
  Eigen::Matrix4d base;
  base << 0, 1, 0, 0.1, 1, 0, 0, -0.2, 0, 0, -1, 0.3, 0, 0, 0, 1;
  EXPECT_MATRIX_NEAR(mm.T_base_0().matrix(), base, 1e-15);
  EXPECT_MATRIX_NEAR(m.T_base_0().matrix(), base, 1e-15);
  EXPECT_TRUE(mm.has_base());
  // declared joint units: deg for the revolute joint, mm for the prismatic one
  EXPECT_MATRIX_NEAR(mm.joints_to_declared(mm.home()), Eigen::Vector2d(10, -20), 1e-12);
  EXPECT_MATRIX_NEAR(mm.joints_from_declared(Eigen::Vector2d(90, 100)), Eigen::Vector2d(M_PI / 2, 0.1), 1e-15);
}

// Joints back in declared units are the values that read back as the
// joints: every catalog limit in the file's own numbers (the Puma's and the
// Kuka's -125 deg divided back were -125.00000000000001, printed past the
// limit), and random joints exactly where a value within a float step does.
// A limit whose quotient and a neighbour both read back as it, as short:
// the one within the range (robots --json printed -116.51260542880482 for a
// file's max of -116.51260542880483 deg, one digit past it, and so did
// answers at that limit).
TEST(RobotFile, LimitsPrintWithinTheFilesRange) {
  const RobotModel r = parse_robot_yaml(
      "name: ulp\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
      "  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0, min: -124, max: -116.51260542880483}\n"
      "home: [-120]\n",
      "ulp");
  const double A = r.declared_units().radians_per_unit(), file = -116.51260542880483;
  ASSERT_NE(declared_value(r.joint(0).max, A), file) << "the quotient alone: the case this test is for";
  EXPECT_GT(declared_value(r.joint(0).max, A), file);
  EXPECT_EQ(declared_limit(r.joint(0), true, A), file);
  EXPECT_EQ(r.joints_to_declared(Eigen::VectorXd::Constant(1, r.joint(0).max))[0], file) << "an answer at the limit";
  // a min takes the larger of the two: here the quotient
  EXPECT_EQ(declared_value(r.joint(0).max, A, 1), declared_value(r.joint(0).max, A));
}

TEST(RobotFile, JointsInDeclaredUnitsReadBackAsTheJoints) {
  const RobotModel puma = load_catalog_robot("puma560");
  EXPECT_EQ(puma.joints_to_declared(Eigen::VectorXd::Constant(6, puma.joint(4).min))[4], -125.0);
  for (const std::string& name : catalog_names()) {
    const RobotModel r = load_catalog_robot(name);
    const YAML::Node file = YAML::LoadFile(std::string(EVOIK_SOURCE_DIR) + "/host/robots/" + name + ".yaml");
    Eigen::VectorXd lo(r.dof()), hi(r.dof());
    for (int i = 0; i < r.dof(); ++i) {
      lo[i] = r.joint(i).limited ? r.joint(i).min : 0;
      hi[i] = r.joint(i).limited ? r.joint(i).max : 0;
    }
    const Eigen::VectorXd dlo = r.joints_to_declared(lo), dhi = r.joints_to_declared(hi);
    const double L = r.declared_units().metres_per_unit(), A = r.declared_units().radians_per_unit();
    for (int i = 0; i < r.dof(); ++i) {
      const YAML::Node j = file["joints"][static_cast<std::size_t>(i)];
      // the D-H table as the file gives it (evoik robots --json prints these)
      EXPECT_EQ(declared_value(r.joint(i).a, L), j["a"].as<double>()) << name << " joint " << i + 1;
      EXPECT_EQ(declared_value(r.joint(i).alpha, A), j["alpha"].as<double>()) << name << " joint " << i + 1;
      EXPECT_EQ(declared_value(r.joint(i).d, L), j["d"].as<double>()) << name << " joint " << i + 1;
      EXPECT_EQ(declared_value(r.joint(i).theta, A), j["theta"].as<double>()) << name << " joint " << i + 1;
      if (!r.joint(i).limited) continue;
      EXPECT_EQ(dlo[i], j["min"].as<double>()) << name << " joint " << i + 1;
      EXPECT_EQ(dhi[i], j["max"].as<double>()) << name << " joint " << i + 1;
    }
    EXPECT_EQ(r.joints_from_declared(dlo), lo) << name;
    EXPECT_EQ(r.joints_from_declared(dhi), hi) << name;
  }
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> angle(-6.0, 6.0);
  int exact = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    const Eigen::VectorXd d = puma.joints_to_declared(q), back = puma.joints_from_declared(d);
    for (int i = 0; i < 6; ++i) {
      ASSERT_NEAR(d[i], q[i] * 180 / M_PI, 1e-13) << q[i];
      if (back[i] == q[i]) {
        ++exact;
        continue;
      }
      // none reads back: no value within two float steps of the quotient does
      double c = std::nextafter(std::nextafter(q[i] / puma.joint_unit_scale(i), -HUGE_VAL), -HUGE_VAL);
      for (int step = 0; step < 5; ++step, c = std::nextafter(c, HUGE_VAL))
        ASSERT_NE(c * puma.joint_unit_scale(i), q[i]) << "q " << q[i] << " reads back from " << c << ", given " << d[i];
    }
  }
  // (a degree is coarser in floats than its radians: about a tenth of the values in radians have no degree value)
  std::cout << "[ units    ] " << exact << " of 120000 random joints read back exactly" << std::endl;
  EXPECT_GT(exact, 100000);
}

// A model built in code meets the bounds a file does (robot_model.hpp:
// kMaxLength, kMaxAngle), and its tool is a rotation: a joint of a = 1e20 m
// once gave infinite errors, a sheared tool kernels and host FK that disagree.
TEST(RobotModel, DirectConstructionIsBoundedAndTheToolIsARotation) {
  Joint j;
  j.a = 0.1;
  const auto says = [&](const std::vector<Joint>& joints, const Eigen::Isometry3d& tool, const std::string& text) {
    try {
      RobotModel("x", DhConvention::Standard, Units{}, joints, {}, tool);
      ADD_FAILURE() << "no error, expected: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  Joint far = j;
  far.a = 1e20;
  says({j, far}, Eigen::Isometry3d::Identity(), "expected |joint 2 a| <= 1e+06 m, found 1e+20");
  Joint turned = j;
  turned.alpha = 2e6;
  says({turned}, Eigen::Isometry3d::Identity(), "expected |joint 1 alpha| <= 1e+06 rad");
  Joint slide = j;
  slide.type = JointType::Prismatic;
  slide.limited = true;
  slide.min = 0;
  slide.max = 1e7;
  says({slide}, Eigen::Isometry3d::Identity(), "expected |joint 1 max| <= 1e+06 m");
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  tool.translation() << 1e300, 0, 0;
  says({j}, tool, "expected |tool xyz's x| <= 1e+06 m");
  Eigen::Isometry3d row = Eigen::Isometry3d::Identity();
  row.matrix()(3, 2) = 0.4;  // a transposed matrix's translation
  says({j}, row, "tool: expected a bottom row of (0, 0, 0, 1), found (0, 0, 0.4, 1)");
  try {
    RobotModel("x", DhConvention::Standard, Units{}, {j}, {}, Eigen::Isometry3d::Identity(), row);
    ADD_FAILURE() << "no error for a base with a bottom row of (0, 0, 0.4, 1)";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("base: expected a bottom row of (0, 0, 0, 1)"), std::string::npos) << e.what();
  }
  for (const char* kind : {"sheared", "scaled", "zero", "mirrored"}) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (kind == std::string("sheared")) t.matrix()(0, 1) = 0.7;
    if (kind == std::string("scaled")) t.linear() *= 2;
    if (kind == std::string("zero")) t.linear().setZero();
    if (kind == std::string("mirrored")) t.linear() *= -1;
    says({j}, t, "tool: expected a rotation (orthonormal, determinant +1)");
    try {
      RobotModel("x", DhConvention::Standard, Units{}, {j}, {}, Eigen::Isometry3d::Identity(), t);
      ADD_FAILURE() << "no error for a " << kind << " base";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("base: expected a rotation (orthonormal, determinant +1)"), std::string::npos) << e.what();
    }
  }
  // rounding is no error
  Eigen::Isometry3d rounded = Eigen::Isometry3d::Identity();
  rounded.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() * (1 + 1e-9);
  EXPECT_NO_THROW(RobotModel("x", DhConvention::Standard, Units{}, {j}, {}, rounded));
}

TEST(RobotModel, ConstructorValidatesDirectly) {
  Joint j;
  j.a = 0.1;
  EXPECT_THROW(RobotModel("x", DhConvention::Standard, Units{}, {}), InputError);
  EXPECT_THROW(RobotModel("x", DhConvention::Standard, Units{}, std::vector<Joint>(33, j)), InputError);
  EXPECT_THROW(RobotModel("", DhConvention::Standard, Units{}, {j}), InputError);
  // a name with a control character (a newline would break every line of text that names it), as a robot file's
  try {
    RobotModel("arm\nx", DhConvention::Standard, Units{}, {j});
    ADD_FAILURE() << "a newline in the name: accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot: expected a UTF-8 name without control characters, found 'arm\\x0ax'");
  }
  EXPECT_NO_THROW(RobotModel("arm \xc3\xa9", DhConvention::Standard, Units{}, {j})) << "UTF-8 beyond ASCII is no control character";
  // what a robot file refuses in a name, refused in code too (blanks, U+202E, a byte order mark were taken)
  for (const char* name : {"  ", "a\xe2\x80\xae" "b", "\xef\xbb\xbf" "arm", "a\xff"})
    EXPECT_THROW(RobotModel(name, DhConvention::Standard, Units{}, {j}), InputError) << printable(name);
  EXPECT_THROW(RobotModel("x", DhConvention::Standard, Units{}, {j}, Eigen::VectorXd::Zero(2)), InputError);
  // a home that is not a number is named so, not "outside its limits" (of a joint without limits)
  try {
    RobotModel("x", DhConvention::Standard, Units{}, {j}, Eigen::VectorXd::Constant(1, std::nan("")));
    ADD_FAILURE() << "a NaN home: accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot 'x': expected joint 1's home finite, found nan");
  }
  Joint bad = j;
  bad.limited = true;
  bad.min = 1;
  bad.max = 1;
  EXPECT_THROW(RobotModel("x", DhConvention::Standard, Units{}, {bad}), InputError);
  Joint nan = j;
  nan.d = std::nan("");
  EXPECT_THROW(RobotModel("x", DhConvention::Standard, Units{}, {nan}), InputError);
  Joint lim = j;
  lim.limited = true;
  lim.min = -1;
  lim.max = 1;
  try {
    RobotModel("x", DhConvention::Standard, Units{}, {lim}, Eigen::VectorXd::Constant(1, 2.0));
    ADD_FAILURE() << "a home outside the limits: accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot 'x': expected joint 1's home within its limits [-1, 1] rad, found 2");
  }
  try {  // to the digits that tell it from the limit (it read "found 1.5708 against [-1.5708, 1.5708]")
    Joint half = lim;
    half.min = -M_PI / 2;
    half.max = M_PI / 2;
    RobotModel("x", DhConvention::Standard, Units{}, {half}, Eigen::VectorXd::Constant(1, M_PI / 2 + 3e-9));
    ADD_FAILURE() << "a home 3e-9 rad past a limit: accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot 'x': expected joint 1's home within its limits [-1.570796327, 1.570796327] rad, found 1.57079633");
  }
  EXPECT_NO_THROW(RobotModel("x", DhConvention::Standard, Units{}, {lim}, Eigen::VectorXd::Constant(1, 0.5)));
  // no home given, and limits without 0: the default named (it read "home: joint 1 outside its limits", of a home
  // the caller never gave: a review)
  Joint away = lim;
  away.min = 0.5;
  try {
    RobotModel("x", DhConvention::Standard, Units{}, {away});
    ADD_FAILURE() << "limits without the default home: accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot 'x': expected joint 1's limits [0.5, 1] rad to contain 0, the default home; give a home");
  }
}

// ---------------------------------------------------------------------------
// Files on disk: the path is the origin.

TEST(RobotFileOnDisk, BadFilesNameThePathAndLine) {
  struct {
    const char* file;
    int line;
    const char* says;
  } cases[] = {
      {"bad_alpha_typo.yaml", 7, "expected a key in joint 2 (one of: a, alpha, d, max, min, theta, type), found 'alpah'"},
      {"bad_min_max.yaml", 8, "expected joint 3 min < max, found min 300 >= max -300"},
      {"bad_not_a_mapping.yaml", 2, "expected a robot description as a YAML mapping, found a list"},
      {"bad_missing_theta.yaml", 6, "expected field 'theta' in joint 1 (type, a, alpha, d, theta are required), found none"},
      {"bad_home_outside.yaml", 10, "expected joint 2's home within its limits [-90, 90], found 95"},
      {"empty.yaml", 1, "expected a robot description, found an empty file"},
  };
  for (const auto& c : cases) {
    const std::string path = kDataDir + "/" + c.file;
    const std::string prefix = path + ":" + std::to_string(c.line) + ": ";
    EXPECT_TRUE(input_error([&] { load_robot_file(path); }, prefix, {c.says}));
    EXPECT_TRUE(input_error([&] { load_robot(path); }, prefix, {c.says})) << "via load_robot";
  }
}

TEST(RobotFileOnDisk, AGoodFileLoadsByPath) {
  const RobotModel r = load_robot(kDataDir + "/good_rrp.yaml");
  EXPECT_EQ(r.name(), "good-rrp");
  EXPECT_EQ(r.joint_types_string(), "RRP");
}

TEST(RobotFileOnDisk, UnreadablePathsAreErrors) {
  // Tests may run as root, so no permission tricks: a directory and a missing file.
  EXPECT_TRUE(input_error([&] { load_robot_file(kDataDir); }, kDataDir + ": ",
                          {"expected a readable robot file, found a directory"}));
  EXPECT_TRUE(input_error([&] { load_robot(kDataDir + "/"); }, kDataDir + "/: ",
                          {"expected a readable robot file, found a directory"}));
  const std::string missing = kDataDir + "/no-such-robot.yaml";
  EXPECT_TRUE(input_error([&] { load_robot_file(missing); }, missing + ": ", {"expected a readable robot file, found no such file"}));
  EXPECT_TRUE(input_error([&] { load_robot("no-such-robot.yaml"); }, "no-such-robot.yaml: ", {"found no such file"}));
}

TEST(RobotFileOnDisk, ALoopOfLinksIsNamedAsSuch) {
  // Two links to each other: open() fails with ELOOP. Before, a path said "no
  // such file" and a bare name "expected a catalog robot".
  const fs::path dir = fs::temp_directory_path() / ("evoik-robot-loop-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::create_symlink("loop-b", dir / "loop-a");
  fs::create_symlink("loop-a", dir / "loop-b");
  const std::string path = (dir / "loop-a").string();
  const std::string says = "expected a readable robot file, found a file that cannot be opened: " + std::string(std::strerror(ELOOP));
  EXPECT_TRUE(input_error([&] { load_robot_file(path); }, path + ": ", {says}));
  EXPECT_TRUE(input_error([&] { load_robot(path); }, path + ": ", {says}));
  const fs::path was = fs::current_path();
  fs::current_path(dir);  // a bare name, as --robot loop-a
  const ::testing::AssertionResult bare = input_error([&] { load_robot("loop-a"); }, "loop-a: ", {says});
  fs::current_path(was);
  EXPECT_TRUE(bare);
  // a link to nothing is a missing file
  fs::create_symlink("nothing-there", dir / "dangling");
  EXPECT_TRUE(input_error([&] { load_robot((dir / "dangling").string()); }, (dir / "dangling").string() + ": ",
                          {"expected a readable robot file, found no such file"}));
  fs::remove_all(dir);
}

TEST(RobotFileOnDisk, WhitespaceOnlyFileInATempDir) {
  const fs::path dir = fs::temp_directory_path() / ("evoik-robot-file-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "blank.yaml").string();
  std::ofstream(path) << "\n   \n\t\n";
  EXPECT_TRUE(input_error([&] { load_robot_file(path); }, path + ":1: ", {"found an empty file"}));
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------
// Size: at most kMaxRobotFileBytes are read, whatever the file is.

/// The base file padded with a comment to exactly `bytes` bytes: a valid robot.
std::string padded_robot(size_t bytes) {
  std::string s = std::string(kBase) + "#";
  s.resize(bytes - 1, 'x');
  return s + "\n";
}

const std::string kTooLarge = "expected a robot file of at most 1 MiB, found more";

struct TempDir {
  fs::path dir = fs::temp_directory_path() / ("evoik-robot-size-test-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
  std::string file(const std::string& name, const std::string& text) const {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
};

TEST(RobotFile, TextOverOneMebibyteIsRejected) {
  EXPECT_EQ(parse_robot_yaml(padded_robot(kMaxRobotFileBytes), "max").name(), "test");
  EXPECT_TRUE(input_error([] { parse_robot_yaml(padded_robot(kMaxRobotFileBytes + 1), "big"); }, "big:1: ", {kTooLarge}));
}

TEST(RobotFileOnDisk, FileOverOneMebibyteIsRejected) {
  const TempDir t;
  EXPECT_EQ(load_robot(t.file("max.yaml", padded_robot(kMaxRobotFileBytes))).name(), "test");
  const std::string big = t.file("big.yaml", padded_robot(kMaxRobotFileBytes + 1));
  EXPECT_TRUE(input_error([&] { load_robot(big); }, big + ":1: ", {kTooLarge}));
}

TEST(RobotFileOnDisk, DevZeroIsRejectedAfterOneMebibyte) {
  // Before the cap this read grew to 16 GB; a character device has no size to stat.
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  EXPECT_TRUE(input_error([] { load_robot("/dev/zero"); }, "/dev/zero:1: ", {kTooLarge}));
}

/// Loads `path`, a FIFO, while a thread writes `text` into it; the writer stops
/// at the first failed write (the reader closed early: EPIPE, SIGPIPE ignored).
RobotModel load_through_fifo(const std::string& path, const std::string& text) {
  if (::mkfifo(path.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + path + " failed");
  void (*old_handler)(int) = std::signal(SIGPIPE, SIG_IGN);
  std::thread writer([&] {
    const int fd = ::open(path.c_str(), O_WRONLY);  // waits for the reader
    if (fd < 0) return;
    for (size_t at = 0; at < text.size();) {
      const ssize_t n = ::write(fd, text.data() + at, std::min<size_t>(text.size() - at, 65536));
      if (n <= 0) break;
      at += static_cast<size_t>(n);
    }
    ::close(fd);
  });
  struct Cleanup {
    std::thread& writer;
    void (*old_handler)(int);
    ~Cleanup() {
      writer.join();
      std::signal(SIGPIPE, old_handler);
    }
  } cleanup{writer, old_handler};
  return load_robot(path);
}

TEST(RobotFileOnDisk, FifoIsReadUpToTheCap) {
  const TempDir t;
  EXPECT_EQ(load_through_fifo((t.dir / "small.yaml").string(), kBase).name(), "test");
  const std::string big = (t.dir / "big.yaml").string();
  EXPECT_TRUE(input_error([&] { load_through_fifo(big, padded_robot(2 * kMaxRobotFileBytes)); }, big + ":1: ", {kTooLarge}));
}

// ---------------------------------------------------------------------------
// The catalog.

std::vector<std::string> robot_files_on_disk() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSourceDir + "/host/robots"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Catalog, NamesAreTheFilesInHostRobots) {
  EXPECT_EQ(catalog_names(), robot_files_on_disk());
  EXPECT_EQ(catalog_names(), (std::vector<std::string>{"iiwa14", "kuka", "pa10-7c", "panda", "puma560", "scara", "ur5"}));
}

void expect_same_model(const RobotModel& a, const RobotModel& b) {
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.convention(), b.convention());
  EXPECT_EQ(a.declared_units().length, b.declared_units().length);
  EXPECT_EQ(a.declared_units().angle, b.declared_units().angle);
  ASSERT_EQ(a.dof(), b.dof());
  for (int i = 0; i < a.dof(); ++i) {
    const Joint &x = a.joint(i), &y = b.joint(i);
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.a, y.a);
    EXPECT_EQ(x.alpha, y.alpha);
    EXPECT_EQ(x.d, y.d);
    EXPECT_EQ(x.theta, y.theta);
    EXPECT_EQ(x.limited, y.limited);
    EXPECT_EQ(x.min, y.min);
    EXPECT_EQ(x.max, y.max);
  }
  EXPECT_EQ(a.home(), b.home());
  EXPECT_EQ(a.T_flange_tool().matrix(), b.T_flange_tool().matrix());
}

class CatalogRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(CatalogRobot, LoadsByNameAndByPathToTheSameModel) {
  const std::string name = GetParam();
  const std::string path = kSourceDir + "/host/robots/" + name + ".yaml";
  const RobotModel by_name = load_robot(name);
  EXPECT_EQ(by_name.name(), name);
  expect_same_model(by_name, load_catalog_robot(name));
  expect_same_model(by_name, load_robot(path));
  expect_same_model(by_name, load_robot_file(path));
  EXPECT_TRUE(by_name.within_limits(by_name.home())) << "home inside the limits";
  EXPECT_GT(by_name.reach_bound(), 0.1);
}

TEST_P(CatalogRobot, EmbeddedTextEqualsTheFile) {
  const std::string name = GetParam();
  const std::string file = read_file(kSourceDir + "/host/robots/" + name + ".yaml");
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(catalog_yaml(name), file) << "rebuild to re-embed host/robots/" << name << ".yaml";
}

INSTANTIATE_TEST_SUITE_P(All, CatalogRobot, ::testing::ValuesIn(catalog_names()),
                         test::StringParamName());

TEST(Catalog, UnknownNameListsTheCatalog) {
  std::string msg;
  EXPECT_TRUE(input_error([] { load_robot("puma600"); },
                          "expected a catalog robot (iiwa14, kuka, pa10-7c, panda, puma560, scara, ur5) or a path to a robot file, "
                          "found 'puma600'",
                          {}, &msg));
  EXPECT_THROW(catalog_yaml("puma600"), InputError);
  EXPECT_THROW(load_catalog_robot("puma600"), InputError);
}

// The paper's robots carry Table I exactly (standard D-H, mm, deg, theta offsets 0).
struct DhRow {
  double d, a, alpha;
};

void expect_table(const std::string& name, const std::string& types, const std::vector<DhRow>& rows) {
  SCOPED_TRACE(name);
  const RobotModel r = load_catalog_robot(name);
  EXPECT_EQ(r.convention(), DhConvention::Standard);
  EXPECT_EQ(r.declared_units().length, LengthUnit::Millimetre);
  EXPECT_EQ(r.declared_units().angle, AngleUnit::Degree);
  EXPECT_EQ(r.joint_types_string(), types);
  ASSERT_EQ(r.dof(), static_cast<int>(rows.size()));
  for (int i = 0; i < r.dof(); ++i) {
    SCOPED_TRACE("joint " + std::to_string(i + 1));
    EXPECT_NEAR(r.joint(i).d, rows[static_cast<size_t>(i)].d * 1e-3, 1e-15);
    EXPECT_NEAR(r.joint(i).a, rows[static_cast<size_t>(i)].a * 1e-3, 1e-15);
    EXPECT_NEAR(r.joint(i).alpha, rows[static_cast<size_t>(i)].alpha * kDeg, 1e-15);
    EXPECT_EQ(r.joint(i).theta, 0.0);
  }
  EXPECT_EQ(r.T_flange_tool().matrix(), Eigen::Matrix4d::Identity());
}

TEST(Catalog, PaperRobotsCarryTableIExactly) {
  expect_table("puma560", "RRRRRR",
               {{0, 0, -90}, {149.09, 431.8, 0}, {0, -20.3, 90}, {433.07, 0, -90}, {0, 0, 90}, {56.25, 0, 0}});
  expect_table("kuka", "RRRRRR", {{700, 750, -90}, {0, 1250, 0}, {0, -55, -90}, {1500, 0, 90}, {0, 0, 90}, {-230, 0, 180}});
  expect_table("pa10-7c", "RRRRRRR",
               {{317, 0, -90}, {0, 0, 90}, {450, 0, -90}, {0, 0, 90}, {480, 0, -90}, {0, 0, 90}, {70, 0, 0}});
  expect_table("scara", "RRPR", {{0, 250, 0}, {0, 350, 180}, {0, 0, 0}, {114.5, 0, 0}});
}

}  // namespace
}  // namespace evoik
