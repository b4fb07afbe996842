#pragma once
// The file a command writes (evoik batch --out), never left half-written.
#include <fstream>
#include <ostream>
#include <string>

namespace evoik::cli {

/// An output path as the user means it:
/// - a regular file, new or existing, is written to a unique temporary file
///   beside it and renamed into place by commit(); until then, and on
///   SIGINT, SIGTERM or SIGHUP, the temporary is removed and the path is
///   untouched;
/// - a symbolic link: the same for the file it points to (the link stays);
/// - "-": standard output; another special file (a FIFO, /dev/null, a
///   terminal) is written in place, since it cannot be replaced.
/// Errors name the path the user gave: "PATH: write failed: No space left on device".
class OutputFile {
 public:
  /// Opens the output; throws InputError where it cannot be written.
  explicit OutputFile(const std::string& path);
  /// Removes the temporary unless committed.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream() { return *stream_; }
  /// Throws InputError "PATH: write failed[: cause]" if a write failed (errno
  /// gives the cause: clear it before the writes to check).
  void check() const;
  /// Flushes, closes and renames the temporary into place.
  void commit();
  /// Whether the output goes to a temporary file first (a regular file).
  bool replaced_at_commit() const { return !temp_.empty(); }

 private:
  std::string path_;   // as given
  std::string target_; // the file renamed onto (links resolved)
  std::string temp_;   // empty where written in place
  std::ofstream file_;
  std::ostream* stream_ = nullptr;
  bool committed_ = false;
};

}  // namespace evoik::cli
