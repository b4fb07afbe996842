#pragma once
// The file a command writes (evoik batch --out), never left half-written.
#include <fstream>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>

namespace evoik::cli {

/// An output path as the user means it, by the type of the file it names
/// (links followed):
/// - a regular file, new or existing, is written to a new temporary file
///   beside it and renamed into place by commit(); until then, and on
///   SIGINT, SIGTERM, SIGHUP or SIGQUIT (where not ignored, as under nohup),
///   the temporary is removed and the path is untouched; past the file size
///   limit a write fails (SIGXFSZ ignored) and is reported. A file replaced
///   keeps its permissions (and, replaced by root, its owner). So is a file
///   that is also the input (through /proc/self/cwd, a link): it is read
///   until the end, from the file as it was;
/// - a symbolic link, or a chain of them: the same for the file at the end
///   (the links stay);
/// - "-" and the other names of this process's descriptors (/dev/stdout,
///   /dev/stderr, /dev/fd/N, /proc/self/fd/N) are written through the
///   descriptor, in place, whatever it is (a terminal, a pipe, the file the
///   shell redirected into), except a file this process also reads (the
///   input: `--out - >> IN`), which is replaced as above;
/// - anything else that is not a regular file (/dev/null, a FIFO, a socket)
///   is written in place, since it cannot be replaced.
/// A temporary's name is ".NAME.evoik-DIGITS", NAME shortened where the whole
/// would be too long a name. Errors name the path the user gave:
/// "PATH: write failed: No space left on device". SIGPIPE is to be ignored
/// (main does): a reader gone is a write that fails ("Broken pipe").
/// "WHAT: write failed[: cause]", the cause from errno (clear it before the
/// writes to check): "standard output", or a path as the user gave it.
std::string write_failed(const std::string& what);

/// How messages name an --out path: "/dev/stdout" for "-" (as an input "-" is /dev/stdin), else the path.
inline std::string output_name(const std::string& path) { return path == "-" ? "/dev/stdout" : path; }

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
  /// gives the cause: clear it before the writes to check), and where a write
  /// to standard error failed (the messages about the output are lost).
  void check() const;
  /// Flushes and closes: every byte is written, or InputError. commit() then
  /// only renames, so that a summary printed between the two claims a file
  /// that is whole.
  void finish();
  /// Flushes, closes (finish, where not done) and renames the temporary into place.
  void commit();

 private:
  std::string path_;   // as given (messages name it output_name(path_))
  std::string target_; // the file renamed onto (links resolved)
  std::string temp_;   // empty where written in place
  std::ofstream file_;
  std::unique_ptr<std::streambuf> buf_;  // a descriptor's, written through (/dev/stderr, /dev/fd/3)
  std::unique_ptr<std::ostream> own_;    // over buf_
  std::ostream* stream_ = nullptr;
  bool finished_ = false;
  bool committed_ = false;
  bool stderr_was_good_ = true;  // whether standard error could be written when the output was opened
};

}  // namespace evoik::cli
