#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>
#include <vector>

#include "evoik/errors.hpp"

namespace evoik::cli {
namespace fs = std::filesystem;

namespace {

// The temporary file a signal handler removes: one at a time (the CLI writes
// one output), kept in a fixed buffer since the handler may not allocate.
char g_temp[4096];
std::atomic<int> g_have_temp{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads g_have_temp");
// Signals that end the process: the temporary goes with them. Every one whose
// default ends the process and that can be caught, but those of a fault
// (SIGSEGV...: no handler's business) and SIGPIPE (ignored: a write's error is
// reported); SIGXCPU is `ulimit -t`'s. Only a signal whose action is still the
// default is taken: one inherited as ignored (nohup, `trap '' INT`) stays
// ignored, and one a library or a profiler handles (gprof's SIGPROF, PoCL's
// SIGUSR2 dump) keeps its handler (taking it killed a profiled batch).
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGXCPU, SIGVTALRM, SIGPROF};
constexpr int kGuarded = sizeof kSignals / sizeof kSignals[0];
struct sigaction g_previous[kGuarded];
bool g_installed[kGuarded];
struct sigaction g_previous_xfsz;

extern "C" void remove_temp_and_reraise(int sig) {
  if (g_have_temp.exchange(0)) ::unlink(g_temp);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// From here on a fatal signal removes `temp` (whether or not it exists yet).
void guard(const std::string& temp) {
  if (temp.size() >= sizeof g_temp) return;  // not guarded; the destructor still removes it
  std::memcpy(g_temp, temp.c_str(), temp.size() + 1);
  g_have_temp = 1;
  struct sigaction sa {};
  sa.sa_handler = remove_temp_and_reraise;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < kGuarded; ++i) {
    ::sigaction(kSignals[i], nullptr, &g_previous[i]);
    g_installed[i] = !(g_previous[i].sa_flags & SA_SIGINFO) && g_previous[i].sa_handler == SIG_DFL;
    if (g_installed[i]) ::sigaction(kSignals[i], &sa, nullptr);
  }
  // past the file size limit a write fails (EFBIG, reported) instead of killing the process
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGXFSZ, &ignore, &g_previous_xfsz);
}

void unguard() {
  if (!g_have_temp.exchange(0)) return;
  for (int i = 0; i < kGuarded; ++i)
    if (g_installed[i]) ::sigaction(kSignals[i], &g_previous[i], nullptr);
  ::sigaction(SIGXFSZ, &g_previous_xfsz, nullptr);
}

/// The descriptor an alias of one names: "-", /dev/stdin, /dev/stdout,
/// /dev/stderr, /dev/fd/N, /proc/self/fd/N (also /proc/thread-self/fd/N and
/// /proc/PID/fd/N with this process's PID) give N; -1 for any other path.
/// Such a path names whatever the descriptor is (a terminal, a pipe, or the
/// file the shell redirected into): it is written through the descriptor.
int own_descriptor(const std::string& given) {
  if (given == "-") return STDOUT_FILENO;
  std::error_code ec;
  const fs::path abs = fs::absolute(given, ec);
  if (ec) return -1;
  std::vector<std::string> parts;
  for (const fs::path& part : abs.lexically_normal().relative_path()) parts.push_back(part.string());
  const auto number = [](const std::string& s) -> long {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stol(s);
  };
  const auto fd_at = [&](std::size_t i) -> int {  // "fd", N as the last two parts from i
    return parts.size() == i + 2 && parts[i] == "fd" ? static_cast<int>(number(parts[i + 1])) : -1;
  };
  if (parts.size() == 2 && parts[0] == "dev") {
    if (parts[1] == "stdin") return STDIN_FILENO;
    if (parts[1] == "stdout") return STDOUT_FILENO;
    if (parts[1] == "stderr") return STDERR_FILENO;
  }
  if (parts.size() >= 2 && parts[0] == "dev") return fd_at(1);
  if (parts.size() < 3 || parts[0] != "proc") return -1;
  const bool self = parts[1] == "self" || parts[1] == "thread-self" || number(parts[1]) == ::getpid();
  if (!self) return -1;
  if (parts.size() == 6 && parts[2] == "task" && number(parts[3]) >= 0) return fd_at(4);
  return fd_at(2);
}

/// Where `fd` is a regular file that this process also has open for reading
/// (the input, as in `evoik batch --targets x.csv --out - >> x.csv`), its
/// name (links resolved); else "".
std::string also_read(int fd) {
  struct stat out {};
  if (::fstat(fd, &out) != 0 || !S_ISREG(out.st_mode)) return {};
  const long max_fd = std::min(::sysconf(_SC_OPEN_MAX), 4096L);
  for (int k = 0; k < max_fd; ++k) {
    if (k == fd) continue;
    const int flags = ::fcntl(k, F_GETFL);
    struct stat in {};
    if (flags < 0 || (flags & O_ACCMODE) != O_RDONLY || ::fstat(k, &in) != 0) continue;
    if (in.st_dev != out.st_dev || in.st_ino != out.st_ino) continue;
    std::error_code ec;
    const fs::path name = fs::read_symlink("/proc/self/fd/" + std::to_string(fd), ec);
    struct stat named {};
    if (!ec && ::stat(name.c_str(), &named) == 0 && named.st_dev == out.st_dev && named.st_ino == out.st_ino) return name.string();
    return "?";  // the file, but no name to replace it by
  }
  return {};
}

/// A stream buffer over a descriptor (a duplicate of one the shell opened).
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd) { setp(buf_, buf_ + sizeof buf_); }
  ~FdBuf() override {
    drain();
    ::close(fd_);
  }
  FdBuf(const FdBuf&) = delete;
  FdBuf& operator=(const FdBuf&) = delete;

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  /// Writes out the buffer; false (errno set) where a write failed, the rest dropped.
  bool drain() {
    bool ok = true;
    for (const char* p = pbase(); ok && p < pptr();) {
      const ssize_t k = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (k > 0) p += k;
      else if (k < 0 && errno == EINTR) continue;
      else ok = false;
    }
    setp(buf_, buf_ + sizeof buf_);
    return ok;
  }
  int fd_;
  char buf_[1 << 16];
};

/// A name for the temporary file of `name` with `suffix` added:
/// ".NAME.evoik-DIGITS", NAME cut short (at a UTF-8 character's start) where
/// the whole would pass `limit`, the folder's limit on a name.
std::string temporary_name(long limit, const std::string& name, const std::string& suffix) {
  const long room = limit - 1 - static_cast<long>(suffix.size());
  std::string part = name;
  if (static_cast<long>(part.size()) > room) {
    std::size_t cut = static_cast<std::size_t>(std::max(room, 0L));
    while (cut > 0 && (static_cast<unsigned char>(part[cut]) & 0xC0) == 0x80) --cut;
    part.resize(cut);
  }
  return "." + part + suffix;
}

}  // namespace

std::string write_failed(const std::string& what) {
  return what + ": write failed" + (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string());
}

OutputFile::OutputFile(const std::string& path) : path_(path), stderr_was_good_(static_cast<bool>(std::cerr)) {
  if (path_.empty()) throw InputError("--out: expected a file name, found ''");
  std::error_code ec;
  // the file the path names, links followed (also a link to a file not there yet);
  // a descriptor's alias (/dev/stdout), here or at a link's end, is written through the descriptor
  fs::path target = path_;
  int fd = own_descriptor(path_);
  for (int hops = 0; fd < 0 && fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
    if (hops == 40) throw InputError(output_name(path_) + ": cannot be written: " + std::strerror(ELOOP));
    fs::path to = fs::read_symlink(target, ec);
    if (ec) throw InputError(output_name(path_) + ": cannot read the link " + target.string() + ": " + ec.message());
    target = to.is_relative() ? target.parent_path() / to : to;
    fd = own_descriptor(target.string());
  }
  if (fd >= 0) {
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY) throw InputError(output_name(path_) + ": cannot be written: " + std::strerror(EBADF));
    const std::string input = also_read(fd);
    if (input == "?") throw InputError(output_name(path_) + ": cannot be written: it is the file being read, and has no name to replace it by");
    if (input.empty()) {
      if (fd == STDOUT_FILENO) {
        stream_ = &std::cout;
      } else {
        const int copy = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
        if (copy < 0) throw InputError(output_name(path_) + ": cannot be written: " + std::strerror(errno));
        buf_ = std::make_unique<FdBuf>(copy);
        own_ = std::make_unique<std::ostream>(buf_.get());
        stream_ = own_.get();
      }
      return;
    }
    target = input;  // the input itself: replaced at the end, read until then
  } else {
    // the type as the kernel resolves the path (also /proc/PID/fd/N of another process)
    const fs::file_status st = fs::status(path_, ec);
    if (fs::is_directory(st)) throw InputError(output_name(path_) + ": expected a file to write, found a folder");
    if (fs::exists(st) && !fs::is_regular_file(st)) {
      // a FIFO, a device, a socket: written in place
      file_.open(path_, std::ios::out);
      if (!file_) throw InputError(output_name(path_) + ": cannot be written: " + std::strerror(errno));
      stream_ = &file_;
      return;
    }
  }
  // a regular file, or none there yet
  target_ = target.string();
  // a new name beside the target, created with O_EXCL (the umask applies, as to any new file)
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string name = target.filename().string();
  // the folder's limit on a name (255 bytes on most file systems): the
  // output's name within it, the temporary's made to fit
  long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (name_max <= 0 || name_max > 4096) name_max = 255;
  if (static_cast<long>(name.size()) > name_max) throw InputError(output_name(path_) + ": cannot be written: " + std::strerror(ENAMETOOLONG));
  std::mt19937_64 rng(static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                      (static_cast<std::uint64_t>(::getpid()) << 32));
  int temp_fd = -1;
  for (int attempt = 0; temp_fd < 0 && attempt < 100; ++attempt) {
    temp_ = (dir / temporary_name(name_max, name, ".evoik-" + std::to_string(rng() % 1000000000))).string();
    guard(temp_);  // before the file exists: a signal in between leaves nothing
    temp_fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (temp_fd < 0) {
      const int err = errno;
      unguard();
      if (err != EEXIST)
        throw InputError(output_name(path_) + ": cannot be written: no temporary file can be created in " + dir.string() + ": " +
                         std::strerror(err));
    }
  }
  if (temp_fd < 0) throw InputError(output_name(path_) + ": cannot be written: no free temporary name in " + dir.string());
  // a file replaced keeps its permissions (and, where root replaces it, its owner)
  if (struct stat old {}; ::stat(target_.c_str(), &old) == 0) {
    ::fchmod(temp_fd, old.st_mode & 07777);
    if (::geteuid() == 0 && ::fchown(temp_fd, old.st_uid, old.st_gid) != 0) {
      // the owner stays root: nothing else to do
    }
  }
  ::close(temp_fd);
  file_.open(temp_, std::ios::out | std::ios::trunc);
  if (!file_) {
    const std::string why = std::strerror(errno);
    ::unlink(temp_.c_str());
    unguard();
    throw InputError(output_name(path_) + ": cannot be written: " + why);
  }
  stream_ = &file_;
}

OutputFile::~OutputFile() {
  if (!temp_.empty() && !committed_) {
    if (file_.is_open()) file_.close();
    ::unlink(temp_.c_str());
    unguard();
  }
}

void OutputFile::check() const {
  if (!*stream_) throw InputError(write_failed(output_name(path_)));
  // the messages about the rows (stderr) are lost: the output stops too, as a
  // signal (SIGPIPE) would stop it, but with its temporary removed (a note
  // written before the output was opened, lost already, is not about the rows)
  if (stderr_was_good_ && !std::cerr) throw InputError(output_name(path_) + ": not written: standard error cannot be written");
}

void OutputFile::finish() {
  if (finished_) return;
  check();  // a write that failed already: its errno names the cause
  errno = 0;
  if (file_.is_open()) file_.close();
  else stream_->flush();
  check();
  finished_ = true;
}

void OutputFile::commit() {
  finish();
  if (!temp_.empty()) {
    std::error_code ec;
    fs::rename(temp_, target_, ec);
    if (ec) throw InputError(output_name(path_) + ": cannot be replaced: " + ec.message());
    unguard();
  }
  committed_ = true;
}

}  // namespace evoik::cli
