// evoik serve: JSON requests in, one JSON answer per line out, flushed at
// once; answers equal `evoik solve`'s; bad requests answered with an error
// and the server goes on.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "batch_test_support.hpp"
#include "cli_process.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "test_helpers.hpp"
#if EVOIK_HAS_OPENCL
#include "opencl_test_support.hpp"
#endif

extern char** environ;

namespace evoik {
namespace {

using json = nlohmann::json;
using test::Process;
using test::run_evoik;
using test::TempDir;
constexpr double kDeg = M_PI / 180.0;

/// The lines of a text.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

/// The answers of `serve` to `requests` (one per line), the ready line first.
std::vector<json> serve(const std::vector<std::string>& requests, const std::vector<std::string>& flags, Process* p = nullptr) {
  TempDir dir("serve");
  std::ofstream(dir / "in.jsonl") << [&] {
    std::string s;
    for (const std::string& r : requests) s += r + "\n";
    return s;
  }();
  std::vector<std::string> args = {"serve", "--robot", "puma560", "--threads", "1"};
  args.insert(args.end(), flags.begin(), flags.end());
  const Process run = run_evoik(args, {}, "", (dir / "in.jsonl").string());
  if (p) *p = run;
  std::vector<json> out;
  for (const std::string& line : lines_of(run.out)) out.push_back(json::parse(line));
  return out;
}

std::string solve_joints(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"solve", "--robot", "puma560", "--threads", "1", "--json"};
  all.insert(all.end(), args.begin(), args.end());
  const Process p = run_evoik(all);
  EXPECT_LE(p.code, 1) << p;
  return json::parse(p.out).at("joints").dump();
}

/// Each answer out[i] an error (no joints) that starts with its `says`.
void expect_errors(const std::vector<json>& out, const std::vector<std::pair<std::size_t, std::string>>& errors) {
  for (const auto& [i, says] : errors) {
    ASSERT_LT(i, out.size());
    ASSERT_TRUE(out[i].contains("error")) << out[i];
    EXPECT_EQ(out[i].at("error").get<std::string>().rfind(says, 0), 0u) << out[i] << "\nexpected it to start with " << says;
    EXPECT_FALSE(out[i].contains("joints")) << out[i];
  }
}

TEST(ServeCli, AnswersAsSolveDoesAndGoesOnAfterBadRequests) {
  const RobotModel r = load_catalog_robot("puma560");
  const Eigen::Isometry3d T = pose_from_xyz_zyx(Eigen::Vector3d(-0.280, 0.360, 0.700), Eigen::Vector3d(30, 15, -60) * kDeg);
  const Eigen::Quaterniond q(T.linear());
  std::ostringstream quat;
  quat << std::setprecision(17) << "[" << q.x() << "," << q.y() << "," << q.z() << "," << q.w() << "]";
  const std::vector<std::string> requests = {
      R"({"id":1,"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})",
      "",
      R"({"id":"two","target":{"position":[-280,360,700],"zyx":[30,15,-60]},"start":[10,-20,30,0,40,0]})",
      R"(not json)",
      R"([1,2])",
      R"({"id":4,"targt":{}})",
      R"({"id":5,"target":{"position":[-280,360,"700"],"zyx":[30,15,-60]}})",
      R"({"id":6,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"start":[0,0,0,0,0,500]})",
      R"({"id":7,"target":{"position":[-280,360,700],"zyx":[30,15,-60],"quaternion_xyzw":[0,0,0,1]}})",
      R"({"id":8,"target":{"position":[-280,360,700],"quaternion_wxyz":[2,0,0,0]}})",
      R"({"id":9,"target":{"position":[-280,360,700]}})",
      R"({"id":10,"target":{"position":[-280,360,700],"quaternion_xyzw":)" + quat.str() + "}}",
      R"({"id":11,"target":{"position":[0,0,0],"zyx":[0,0,0]}})",
      R"({"id":12,"target":{"position":[-280,360,700],"zyx":[30,15]},"start":[1,2]})",
      R"({"id":1,"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})",
      R"({"id":16,"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})" + std::string(70000, ' '),
      R"({"id":17,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"target":{"position":[0,0,0],"zyx":[0,0,0]}})",
      R"({"id":18,"target":{"position":[1e400,360,700],"zyx":[30,15,-60]}})",
      R"({"id":19,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"problem_id":-1})",
      R"({"id":20,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"problem_id":4294967296})",
      R"({"id":21,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"problem_id":"8"})",
      R"({"id":22,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"problem_id":0})",
      R"({"target":{"position":[-1e999,360,700],"zyx":[30,15,1e400]},"id":"after"})",
      R"({"id":"a \" 1e400","target":{"position":[1e400,360,700],"zyx":[30,15,-60]}})",
      R"({"id":[1e400,2],"target":{"position":[1e400,360,700],"zyx":[30,15,-60]}})",
      // a literal that is not 0 read as 0 (1e-400; nlohmann's reader says nothing): refused as 1e400 is
      R"({"id":26,"target":{"position":[-280,360,700],"zyx":[30,1.5e-400,-60]}})",
      R"({"id":27,"target":{"position":[-280,360,700],"zyx":[30.0,15,-60.0]},"start":[0.0,0e9,-0.0,0,0,0]})",
      // an integral float as problem_id, as Python's json writes one (found '100.0' was refused); a fraction is not one
      R"({"id":28,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"problem_id":1e2})",
      R"({"id":29,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"problem_id":2.5})",
      R"({"id":30,"target":{"position":[-280,360,700],"zyx":[30,15,-60]},"problem_id":100})",
  };
  Process p;
  const std::vector<json> out = serve(requests, {"--max-generations", "200"}, &p);
  EXPECT_EQ(p.code, 0) << p;
  ASSERT_EQ(out.size(), requests.size()) << p;  // the ready line, and one answer per non-blank request
  EXPECT_EQ(out[0].at("ready"), true);
  EXPECT_EQ(out[0].at("robot"), "puma560");
  EXPECT_EQ(out[0].at("dof"), 6);
  EXPECT_EQ(out[0].at("units").at("length"), "mm");
  EXPECT_EQ(out[0].at("joint_units"), "deg (revolute)");
  EXPECT_EQ(out[0].at("population"), 16);  // the method's default m, resolved
  EXPECT_EQ(out[0].at("parents"), 4);
  EXPECT_EQ(out[0].at("request_options").dump(),
            R"(["tol-pos","tol-ori","weight-pos","weight-ori","max-generations","stall","time-limit-ms","solutions",)"
            R"("solution-generations","solution-separation","order","nearest"])");

  // the same answers as evoik solve with the same flags
  EXPECT_EQ(out[1].at("id"), 1);
  EXPECT_EQ(out[1].at("status"), "converged");
  EXPECT_EQ(out[1].at("joints").dump(), solve_joints({"--target=-280,360,700,30,15,-60", "--max-generations", "200"}));
  EXPECT_GT(out[1].at("time_us").get<double>(), 0.0);
  EXPECT_EQ(out[2].at("id"), "two");
  EXPECT_EQ(out[2].at("joints").dump(),
            solve_joints({"--target=-280,360,700,30,15,-60", "--start", "10,-20,30,0,40,0", "--max-generations", "200"}));
  EXPECT_EQ(out[14].at("joints"), out[1].at("joints")) << "the same request, the same answer";
  EXPECT_EQ(out[21].at("joints"), out[1].at("joints")) << "problem_id 0, the default";

  const std::vector<std::pair<std::size_t, std::string>> errors = {
      {3, "stdin:4: expected a JSON object, found text that is not JSON (parse error at line 1, column 2: "},
      {4, "stdin:5: expected a JSON object, found an array"},
      {5, "stdin:6: expected the keys id, target, start, problem_id and options, found 'targt'"},
      {6, "stdin:7: target: position[2]: expected a number, found a string"},
      {7, "stdin:8: start: expected q6 within [-266, 266] deg, found 500"},
      {8, "stdin:9: target: expected one rotation, found quaternion_xyzw and zyx"},
      {9, "stdin:10: target: expected a unit quaternion (qw,qx,qy,qz, norm 1 within 0.001), found norm 2"},
      {10, "stdin:11: target: expected a rotation (zyx, quaternion_xyzw or quaternion_wxyz)"},
      {13, "stdin:14: target: zyx: expected an array of 3 numbers, found 2 values"},
      {15, "stdin:16: expected a request of at most 65536 characters, found a longer one"},
      {16, "stdin:17: expected each key once in an object, found 'target' twice"},
      {17, "stdin:18: expected numbers a double holds, found '1e400', which is past a double's range (about 1.8e308 in magnitude)"},
      {18, "stdin:19: problem_id: expected an integer from 0 to 4294967295, found '-1'"},
      {19, "stdin:20: problem_id: expected an integer from 0 to 4294967295, found '4294967296'"},
      {20, "stdin:21: problem_id: expected an integer from 0 to 4294967295, found a string"},
      {22, "stdin:23: expected numbers a double holds, found '-1e999', which is past a double's range (about 1.8e308 in magnitude)"},
      {25, "stdin:26: expected numbers a double holds, found '1.5e-400', which underflows a double to 0 (write 0 for zero)"},
      {28, "stdin:29: problem_id: expected an integer from 0 to 4294967295, found '2.5'"},
  };
  expect_errors(out, errors);
  EXPECT_FALSE(out[3].contains("id")) << "no id in what is not JSON";
  EXPECT_EQ(out[17].at("id"), 18) << "the id of a request with a number no double holds (it had none; a review)";
  EXPECT_EQ(out[22].at("id"), "after") << "the id after two such numbers";
  EXPECT_EQ(out[23].at("id"), "a \" 1e400") << "a string holding the number is the string";
  EXPECT_FALSE(out[24].contains("id")) << "an id holding such a number has none to echo";
  EXPECT_EQ(out[5].at("id"), 4) << "the id of a bad request is echoed";
  EXPECT_EQ(out[25].at("id"), 26) << "the id of a request with a number that underflows";
  EXPECT_EQ(out[26].at("status"), "converged") << "zeros written 0.0, 0e9 and -0.0 are zeros: " << out[26];
  EXPECT_EQ(out[27].at("joints"), out[29].at("joints")) << "problem_id 1e2 is problem 100: " << out[27];
  EXPECT_NE(out[27].at("joints"), out[1].at("joints")) << "problem 100 is not problem 0 (it was read): " << out[27];

  // a quaternion target: the answer reaches the pose by the reference FK
  ASSERT_EQ(out[11].at("status"), "converged") << out[11];
  Eigen::VectorXd joints(6);
  for (int j = 0; j < 6; ++j) joints[j] = out[11].at("joints")[static_cast<std::size_t>(j)].get<double>() * kDeg;
  EXPECT_POSE_NEAR(tool_pose(r, joints), T, 1e-3 * 1.001, 0.5 * kDeg * 1.001);
  // an unreachable target is an answer, not an error
  EXPECT_EQ(out[12].at("converged"), false);
  EXPECT_EQ(out[12].at("status"), "generation-cap");
}

// A request whose bytes are no UTF-8 is answered with the parser's reason, the bytes escaped (the reason echoed
// them: U+FFFD in the answer, and raw in the C interface's evoik_last_error).
TEST(ServeCli, ARequestThatIsNoUtf8IsAnsweredWithItsBytesEscaped) {
  Process p;
  const std::vector<json> out = serve({"{\"\x8c\x9e\": 1}", R"({"id":2,"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})"},
                                      {"--max-generations", "20"}, &p);
  EXPECT_EQ(p.code, 0) << p;
  ASSERT_EQ(out.size(), 3u) << p;
  EXPECT_EQ(out[1].at("error"), "stdin:1: expected a JSON object, found text that is not JSON (parse error at line 1, column 3: syntax "
                                "error while parsing object key - invalid string: ill-formed UTF-8 byte; last read: '\"\\x8c'; "
                                "expected string literal)")
      << out[1];
  EXPECT_EQ(out[2].at("id"), 2) << "the server goes on";
  // a NUL byte (UTF-16, a binary stream): named, as batch names it (it was "unexpected end of input" at column 1)
  const std::vector<json> nul = serve({std::string("{\0\0\0", 4), R"({"id":3,"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})"},
                                      {"--max-generations", "20"}, &p);
  ASSERT_EQ(nul.size(), 3u) << p;
  EXPECT_EQ(nul[1].at("error"), "stdin:1: expected a JSON object in UTF-8 (or ASCII) text, found a NUL byte at column 2 (UTF-16, or a "
                                "binary stream?)")
      << nul[1];
  EXPECT_EQ(nul[2].at("id"), 3) << "the server goes on";
}

// An id (or any value) of arrays nested deeper than 100 is a bad request: the server copied and wrote it
// recursively, and a line of 32700 arrays overflowed a stack of 1 MiB (a segfault); 100 deep is echoed.
TEST(ServeCli, ARequestNestedTooDeepIsAnsweredAndTheServerGoesOn) {
  const auto nested = [](int n) { return std::string(static_cast<std::size_t>(n), '[') + std::string(static_cast<std::size_t>(n), ']'); };
  const std::string target = R"("target":{"position":[-280,360,700],"zyx":[30,15,-60]})";
  TempDir dir("serve-deep");
  std::ofstream(dir / "in.jsonl") << "{\"id\":" << nested(32700) << "," << target << "}\n"
                                  << "{\"id\":" << nested(99) << "," << target << "}\n"
                                  << "{\"id\":3," << target << ",\"start\":" << nested(100) << "}\n";
  const Process p = run_evoik({"serve", "--robot", "puma560", "--threads", "1", "--max-generations", "20"}, {}, "ulimit -s 1024; ",
                              (dir / "in.jsonl").string());
  EXPECT_EQ(p.code, 0) << p.command << "\n" << p.err;
  const std::vector<std::string> lines = lines_of(p.out);
  ASSERT_EQ(lines.size(), 4u) << p.err;
  const json deep = json::parse(lines[1]), echoed = json::parse(lines[2]), start = json::parse(lines[3]);
  EXPECT_EQ(deep, json({{"error", "stdin:1: expected JSON nested at most 100 deep, found arrays or objects nested deeper"}}));
  EXPECT_EQ(echoed.at("id").dump(), nested(99)) << "100 deep with the request's object";
  EXPECT_TRUE(echoed.contains("joints"));
  EXPECT_EQ(start.at("error"), "stdin:3: expected JSON nested at most 100 deep, found arrays or objects nested deeper");
}

TEST(ServeCli, SeveralSolutionsPositionOnlyAndBadFlags) {
  const std::vector<json> many =
      serve({R"({"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})"}, {"--solutions", "4", "--order", "manipulability"});
  ASSERT_EQ(many.size(), 2u);
  EXPECT_EQ(many[1].at("solutions").size(), 4u) << many[1];
  EXPECT_EQ(many[1].at("solutions")[0].at("joints"), many[1].at("joints"));
  const std::vector<json> position = serve({R"({"target":{"position":[-280,360,700]}})"}, {"--orientation", "none"});
  ASSERT_EQ(position.size(), 2u);
  EXPECT_EQ(position[1].at("status"), "converged") << position[1];
  Process p;
  EXPECT_TRUE(serve({"{}"}, {"--tol-pos", "-1"}, &p).empty());
  EXPECT_EQ(p.code, 2) << p;
  EXPECT_NE(p.err.find("tol-pos"), std::string::npos) << p;
}

// A request's "options" are solver flags for it alone: its answer is solve's with the server's flags and these,
// the next request without them gets the server's, and what the backend was made with is refused by name.
TEST(ServeCli, ARequestsOptionsAreItsFlagsForItAlone) {
  const std::string target = R"("target":{"position":[-280,360,700],"zyx":[30,15,-60]})";
  const auto request = [&](const std::string& options) { return "{" + target + (options.empty() ? "" : ",\"options\":" + options) + "}"; };
  std::vector<std::string> requests = {
      request(""),
      request(R"({"tol-pos":0.001,"tol-ori":0.001})"),
      request(""),
      request(R"({"solutions":3,"order":"nearest","solution-generations":20})"),
      request(R"({"max-generations":1,"tol-pos":0.0001})"),
      request(R"({"tol-pos":0.001,"tol-ori":0.001})"),
      request(R"({"seed":3})"),
      request(R"({"population":8})"),
      request(R"({"tol-pos":-1})"),
      request(R"({"tol-pos":"0.1"})"),
      request(R"({"order":"nearest"})"),
      request("5"),
      request(R"({"start":[0,0,0,0,0,0]})"),
  };
  // past the cache of 64 kinds: each its own tolerance, and a cap of 1 or 2 generations that tells a request
  // answered with stale options (the answer takes 3)
  const std::size_t first_many = requests.size();
  for (int i = 0; i < 70; ++i)
    requests.push_back(request("{\"tol-pos\":" + std::to_string(0.5 + 0.001 * i) + ",\"max-generations\":" + std::to_string(1 + i % 2) + "}"));
  requests.push_back(request(R"({"tol-pos":0.001,"tol-ori":0.001})"));  // a kind parsed before the cache was emptied
  requests.push_back(request(""));
  Process p;
  const std::vector<json> out = serve(requests, {"--max-generations", "200"}, &p);
  EXPECT_EQ(p.code, 0) << p;
  ASSERT_EQ(out.size(), requests.size() + 1) << p;
  const std::string base = solve_joints({"--target=-280,360,700,30,15,-60", "--max-generations", "200"});
  const std::string fine =
      solve_joints({"--target=-280,360,700,30,15,-60", "--max-generations", "200", "--tol-pos", "0.001", "--tol-ori", "0.001"});
  ASSERT_NE(base, fine) << "the tolerances must change the answer for this test to tell";
  EXPECT_EQ(out[1].at("joints").dump(), base);
  EXPECT_EQ(out[2].at("joints").dump(), fine) << out[2];
  EXPECT_LE(out[2].at("position_error_mm").get<double>(), 0.001);
  EXPECT_EQ(out[3].at("joints").dump(), base) << "the next request without options gets the server's";
  EXPECT_EQ(out[6].at("joints").dump(), fine) << "the same options again (parsed once)";
  {
    const Process many = run_evoik({"solve", "--robot", "puma560", "--threads", "1", "--json", "--target=-280,360,700,30,15,-60",
                                    "--max-generations", "200", "--solutions", "3", "--order", "nearest", "--solution-generations", "20"});
    ASSERT_EQ(many.code, 0) << many;
    EXPECT_EQ(out[4].at("solutions").dump(), json::parse(many.out).at("solutions").dump());
  }
  EXPECT_EQ(out[5].at("generations"), 1);
  EXPECT_EQ(out[5].at("status"), "generation-cap");
  const std::vector<std::pair<std::size_t, std::string>> errors = {
      {7, "stdin:7: options: expected one of tol-pos, tol-ori, weight-pos, weight-ori, max-generations, stall, time-limit-ms, "
          "solutions, solution-generations, solution-separation, order, nearest, found key 'seed' (--seed is the server's, given "
          "when it starts)"},
      {8, "stdin:8: options: expected one of "},
      {9, "stdin:9: options: tol-pos: expected a finite value > 0 (mm), found -1"},
      {10, "stdin:10: options: tol-pos: expected a number, found a string"},
      {11, "stdin:11: options: order: applies to solutions 2 or more"},  // (a request key: named so, without dashes)
      {12, "stdin:12: options: expected an object of flags, found a number"},
      {13, "stdin:13: options: expected one of "},
  };
  expect_errors(out, errors);
  EXPECT_NE(out[8].at("error").get<std::string>().find("'population' (--population is the server's"), std::string::npos) << out[8];
  EXPECT_NE(out[13].at("error").get<std::string>().find("(start is a key of the request itself)"), std::string::npos) << out[13];
  ASSERT_EQ(out[1].at("generations"), 3) << "the answer the caps below cut short";
  for (std::size_t i = first_many; i < first_many + 70; ++i) {
    const int cap = 1 + static_cast<int>(i - first_many) % 2;
    EXPECT_EQ(out[i + 1].at("generations"), cap) << out[i + 1];
    EXPECT_EQ(out[i + 1].at("status"), "generation-cap") << out[i + 1];
  }
  EXPECT_EQ(out[out.size() - 2].at("joints").dump(), fine) << "a kind parsed again after the cache was emptied";
  EXPECT_EQ(out.back().at("joints").dump(), base) << "the server's options after the cache was emptied";

  // a tolerance finer than a float backend resolves: this request's error, and the server goes on
  const std::vector<json> in_float = serve({request(R"({"tol-pos":0.00001})"), request("")}, {"--precision", "float"}, &p);
  ASSERT_EQ(in_float.size(), 3u) << p;
  ASSERT_TRUE(in_float[1].contains("error")) << in_float[1];
  EXPECT_NE(in_float[1].at("error").get<std::string>().find("--precision double"), std::string::npos) << in_float[1];
  EXPECT_EQ(in_float[2].at("status"), "converged") << in_float[2];
  // a flag that does not apply with the server's: named
  const std::vector<json> none = serve({R"({"target":{"position":[-280,360,700]},"options":{"tol-ori":1}})"}, {"--orientation", "none"}, &p);
  ASSERT_EQ(none.size(), 2u) << p;
  EXPECT_EQ(none[1].value("error", ""), "stdin:1: options: tol-ori: does not apply with --orientation none (position only)") << none[1];
  // and its ready line does not offer them (it listed tol-ori and weight-ori: a review)
  EXPECT_EQ(none[0].at("request_options").dump(),
            R"(["tol-pos","weight-pos","max-generations","stall","time-limit-ms","solutions",)"
            R"("solution-generations","solution-separation","order","nearest"])");
  // a server's --nearest is its order: a request may ask for one solution or another order (both were refused: a review)
  const std::vector<json> near = serve({request(R"({"solutions":1})"), request(R"({"order":"found"})"), request("")},
                                       {"--solutions", "4", "--nearest", "--max-generations", "200"}, &p);
  ASSERT_EQ(near.size(), 4u) << p;
  EXPECT_EQ(near[1].at("joints").dump(), base) << near[1];
  EXPECT_FALSE(near[1].contains("solutions")) << near[1];
  EXPECT_EQ(near[2].at("solutions").size(), 4u) << near[2];
  EXPECT_EQ(near[3].at("solutions").size(), 4u) << near[3];
  EXPECT_FALSE(near[2].contains("error")) << near[2];
}

/// A child process with pipes to its standard input and output.
struct Child {
  pid_t pid = -1;
  int in = -1, out = -1;
  std::string buffer;
  /// The next line of its output, or "" after `seconds` without one.
  std::string line(int seconds = 30) {
    for (;;) {
      const auto nl = buffer.find('\n');
      if (nl != std::string::npos) {
        std::string l = buffer.substr(0, nl);
        buffer.erase(0, nl + 1);
        return l;
      }
      pollfd fd{out, POLLIN, 0};
      if (::poll(&fd, 1, seconds * 1000) <= 0) return "";
      char chunk[4096];
      const ssize_t n = ::read(out, chunk, sizeof chunk);
      if (n <= 0) return "";
      buffer.append(chunk, static_cast<std::size_t>(n));
    }
  }
  void send(const std::string& text) const { ASSERT_EQ(::write(in, text.data(), text.size()), static_cast<ssize_t>(text.size())); }
};

Child spawn(const std::vector<std::string>& args) {
  int to[2], from[2];
  EXPECT_EQ(::pipe(to), 0);
  EXPECT_EQ(::pipe(from), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, to[0], 0);
  posix_spawn_file_actions_adddup2(&actions, from[1], 1);
  for (int fd : {to[0], to[1], from[0], from[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<std::string> all = {EVOIK_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  Child c;
  EXPECT_EQ(posix_spawn(&c.pid, EVOIK_CLI, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(to[0]);
  ::close(from[1]);
  c.in = to[1];
  c.out = from[0];
  return c;
}

int finish(Child& c) {
  ::close(c.in);
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  ::close(c.out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Request, answer, request, answer through two pipes: each answer comes
// before the next request is written (a planner's loop), then the end of the
// input ends the server with exit 0.
void request_by_request(const std::vector<std::string>& flags) {
  std::vector<std::string> args = {"serve", "--robot", "ur5"};
  args.insert(args.end(), flags.begin(), flags.end());
  Child c = spawn(args);
  const std::string ready = c.line();
  ASSERT_FALSE(ready.empty()) << "no ready line";
  EXPECT_EQ(json::parse(ready).at("ready"), true);
  const RobotModel ur5 = load_catalog_robot("ur5");
  std::mt19937_64 rng(3);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Isometry3d T = tool_pose(ur5, test::random_joints(ur5, rng));
    const Eigen::Vector3d p = T.translation(), zyx = zyx_from_rotation(T.linear()) / kDeg;
    std::ostringstream request;
    request << std::setprecision(17) << R"({"id":)" << i << R"(,"target":{"position":[)" << p.x() << "," << p.y() << "," << p.z()
            << R"(],"zyx":[)" << zyx.x() << "," << zyx.y() << "," << zyx.z() << "]}}\n";
    c.send(request.str());
    const std::string answer = c.line();
    ASSERT_FALSE(answer.empty()) << "no answer to request " << i << " before the next one";
    const json a = json::parse(answer);
    EXPECT_EQ(a.at("id"), i);
    ASSERT_EQ(a.at("status"), "converged") << a;
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = a.at("joints")[static_cast<std::size_t>(j)].get<double>() * kDeg;
    EXPECT_POSE_NEAR(tool_pose(ur5, q), T, 1e-3 * 1.001, 0.5 * kDeg * 1.001) << "request " << i;
  }
  EXPECT_EQ(finish(c), 0);
}

TEST(ServeCli, RequestByRequestThroughPipes) { request_by_request({"--threads", "1"}); }

// A request longer than the limit is answered at the character past it, not
// at its end: a line without one (serve < /dev/zero) had no answer ever (a
// hostile-input review); then the rest of it is skipped, and the next request
// answered.
TEST(ServeCli, ALineTooLongIsAnsweredBeforeItEnds) {
  Child c = spawn({"serve", "--robot", "puma560"});
  ASSERT_FALSE(c.line().empty()) << "no ready line";
  c.send(std::string(70000, ' '));
  EXPECT_EQ(c.line(10), R"({"error":"stdin:1: expected a request of at most 65536 characters, found a longer one"})")
      << "an answer before the line ends";
  c.send(std::string(70000, 'x') + "\n" + R"({"id":2,"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})" + "\n");
  const json a = json::parse(c.line());
  EXPECT_EQ(a.at("id"), 2) << a;
  EXPECT_EQ(a.at("status"), "converged") << a;
  EXPECT_EQ(finish(c), 0);
}

#if EVOIK_HAS_OPENCL
TEST(ServeCli, RequestByRequestOnOpenCl) {
  EVOIK_NEED_OPENCL();
  request_by_request({"--backend", "opencl"});
}
#endif

#if EVOIK_HAS_OPENCL
// A request the solver refuses (a float backend's tolerance too fine that far
// out, on a robot without a reach bound) is answered with its error, and the
// server goes on; it once stopped the server (exit 2) with no answer.
TEST(ServeCli, ARequestTheSolverRefusesIsAnsweredAndTheServerGoesOn) {
  EVOIK_NEED_OPENCL();
  TempDir dir("serve-float");
  test::write_file(dir / "lin.yaml", test::kRailRobot, {});
  test::write_file(dir / "in.jsonl", R"({"id":"near","target":{"position":[0.5,0,0.5]}})",
             {R"({"id":"far","target":{"position":[0.5,0,8000]}})", R"({"id":"after","target":{"position":[0,0.5,0.3]}})"});
  const Process r = run_evoik({"serve", "--robot", (dir / "lin.yaml").string(), "--orientation", "none", "--backend", "opencl", "--tol-pos",
                               "0.01"},
                              {}, "", (dir / "in.jsonl").string());
  EXPECT_EQ(r.code, 0) << r;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u) << r;
  const json near = json::parse(lines[1]), far = json::parse(lines[2]), after = json::parse(lines[3]);
  EXPECT_EQ(near.at("id"), "near");
  EXPECT_EQ(near.at("converged"), true) << lines[1];
  EXPECT_EQ(far.at("id"), "far");
  EXPECT_NE(far.at("error").get<std::string>().find("stdin:2: --tol-pos: 0.01 mm is finer than a float backend resolves on lin"),
            std::string::npos)
      << lines[2];
  EXPECT_EQ(after.at("id"), "after");
  EXPECT_EQ(after.at("converged"), true) << lines[3];
}

#endif

// A client that goes away: the server stops with exit 2 and a message, no signal.
TEST(ServeCli, ClosedOutputStopsTheServer) {
  Child c = spawn({"serve", "--robot", "puma560", "--threads", "1"});
  ASSERT_FALSE(c.line().empty());
  ::close(c.out);
  c.send(R"({"target":{"position":[-280,360,700],"zyx":[30,15,-60]}})"
         "\n");
  ::close(c.in);
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

// A standard input whose read fails (here /proc/self/mem, the shell's memory after the exec: EIO; a hung-up
// terminal, a reset socket alike) is no end of the input: exit 2 and the message (it answered what it had and
// exited 0, silent; a review)
TEST(ServeCli, AReadThatFailsIsAnErrorNotTheEndOfTheInput) {
  const Process p = run_evoik({"serve", "--robot", "puma560", "--threads", "1"}, {}, "", "/proc/self/mem");
  EXPECT_EQ(p.code, 2) << p;
  EXPECT_NE(p.err.find("evoik: stdin: read failed after line 0"), std::string::npos) << p;
}

}  // namespace
}  // namespace evoik
