#pragma once
// Runs the evoik CLI as a process (std::system) with optional environment
// settings, capturing stdout, stderr and the exit code.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace evoik::test {

struct Process {
  int code = -1;
  std::string out, err, command;
};

inline std::ostream& operator<<(std::ostream& os, const Process& r) {
  return os << "$ " << r.command << "\nexit " << r.code << "\n--- stdout\n" << r.out << "--- stderr\n" << r.err << "---";
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh temporary folder, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("evoik-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Runs EVOIK_CLI with `args`; `env` entries are NAME=VALUE settings for the
/// child; `shell_prefix`, shell commands run before it in the same shell (e.g.
/// limits: "ulimit -f 16; "); standard input from `input` (default: none).
inline Process run_evoik(const std::vector<std::string>& args, const std::vector<std::pair<std::string, std::string>>& env = {},
                         const std::string& shell_prefix = "", const std::string& input = "/dev/null") {
  TempDir dir("cli");
  Process r;
  r.command = shell_prefix;
  for (const auto& [name, value] : env) r.command += name + "=" + shell_quote(value) + " ";
  r.command += shell_quote(EVOIK_CLI);
  for (const auto& a : args) r.command += " " + shell_quote(a);
  const std::string full = r.command + " >" + shell_quote((dir / "out").string()) + " 2>" + shell_quote((dir / "err").string()) + " <" + shell_quote(input);
  const int status = std::system(full.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(dir / "out");
  r.err = read_text(dir / "err");
  return r;
}

}  // namespace evoik::test
