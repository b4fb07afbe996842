// evoik command-line tool. Exit codes: 0 success/converged, 1 not converged,
// 2 bad input, 3 no usable compute device.
#include <CLI/CLI.hpp>
#include "evoik/version.hpp"
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <iomanip>
#include <iostream>
#include <regex>
#include <sstream>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "evoik/threads_backend.hpp"
#include "cli_common.hpp"
#include "output_file.hpp"

using evoik::InputError;
using json = nlohmann::json;

/// CLI11's count messages in evoik's words ("--flag: expected ..., found
/// ..."); its others as they are (the validators' are evoik's already).
static std::string mismatch_text(const CLI::ParseError& e) {
  const std::string what = e.what();
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) == nullptr) return what;
  static const std::regex at_most(R"(^(.+): At Most 1 required but received ([0-9]+)$)");
  static const std::regex missing(R"(^(.+): 1 required ([A-Z]+)(:\{([^}]*)\})? missing$)");
  std::smatch m;
  if (std::regex_match(what, m, at_most)) return m[1].str() + ": expected once, found " + m[2].str() + " times";
  if (std::regex_match(what, m, missing)) {
    const std::string type = m[2].str();
    std::string a = type == "FLOAT" ? "a number" : type == "INT" || type == "UINT" ? "an integer" : "a value";
    if (m[4].matched) {  // one_of's {a,b,c}: "a, b or c"
      std::vector<std::string> names;
      std::istringstream list(m[4].str());
      for (std::string name; std::getline(list, name, ',');) names.push_back(name);
      a = evoik::cli::spoken_list(names);
    }
    return m[1].str() + ": expected " + a + " after it, found none";
  }
  return what;
}

int main(int argc, char** argv) {
  using namespace evoik;
  using namespace evoik::cli;
  // a reader that goes away (`evoik ... | head -1`) is a write that fails
  // (EPIPE), reported with exit 2 and the output's temporary removed, not a
  // signal that kills the process half way
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"evoik: parallel evolutionary inverse kinematics for any serial manipulator"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("evoik ") + EVOIK_VERSION_STRING);

  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(make_robots_command(app));
  commands.push_back(make_fk_command(app));
  commands.push_back(make_solve_command(app));
  for (auto& c : make_extra_commands(app)) commands.push_back(std::move(c));

  // --help and --version print on standard output: exit 2 where that fails, as every command does (it was 0)
  const auto print = [&app](const CLI::Error& e) {
    errno = 0;  // (a failed write sets it)
    const int code = app.exit(e);
    std::cout.flush();
    if (std::cout) return code;
    std::cerr << "evoik: " << write_failed("standard output") << "\n";
    return 2;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return print(e);
  } catch (const CLI::CallForAllHelp& e) {
    return print(e);
  } catch (const CLI::CallForVersion& e) {
    return print(e);
  } catch (const CLI::ParseError& e) {
    if (!app.get_subcommands().empty()) {  // one line: CLI11 quotes a value as it was typed, control characters too
      // Arguments the subcommand does not take are the mistake to name, in
      // the order given (CLI11 lists them backwards), each quoted, and before
      // a required option that is missing or one that another needs: CLI11
      // checks those first, so `evoik solve --robto puma560` said "--robot is
      // required". (remaining() also lists the "--" that ends the options.)
      const CLI::App* sub = app.get_subcommands().front();
      std::vector<std::string> extras = sub->remaining();
      if (const auto dashes = std::find(extras.begin(), extras.end(), "--"); dashes != extras.end()) extras.erase(dashes);
      if ((dynamic_cast<const CLI::RequiredError*>(&e) != nullptr || dynamic_cast<const CLI::RequiresError*>(&e) != nullptr ||
           dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) &&
          !extras.empty()) {
        std::string given;
        for (const std::string& x : extras) given += (given.empty() ? "" : " ") + quote_value(x);
        std::cerr << "evoik: " << sub->get_name() << " does not take " << given << " (evoik " << sub->get_name()
                  << " --help lists what it takes)\n";
        return 2;
      }
      std::string said = mismatch_text(e);
      // robots takes its robot as its first argument or as --robot, one option to CLI11 ("--robot" typed once was
      // told it came twice)
      if (sub->get_name() == "robots" && said.rfind("--robot: expected once", 0) == 0)
        said = "robots: expected one robot, as its first argument or as --robot, found " + std::to_string(sub->get_option("--robot")->count());
      std::cerr << "evoik: " << one_line(said) << "\n";
      return 2;
    }
    // no subcommand parsed ("A subcommand is required"): what was there instead
    std::string names;
    const auto subs = app.get_subcommands([](const CLI::App*) { return true; });
    for (size_t i = 0; i < subs.size(); ++i) names += (i == 0 ? "" : i + 1 == subs.size() ? " or " : ", ") + subs[i]->get_name();
    const std::string first = argc > 1 ? argv[1] : "";
    std::cerr << "evoik: expected a subcommand (" << names << "; evoik --help says what each does), found "
              << (argc < 2 ? std::string("none") : "'" + printable(first) + "'" + (first.rfind('-', 0) == 0 ? ", an option evoik does not take" : ""))
              << "\n";
    return 2;
  }
  try {
    for (auto& c : commands) {
      if (!c->parsed()) continue;
      const int code = c->run();
      // what went to standard output (a summary, --json) got there; exit 2
      // says so already where a command reported a failure of its own
      errno = 0;
      std::cout.flush();
      if (!std::cout && code != 2) {
        std::cerr << "evoik: " << write_failed("standard output") << "\n";
        return 2;
      }
      return code;
    }
    return 2;
  } catch (const InputError& e) {  // (a solver option the library names, as its flag)
    // one line whatever a message quotes as given (a file name with a line break in it)
    std::cerr << "evoik: " << one_line(flag_message(e.what())) << "\n";
    return 2;
  } catch (const DeviceError& e) {
    // one line, but for a kernel build's log: the compiler's lines as it wrote them, indented (one_line made the
    // whole log one line of \x0a: a review)
    std::cerr << "evoik: " << one_line(e.head()) << (e.log().empty() ? "\n" : "; build log:\n");
    std::istringstream log(e.log());
    for (std::string line; std::getline(log, line);) std::cerr << "  " << one_line(line) << "\n";
    return 3;
  } catch (const std::bad_alloc&) {  // (a request too large for the memory given, not a bug: --chunk 16777216 under ulimit -v)
    std::cerr << "evoik: out of memory: the system refused an allocation (ask for less at once: a smaller --chunk in batch "
                 "and reach, fewer --solutions, a smaller --population)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "evoik: internal error: " << one_line(e.what()) << "\n";
    return 4;
  }
}
