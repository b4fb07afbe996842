// --out as the CLI writes it (output_file.hpp): a regular file through any
// path (/proc/self/cwd, /dev/shm) is replaced at the end, never left half
// written; descriptors' names (/dev/stdout, /dev/fd/N) are written through;
// a reader that goes away is a failed write (exit 2, one line), not SIGPIPE;
// a temporary's name fits a folder however long the output's name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "batch_test_support.hpp"
#include "cli_process.hpp"

namespace evoik {
namespace {

namespace fs = std::filesystem;
using test::Process;
using test::read_text;
using test::shell_quote;
using test::TempDir;
using test::write_file;

/// The names in a folder, sorted (temporaries included: they start with '.').
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string cli() { return shell_quote(EVOIK_CLI); }
std::string q(const fs::path& p) { return shell_quote(p.string()); }

/// Runs a shell command line; `err` and `out` (where named) are the files its
/// stderr and stdout went to, read back into the result.
Process shell(const std::string& command, const fs::path& err = {}, const fs::path& out = {}) {
  Process r;
  r.command = command;
  const int status = std::system(command.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  if (!err.empty()) r.err = read_text(err);
  if (!out.empty()) r.out = read_text(out);
  return r;
}

/// `command` with descriptor `fd` (1 or 2) a pipe nobody reads: its read end
/// is closed before the command starts, so the first write there fails.
Process with_closed_pipe(const std::string& command, int fd, const fs::path& err = {}) {
  int ends[2];
  if (::pipe(ends) != 0) ADD_FAILURE() << "pipe: " << std::strerror(errno);
  ::close(ends[0]);
  const std::string to = std::to_string(fd) + ">&" + std::to_string(ends[1]);
  Process r = shell(command + " " + to + " " + std::to_string(ends[1]) + ">&-", err);
  ::close(ends[1]);
  return r;
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

/// A joints file for fk: a header and `rows` rows within the puma560's limits.
void write_joints(const fs::path& p, int rows) {
  std::ofstream f(p);
  f << "q1,q2,q3,q4,q5,q6\n";
  for (int i = 0; i < rows; ++i) f << i % 100 << ",10,20,30,40," << i % 50 << "\n";
}

std::string fk_to(const fs::path& joints, const std::string& out) {
  return cli() + " fk --robot puma560 --joints-file " + q(joints) + " --out " + shell_quote(out);
}

// The output is the input, through /proc/self/cwd: replaced at the end, the
// input read to its end first (it was written in place, truncating the input
// it was reading).
TEST(OutputFilesCli, SameFileAsTheInputThroughProcSelfCwd) {
  if (!fs::is_directory("/proc/self/cwd")) GTEST_SKIP() << "no /proc";
  TempDir dir("out-same");
  write_joints(dir / "j.csv", 2000);  // well past one read buffer
  ASSERT_EQ(shell(fk_to(dir / "j.csv", (dir / "poses.csv").string())).code, 0);
  const std::string poses = read_text(dir / "poses.csv");
  ASSERT_EQ(lines(poses), 2001u);

  const Process fk = shell("cd " + q(dir.path()) + " && " + fk_to("j.csv", "/proc/self/cwd/j.csv") + " 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(fk.code, 0) << fk;
  EXPECT_EQ(read_text(dir / "j.csv"), poses);

  // batch: the poses as targets, solved onto themselves
  fs::copy_file(dir / "poses.csv", dir / "t.csv");
  const std::string batch = " batch --robot puma560 --threads 1 --max-generations 5 --targets t.csv --out ";
  const Process ref = shell("cd " + q(dir.path()) + " && " + cli() + batch + "ref.csv");
  ASSERT_LE(ref.code, 1) << ref;
  const Process b = shell("cd " + q(dir.path()) + " && " + cli() + batch + "/proc/self/cwd/t.csv 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(b.code, ref.code) << b;
  EXPECT_EQ(read_text(dir / "t.csv"), read_text(dir / "ref.csv"));
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"err", "j.csv", "poses.csv", "ref.csv", "t.csv"}));
}

// A regular file in /dev/shm is a regular file: a bad row leaves it as it was
// (it was written in place, and left cut short).
TEST(OutputFilesCli, DevShmFileUntouchedOnABadRow) {
  if (!fs::is_directory("/dev/shm") || ::access("/dev/shm", W_OK) != 0) GTEST_SKIP() << "no writable /dev/shm";
  TempDir dir("out-shm");
  const fs::path shm = fs::path("/dev/shm") / dir.path().filename();
  fs::create_directory(shm);
  struct Remove {
    fs::path p;
    ~Remove() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } remove{shm};
  { std::ofstream(dir / "bad.csv") << "q1,q2,q3,q4,q5,q6\n10,20,30,40,50,60\n999,0,0,0,0,0\n"; }
  { std::ofstream(shm / "p.csv") << "old\n"; }
  const Process r = shell(fk_to(dir / "bad.csv", (shm / "p.csv").string()) + " 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(lines(r.err), 1u) << r;
  EXPECT_NE(r.err.find("bad.csv:3: expected q1 within [-160, 160] deg, found 999"), std::string::npos) << r;
  EXPECT_EQ(read_text(shm / "p.csv"), "old\n");
  EXPECT_EQ(files_in(shm), std::vector<std::string>{"p.csv"});
  // and where it works, replaced
  write_joints(dir / "good.csv", 3);
  EXPECT_EQ(shell(fk_to(dir / "good.csv", (shm / "p.csv").string())).code, 0);
  EXPECT_EQ(read_text(shm / "p.csv").substr(0, 12), "x,y,z,a,b,c\n");
  EXPECT_EQ(files_in(shm), std::vector<std::string>{"p.csv"});
}

// The row messages' reader gone (stderr a closed pipe): exit 2, not SIGPIPE
// (141), and no output, no temporary left.
TEST(OutputFilesCli, BrokenPipeOnStandardErrorLeavesNothing) {
  TempDir dir("out-pipe-err");
  std::vector<std::string> rows = test::target_rows(50, 3);
  for (std::size_t i = 0; i < rows.size(); i += 2) rows[i] = "not,a,row";
  write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const Process r = with_closed_pipe(cli() + " batch --robot puma560 --threads 1 --max-generations 5 --chunk 10 --targets " +
                                         q(dir / "in.csv") + " --out " + q(dir / "out.csv") + " >/dev/null",
                                     2);
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"in.csv"});
}

// Standard output a closed pipe (--out -, a summary): one line, exit 2.
// A note on stderr before the output is opened ("--backend auto picked
// threads") that cannot be written is not about the rows: the output is
// written (stderr's failure is sticky, and it threw the output away).
TEST(OutputFilesCli, ALostNoteBeforeTheOutputKeepsIt) {
  TempDir dir("out-note");
  std::ofstream(dir / "t.csv") << "x,y,z,a,b,c\n-280,360,700,30,15,-60\n";
  const Process r = shell(cli() + " batch --robot puma560 --backend auto --threads 1 --targets " + q(dir / "t.csv") + " --out " +
                          q(dir / "o.csv") + " 2>/dev/full");
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(lines(read_text(dir / "o.csv")), 2u);
}

// The closing line of a batch whose rows did not all converge is a message about the rows too: lost, it stops the
// output as the rows' own messages do (it was written after the output was kept: exit 1, a file, no counts).
TEST(OutputFilesCli, ALostClosingLineStopsTheOutput) {
  TempDir dir("out-summary");
  std::ofstream(dir / "t.csv") << "x,y,z,a,b,c\n-280,360,700,30,15,-60\n5000,0,0,0,0,0\n";
  const Process r = shell(cli() + " batch --robot puma560 --threads 1 --targets " + q(dir / "t.csv") + " --out " + q(dir / "o.csv") +
                          " 2>/dev/full");
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"t.csv"});
  const Process kept = shell(cli() + " batch --robot puma560 --threads 1 --targets " + q(dir / "t.csv") + " --out " + q(dir / "o.csv") +
                             " 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(kept.code, 1) << kept;
  EXPECT_NE(kept.err.find("evoik batch: 2 rows (2 valid, 1 converged, 0 invalid)"), std::string::npos) << kept;
  std::filesystem::remove(dir / "o.csv");
  std::filesystem::remove(dir / "err");
  // path's closing line likewise (the file was kept and the counts lost)
  const Process p = shell(cli() + " path --robot puma560 --threads 1 --max-generations 30 --targets " + q(dir / "t.csv") + " --out " +
                          q(dir / "o.csv") + " 2>/dev/full");
  EXPECT_EQ(p.code, 2) << p;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"t.csv"});
  // and where the output cannot be written, the closing line does not claim it (it said "-> /dev/full" first)
  const Process full = shell(cli() + " batch --robot puma560 --threads 1 --targets " + q(dir / "t.csv") + " --out /dev/full 2>" +
                             q(dir / "err"), dir / "err");
  EXPECT_EQ(full.code, 2) << full;
  EXPECT_EQ(full.err, "evoik: /dev/full: write failed: No space left on device\n") << full;
}

TEST(OutputFilesCli, BrokenPipeOnStandardOutput) {
  TempDir dir("out-pipe");
  write_file(dir / "in.csv", "x,y,z,a,b,c", test::target_rows(20, 4));
  write_joints(dir / "j.csv", 20);
  const std::string err = " 2>" + q(dir / "err");
  const std::vector<std::string> commands = {
      cli() + " batch --robot puma560 --threads 1 --targets " + q(dir / "in.csv") + " --out -",
      fk_to(dir / "j.csv", "-"),
      fk_to(dir / "j.csv", "/dev/stdout"),
      cli() + " reach --robot puma560 --threads 1 --voxel 600 --out -",
  };
  for (const std::string& c : commands) {
    const Process r = with_closed_pipe(c + err, 1, dir / "err");
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(lines(r.err), 1u) << r;
    EXPECT_NE(r.err.find(": write failed: Broken pipe"), std::string::npos) << r;
  }
  // what a command prints, not --out: the same
  const Process fk = with_closed_pipe(cli() + " fk --robot puma560 --joints 0,0,0,0,0,0" + err, 1, dir / "err");
  EXPECT_EQ(fk.code, 2) << fk;
  EXPECT_EQ(fk.err, "evoik: standard output: write failed: Broken pipe\n") << fk;
  const Process reach =
      with_closed_pipe(cli() + " reach --robot puma560 --threads 1 --voxel 600 --out " + q(dir / "map.csv") + err, 1, dir / "err");
  EXPECT_EQ(reach.code, 2) << reach;
  EXPECT_EQ(reach.err, "evoik: standard output: write failed: Broken pipe\n") << reach;
  // exit 2 leaves no map, as batch leaves no OUT (the map was once renamed into place before its summary failed)
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"err", "in.csv", "j.csv"}));
  for (const std::string json : {"", " --json"}) {
    const Process full = shell(cli() + " reach --robot puma560 --threads 1 --voxel 600 --out " + q(dir / "map.csv") + json + " >/dev/full" + err,
                               dir / "err");
    EXPECT_EQ(full.code, 2) << full;
    EXPECT_EQ(full.err, "evoik: standard output: write failed: No space left on device\n") << full;
    EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"err", "in.csv", "j.csv"})) << json;
  }
  // the map's own last bytes that cannot be written (a file size limit): no summary claims the map, exit 2, no map
  const Process limited = shell("ulimit -f 8; " + cli() + " reach --robot puma560 --threads 1 --voxel 100 --max-generations 2 --out " +
                                    q(dir / "map.csv") + " 2>" + q(dir / "err"),
                                dir / "err");
  EXPECT_EQ(limited.code, 2) << limited;
  EXPECT_EQ(limited.out, "") << limited;
  EXPECT_NE(limited.err.find("map.csv: write failed"), std::string::npos) << limited;
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"err", "in.csv", "j.csv"}));
}

// --help and --version on a full standard output: exit 2 and one line, as every
// command (they exited 0).
TEST(OutputFilesCli, HelpAndVersionOnAFullStandardOutput) {
  TempDir dir("out-help");
  for (const std::string args : {" --help", " --version", " solve --help", " batch --help"}) {
    const Process r = shell(cli() + args + " >/dev/full 2>" + q(dir / "err"), dir / "err");
    EXPECT_EQ(r.code, 2) << args << "\n" << r;
    EXPECT_EQ(r.err, "evoik: standard output: write failed: No space left on device\n") << args << "\n" << r;
    EXPECT_EQ(shell(cli() + args + " >/dev/null").code, 0) << args;
  }
}

// `| head -1`: the output goes on past what the pipe holds, the reader leaves.
TEST(OutputFilesCli, HeadClosesThePipe) {
  TempDir dir("out-head");
  write_joints(dir / "j.csv", 8000);  // some 700 kB of poses
  const Process r = shell("{ " + fk_to(dir / "j.csv", "-") + " 2>" + q(dir / "err") + "; echo $? >" + q(dir / "code") + "; } | head -1 >" +
                              q(dir / "first"),
                          dir / "err");
  EXPECT_EQ(read_text(dir / "first"), "x,y,z,a,b,c\n");
  EXPECT_EQ(read_text(dir / "code"), "2\n") << r;
  EXPECT_EQ(r.err, "evoik: /dev/stdout: write failed: Broken pipe\n") << r;  // ("-: write failed": a review)
}

// A name of 254 and of 255 bytes (the limit on most file systems) is a name
// evoik writes (the temporary's name, 17 bytes longer, was too long).
TEST(OutputFilesCli, LongOutputNames) {
  TempDir dir("out-long");
  write_joints(dir / "j.csv", 3);
  ASSERT_EQ(shell(fk_to(dir / "j.csv", (dir / "ref.csv").string())).code, 0);
  const std::string want = read_text(dir / "ref.csv");
  std::string accents;
  for (int i = 0; i < 125; ++i) accents += "\xc3\xa9";  // é: the name is cut at a character
  for (const std::string& name : {std::string(250, 'o') + ".csv", std::string(251, 'o') + ".csv", accents + ".csv"}) {
    ASSERT_LE(name.size(), 255u);
    const Process r = shell(fk_to(dir / "j.csv", (dir / name).string()) + " 2>" + q(dir / "err"), dir / "err");
    EXPECT_EQ(r.code, 0) << r;
    EXPECT_EQ(read_text(dir / name), want) << name.size();
    std::vector<std::string> want_files = {"err", "j.csv", name, "ref.csv"};
    std::sort(want_files.begin(), want_files.end());
    EXPECT_EQ(files_in(dir.path()), want_files);
    fs::remove(dir / name);
  }
  // a name too long for any temporary: the same limit as for the name itself
  const Process r = shell(fk_to(dir / "j.csv", (dir / (std::string(260, 'o') + ".csv")).string()) + " 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(lines(r.err), 1u) << r;
  EXPECT_NE(r.err.find("File name too long"), std::string::npos) << r;
}

// The names of standard output, redirected by the shell into a file, are
// written through the descriptor: `>>` appends; /dev/null stays a device.
TEST(OutputFilesCli, DescriptorsAndDevicesWrittenInPlace) {
  TempDir dir("out-fd");
  write_joints(dir / "j.csv", 3);
  ASSERT_EQ(shell(fk_to(dir / "j.csv", (dir / "ref.csv").string())).code, 0);
  const std::string want = read_text(dir / "ref.csv");
  for (const std::string out : {"-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) {
    const Process r = shell(fk_to(dir / "j.csv", out) + " >" + q(dir / "x.csv"));
    EXPECT_EQ(r.code, 0) << r;
    EXPECT_EQ(read_text(dir / "x.csv"), want) << out;
    { std::ofstream(dir / "x.csv") << "kept\n"; }
    const Process a = shell(fk_to(dir / "j.csv", out) + " >>" + q(dir / "x.csv"));
    EXPECT_EQ(a.code, 0) << a;
    EXPECT_EQ(read_text(dir / "x.csv"), "kept\n" + want) << out;
  }
  { std::ofstream(dir / "x.csv") << "kept\n"; }
  const Process three = shell(fk_to(dir / "j.csv", "/dev/fd/3") + " 3>>" + q(dir / "x.csv"));
  EXPECT_EQ(three.code, 0) << three;
  EXPECT_EQ(read_text(dir / "x.csv"), "kept\n" + want);
  fs::create_symlink("/dev/stdout", dir / "link");  // a link to a descriptor's name
  const Process link = shell(fk_to(dir / "j.csv", (dir / "link").string()) + " >" + q(dir / "x.csv"));
  EXPECT_EQ(link.code, 0) << link;
  EXPECT_EQ(read_text(dir / "x.csv"), want);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link")));

  const Process null = shell(fk_to(dir / "j.csv", "/dev/null") + " 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(null.code, 0) << null;
  EXPECT_EQ(null.err, "");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  const Process closed = shell(fk_to(dir / "j.csv", "/dev/fd/7") + " 7>&- 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(closed.code, 2) << closed;
  EXPECT_EQ(closed.err, "evoik: /dev/fd/7: cannot be written: Bad file descriptor\n") << closed;
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"err", "j.csv", "link", "ref.csv", "x.csv"}));
}

// Standard output appended to the input itself: the input is read to its
// end, then replaced (written through, the rows written would be read back).
TEST(OutputFilesCli, StandardOutputIntoTheInput) {
  TempDir dir("out-into");
  write_joints(dir / "j.csv", 2000);
  ASSERT_EQ(shell(fk_to(dir / "j.csv", (dir / "ref.csv").string())).code, 0);
  const Process r = shell(fk_to(dir / "j.csv", "-") + " >>" + q(dir / "j.csv") + " 2>" + q(dir / "err"), dir / "err");
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(read_text(dir / "j.csv"), read_text(dir / "ref.csv"));
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"err", "j.csv", "ref.csv"}));
}

}  // namespace
}  // namespace evoik
