// evoik serve --robot R [--start q1,...] [solver flags]
//
// A solver that stays up: JSON requests on standard input, one per line, each
// answered by one JSON line on standard output, flushed at once, so that a
// program in any language (a Python planner, a ROS node) can drive evoik
// through two pipes and pay for the robot, the backend and the OpenCL kernel
// build once. The first line out says the server is ready:
//   {"ready":true,"robot":...,"dof":n,"units":{...},"joint_units":...,"backend":...}
// A request: {"id":ANY,"target":{"position":[x,y,z],"zyx":[a,b,c]},"start":[q1,...,qn],"problem_id":K,
//             "options":{"tol-pos":0.01,...}}
// with the rotation as "zyx" (the robot's angle unit, ZYX), "quaternion_xyzw"
// or "quaternion_wxyz" (a unit quaternion), none with --orientation none;
// robot units throughout; "id", "start" and "problem_id" optional (start:
// else --start, else home; problem_id, the id that keys the random numbers,
// else 0; options, solver flags for this request alone, on top of the
// server's: those the host loop reads, request_option_keys). The answer: {"id":...,"converged":...,"status":...,
// "generations":...,"joints":[...],"position_error_mm":...,
// "orientation_error_deg":...,["solutions":[...],]"time_us":...}, the fields
// of `solve --json`: a request gets the answer `evoik solve` gives with the
// same flags and --problem-id. A bad request is answered
// {"id":...,"error":"stdin:LINE: expected ..., found ..."} and the server goes
// on. Exit 0 at the end of the input; 2 for bad flags, or when standard
// output is closed.

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <csignal>
#include <iostream>
#include <algorithm>
#include <limits>
#include <set>

#include "serve_command.hpp"
#include "csv_rows.hpp"
#include "evoik/errors.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/detail/decimal.hpp"

namespace evoik::cli {

namespace {

using json = nlohmann::json;

/// ": " before a message, nothing before an element's "[i]: ...".
std::string why_sep(const std::string& why) { return why.rfind("[", 0) == 0 ? "" : ": "; }

/// What is wrong with `v` as an array of `n` numbers ("expected an array of
/// 3 numbers, found 2 values", "[2]: expected a number, found a string");
/// empty if nothing. (JSON has no NaN or infinity; a number too large for a
/// double is a parse error.)
std::string numbers_problem(const json& v, std::size_t n, std::vector<double>& out) {
  if (!v.is_array() || v.size() != n)
    return "expected an array of " + std::to_string(n) + " numbers, found " +
           (v.is_array() ? std::to_string(v.size()) + (v.size() == 1 ? " value" : " values") : a_json_type(v));
  out.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!v[i].is_number()) return "[" + std::to_string(i) + "]: expected a number, found " + a_json_type(v[i]);
    out.push_back(v[i].get<double>());
  }
  return {};
}

/// request_option_keys' names, in order; with Orientation::None, less the
/// orientation's (refused there, as their flags are).
std::vector<std::string> request_option_names(Orientation orientation = Orientation::Full) {
  std::vector<std::string> names;
  for (const OptionKey& k : request_option_keys())
    if (orientation != Orientation::None || (k.name != std::string("tol-ori") && k.name != std::string("weight-ori")))
      names.push_back(k.name);
  return names;
}

/// A target object {"position":[x,y,z], one of "zyx", "quaternion_xyzw",
/// "quaternion_wxyz"} (robot units) into T; what is wrong with it, else empty.
std::string parse_target(const RobotModel& robot, const SolverOptions& options, const json& t, Eigen::Isometry3d& T) {
  if (!t.is_object()) return "expected an object {\"position\":[x,y,z],\"zyx\":[a,b,c]}, found " + a_json_type(t);
  static const std::set<std::string> rotations = {"zyx", "quaternion_xyzw", "quaternion_wxyz"};
  std::string rotation;
  for (const auto& [key, value] : t.items()) {
    if (key == "position") continue;
    if (!rotations.count(key))
      return "expected the keys position and one of zyx, quaternion_xyzw, quaternion_wxyz, found " + quote_value(key);
    if (!rotation.empty()) return "expected one rotation, found " + rotation + " and " + key;
    rotation = key;
  }
  if (!t.contains("position")) return "expected a position, found none";
  std::vector<double> v, r;
  if (const std::string why = numbers_problem(t["position"], 3, v); !why.empty()) return "position" + why_sep(why) + why;
  PoseColumns columns;
  if (rotation.empty()) {  // position only: the rotation is not used
    if (options.orientation != Orientation::None) return "expected a rotation (zyx, quaternion_xyzw or quaternion_wxyz), found none";
  } else {
    columns.rotation = rotation == "zyx" ? Rotation::Zyx : rotation == "quaternion_xyzw" ? Rotation::QuatXyzw : Rotation::QuatWxyz;
    if (const std::string why = numbers_problem(t[rotation], rotation == "zyx" ? 3 : 4, r); !why.empty()) return rotation + why_sep(why) + why;
    v.insert(v.end(), r.begin(), r.end());
  }
  return pose_from_values(robot, v, T, columns);
}

class ServeCommand : public Command {
 public:
  explicit ServeCommand(CLI::App& app)
      : Command(app.add_subcommand("serve", "A solver that stays up: JSON requests on standard input, one per line, each answered by "
                                            "one JSON line on standard output at once. Exit 0 at the end of the input; 2: bad flags, a standard input that "
                                            "is not open or is a folder, or "
                                            "standard output cannot be written; 3: no usable OpenCL device")) {
    sub_->footer("A request: {\"id\":ANY,\"target\":{\"position\":[x,y,z],\"zyx\":[a,b,c]},\"start\":[q1,...,qn],"
                 "\"problem_id\":K,\"options\":{\"tol-pos\":0.01}}, the rotation as zyx, quaternion_xyzw or quaternion_wxyz (none "
                 "with --orientation none), robot units; all but target optional; options: solver flags for this request alone, "
                 "named without their dashes (" + [] {
                   std::string keys;
                   for (const std::string& k : request_option_names()) keys += (keys.empty() ? "" : ", ") + k;
                   return keys;
                 }() + "). The answer has solve --json's fields and time_us, or \"error\":\"stdin:LINE: ...\" (README: Serving "
                 "requests).");
    sub_->add_option("--robot", robot_, "Catalog name or robot file")->required();
    sub_->add_option("--start", start_, "Start joints q1,...,qn in the robot's units for requests without their own (default: home)");
    flags_.add_to(sub_);
  }

  int run() override {
    const RobotModel robot = load_robot_noted(robot_);
    SolverOptions options = flags_.options();
    const Eigen::VectorXd default_start = start_.empty() ? robot.home() : parse_joints(robot, "--start", start_, flags_.ignore_limits);
    std::string note;
    auto backend = make_backend(flags_, &note, &options);
    if (!note.empty()) std::cerr << note << "\n";
    Solver solver(robot, options, std::move(backend));
    std::signal(SIGPIPE, SIG_IGN);  // a client that goes away is a write error, not a signal
    struct stat in {};
    if (::fstat(STDIN_FILENO, &in) != 0) throw InputError(std::string("stdin: cannot be read: ") + std::strerror(errno));
    if (S_ISDIR(in.st_mode)) throw InputError("stdin: expected requests, found a folder");
    if (!say({{"ready", true},
              {"robot", robot.name()},
              {"dof", robot.dof()},
              {"units", units_json(robot)},
              {"joint_units", joint_units(robot)},
              {"backend", solver.backend().description()},
              {"method", to_string(options.method)},
              {"population", solver.options().population},
              {"parents", solver.options().parents},
              {"orientation", to_string(options.orientation)},
              {"request_options", request_option_names(options.orientation)}}))  // the flags a request's "options" may give
      return closed(0);
    const SolverOptions made = solver.options();
    Server server{robot, solver, flags_, made, default_start, {}, nullptr};
    std::string line;
    bool too_long = false, rest_unread = false;
    std::uint64_t number = 0, answered = 0;
    while (read_line(std::cin, line, too_long, false, &rest_unread)) {
      ++number;
      const std::string at = "stdin:" + std::to_string(number) + ": ";
      if (too_long) {
        // answered at its kMaxLine + 1st character, then skipped to its end (a line without one had no answer)
        if (!say({{"error", at + "expected a request of at most " + std::to_string(kMaxLine) + " characters, found a longer one"}}))
          return closed(answered);
        ++answered;
        if (rest_unread) std::cin.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        continue;
      }
      if (trim(line).empty()) continue;
      if (!say(serve_answer(server, line, at))) return closed(answered);
      ++answered;
    }
    if (std::cin.bad()) throw InputError("stdin: read failed after line " + std::to_string(number));
    return 0;
  }

 private:
  /// One response line, flushed; false where it could not be written.
  static bool say(const json& j) {
    errno = 0;
    std::cout << j.dump(-1, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
    return static_cast<bool>(std::cout);
  }

  static int closed(std::uint64_t answered) {
    std::cerr << "evoik: serve: cannot write standard output" << (errno ? std::string(": ") + std::strerror(errno) : std::string())
              << " (after " << answered << " answers)\n";
    return 2;
  }

  std::string robot_, start_;
  SolverFlags flags_;
};

}  // namespace

/// Whether v is or holds a null.
bool holds_null(const json& v) {
  if (v.is_null()) return true;
  if (v.is_structured())
    for (const auto& x : v)
      if (holds_null(x)) return true;
  return false;
}

/// The "id" of a request that did not parse because of a number no double
/// holds (1e400, 1e-400): the line parsed again (through parse_json_object,
/// with its depth guard) with every number outside strings that a double does
/// not hold read as null, so that the error answer carries the id a client
/// matches it by; none where the id holds a null (such a number, maybe), or
/// the line fails otherwise.
json id_past_overflows(const std::string& line) {
  std::string safe;
  safe.reserve(line.size());
  bool in_string = false;
  for (std::size_t i = 0; i < line.size();) {
    const char c = line[i];
    if (in_string) {
      safe += c;
      if (c == '\\' && i + 1 < line.size()) safe += line[++i];
      else if (c == '"') in_string = false;
      ++i;
    } else if (c == '"') {
      in_string = true;
      safe += c;
      ++i;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t end = i + 1;
      while (end < line.size() && std::strchr("0123456789.eE+-", line[end])) ++end;
      const std::string number = line.substr(i, end - i);
      const detail::DecimalStatus read = detail::read_decimal(number).status;
      safe += read == detail::DecimalStatus::Overflow || read == detail::DecimalStatus::Underflow ? "null" : number;
      i = end;
    } else {
      safe += c;
      ++i;
    }
  }
  json request;
  if (!parse_json_object(safe, request).empty() || !request.contains("id") || holds_null(request["id"])) return json();
  return request["id"];
}

const std::vector<OptionKey>& request_option_keys() {
  static const std::vector<OptionKey> keys = {
      {"tol-pos", OptionKind::Number},         {"tol-ori", OptionKind::Number},
      {"weight-pos", OptionKind::Number},      {"weight-ori", OptionKind::Number},
      {"max-generations", OptionKind::Number}, {"stall", OptionKind::Number},
      {"time-limit-ms", OptionKind::Number},   {"solutions", OptionKind::Number},
      {"solution-generations", OptionKind::Number}, {"solution-separation", OptionKind::Number},
      {"order", OptionKind::Text},             {"nearest", OptionKind::Flag},
  };
  return keys;
}

namespace {

/// A message about a request's flag names it as the request does: "tol-pos: ...", not "--tol-pos: ...".
std::string as_request_key(const std::string& message) { return as_option_keys(message, request_option_keys()); }

/// The solver options of a request's "options" object: the server's flags
/// and these, as the CLI parses them (InputError "options: ...").
SolverOptions request_options(const Server& server, const json& j) {
  SolverFlags flags = server.flags;
  if (flags.nearest) {  // the server's --nearest as the order it is, so that a request may give another order or count
    flags.nearest = false;
    flags.order = "nearest";
  }
  CLI::App app;
  flags.add_to(&app);
  std::vector<std::string> args = option_arguments(j, request_option_keys(), "options", [&app](const std::string& key) -> std::string {
    if (key == "start" || key == "problem_id" || key == "id" || key == "target") return " (" + key + " is a key of the request itself)";
    if (app.get_option_no_throw("--" + key)) return " (--" + key + " is the server's, given when it starts)";
    return "";
  });
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw InputError("options: " + as_request_key(one_line(e.what())));  // CLI11 quotes values as they were typed
  }
  SolverOptions o;
  try {
    o = flags.options();
  } catch (const InputError& e) {
    throw InputError("options: " + as_request_key(e.what()));
  }
  o.precision = server.options.precision;  // (--backend auto's choice: the backend made says)
  return o;
}

/// The most requests' "options" objects a server keeps parsed.
constexpr std::size_t kMaxParsedOptions = 64;

/// The solver holds `want` (nullptr: the server's options) for the next
/// solve; what is wrong with them for this solver, else empty.
std::string hold(Server& server, const SolverOptions* want) {
  if (want == server.active) return {};
  try {
    server.solver.set_options(want ? *want : server.options);
  } catch (const InputError& e) {
    return "options: " + as_request_key(flag_message(e.what()));
  }
  server.active = want;
  return {};
}

}  // namespace

json serve_answer(Server& server, const std::string& line, const std::string& at) {
  const RobotModel& robot = server.robot;
  json request;
  const std::string bad = parse_json_object(line, request);
  json out = json::object();
  if (request.is_object() && request.contains("id")) out["id"] = request["id"];
  else if (!bad.empty() && bad.rfind("expected numbers a double holds", 0) == 0)
    if (json id = id_past_overflows(line); !id.is_null()) out["id"] = std::move(id);
  if (!bad.empty()) {
    out["error"] = at + bad;
    return out;
  }
  const auto fail = [&](const std::string& what) {
    out["error"] = at + what;
    return out;
  };
  for (const auto& [key, value] : request.items())
    if (key != "id" && key != "target" && key != "start" && key != "problem_id" && key != "options")
      return fail("expected the keys id, target, start, problem_id and options, found " + quote_value(key));
  if (!request.contains("target")) return fail("expected a target, found none");
  Eigen::Isometry3d target;
  if (const std::string why = parse_target(robot, server.options, request["target"], target); !why.empty()) return fail("target: " + why);
  Eigen::VectorXd start = server.default_start;
  if (request.contains("start")) {
    std::vector<double> v;
    if (const std::string why = numbers_problem(request["start"], static_cast<std::size_t>(robot.dof()), v); !why.empty())
      return fail("start" + why_sep(why) + why);
    if (const std::string why = joints_from_values(robot, v, server.flags.ignore_limits, start); !why.empty()) return fail("start: " + why);
  }
  std::uint32_t problem_id = 0;  // as evoik solve's --problem-id
  if (request.contains("problem_id")) {
    const json& v = request["problem_id"];
    // an integral float too (1e2, 100.0: as Python's json writes a float, and as "options" read their integers)
    const double x = v.is_number() ? v.get<double>() : -1.0;
    const bool whole = v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() == 0) ||  // (-0 is 0)
                       (v.is_number_float() && x >= 0 && std::floor(x) == x);
    if (!whole || x > static_cast<double>(kMaxProblemId))
      return fail("problem_id: expected an integer from 0 to " + std::to_string(kMaxProblemId) + ", found " +
                  (v.is_number() ? quote_value(v.dump()) : a_json_type(v)));
    problem_id = v.is_number_float() ? static_cast<std::uint32_t>(x) : static_cast<std::uint32_t>(v.get<std::uint64_t>());
  }
  // the request's own flags, parsed once per kind of "options" object; the server's where it has none
  const SolverOptions* want = nullptr;
  if (request.contains("options")) {
    const std::string text = request["options"].dump();
    auto it = server.parsed.find(text);
    if (it == server.parsed.end()) {
      SolverOptions o;
      try {
        o = request_options(server, request["options"]);
      } catch (const InputError& e) {
        return fail(e.what());
      }
      if (server.parsed.size() >= kMaxParsedOptions) {
        if (const std::string why = hold(server, nullptr); !why.empty()) return fail(why);  // (the server's options held)
        server.parsed.clear();
      }
      it = server.parsed.emplace(text, o).first;
      if (const std::string why = hold(server, &it->second); !why.empty()) {
        server.parsed.erase(it);
        return fail(why);
      }
    }
    want = &it->second;
  }
  if (const std::string why = hold(server, want); !why.empty()) return fail(why);
  const SolverOptions& options = want ? *want : server.options;
  const auto t0 = std::chrono::steady_clock::now();
  Result res;
  try {
    res = server.solver.solve(target, start, problem_id);
  } catch (const InputError& e) {  // what the solver refuses for this request alone (a float backend's tolerance this far out)
    return fail(flag_message(e.what()));
  } catch (const std::bad_alloc&) {  // (this request's memory is freed: the server goes on, as after any bad request)
    return fail("out of memory: the system refused an allocation for this request (ask for fewer solutions)");
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  out.update(result_json(robot, res, options.solutions > 1));
  out["time_us"] = us;
  return out;
}

std::unique_ptr<Command> make_serve_command(CLI::App& app) { return std::make_unique<ServeCommand>(app); }

}  // namespace evoik::cli
