#pragma once
// Error types. Every error the library throws is an evoik::Error; the CLI maps
// InputError to exit code 2 and DeviceError to exit code 3.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace evoik {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from a user: a robot file, a CSV row, a command-line value.
/// what() is one line, "PATH:LINE: what was expected, what was found" where a
/// file and line are known.
class InputError : public Error {
 public:
  using Error::Error;
};

/// No usable compute device, a kernel that failed to build, device memory.
class DeviceError : public Error {
 public:
  using Error::Error;
  /// A kernel build that failed: what() is head + "; build log:\n" + the
  /// compiler's log, and head() and log() give them apart (the CLI prints a
  /// line, then the log's lines as the compiler wrote them).
  DeviceError(const std::string& head, const std::string& log)
      : Error(head + "; build log:\n" + log), head_(head), log_(log) {}
  /// what() but for a build log; the log alone, empty where none.
  std::string head() const { return log_.empty() ? std::string(what()) : head_; }
  const std::string& log() const { return log_; }

 private:
  std::string head_, log_;
};

/// The offset of the first byte of `text` that does not begin a valid UTF-8
/// sequence (a stray continuation byte, an overlong form, a surrogate...), or
/// std::string::npos where all of it is UTF-8.
std::size_t first_non_utf8(const std::string& text);

/// The shortest text that reads back as `value` (std::to_chars: 1000000.1,
/// 1e+308), for a message that shows a value as it was typed.
std::string shortest_text(double value);

/// Whether `text` is valid UTF-8 without control characters (C0, DEL, C1).
bool utf8_without_controls(const std::string& text);

/// `text` as a one-line message may show it: valid UTF-8 without control
/// characters as it is, every other byte as \xHH (a backslash as \\), cut with
/// "..." after about max_bytes (*cut, where given, says whether it was).
std::string printable(const std::string& text, std::size_t max_bytes = 100, bool* cut = nullptr);

/// The significant digits (6, std::ostream's default, to 17) at which `value`
/// prints otherwise than `bound`, for a message that says a value is past a
/// bound: at 6 digits 57295779.6 and a bound of 57295779.5 both read 5.72958e+07.
int digits_apart(double bound, double value);
/// digits_apart from the limit of [lo, hi] that `value` passes (the one below it lies under, else the one above).
inline int digits_past(double lo, double hi, double value) { return digits_apart(value < lo ? lo : hi, value); }

/// A message made one line: ASCII control characters (a newline, a tab, ESC)
/// as \xHH, the rest as it is (backslashes too, so that text printable()
/// showed is not shown twice): for messages of other libraries (CLI11), which
/// quote a value as it was typed.
std::string one_line(const std::string& message);

/// What a message says it found at `path`, a file that would not open for
/// reading, `err` being open()'s errno: "no such file", or "a file that cannot
/// be opened: Permission denied" (robot files and CSV inputs say it alike).
std::string unopenable_file(const std::string& path, int err);

}  // namespace evoik
