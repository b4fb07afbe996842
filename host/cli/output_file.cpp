#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>

#include "evoik/errors.hpp"

namespace evoik::cli {
namespace fs = std::filesystem;

namespace {

// The temporary file a signal handler removes: one at a time (the CLI writes
// one output), kept in a fixed buffer since the handler may not allocate.
char g_temp[4096];
std::atomic<int> g_have_temp{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads g_have_temp");
// Signals that end the process: the temporary goes with it. A signal the
// process inherited as ignored (nohup, `trap '' INT`) stays ignored.
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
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
    g_installed[i] = g_previous[i].sa_handler != SIG_IGN;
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

std::string write_failed(const std::string& path) {
  return path + ": write failed" + (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string());
}

/// Files the kernel provides (/dev/stdout, /dev/fd/N, /proc/self/fd/N, ...)
/// are written in place: they cannot be replaced, only opened.
bool kernel_file(const fs::path& p) {
  const std::string s = p.lexically_normal().string();
  return s.rfind("/dev/", 0) == 0 || s.rfind("/proc/", 0) == 0;
}

}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path) {
  if (path_ == "-") {
    stream_ = &std::cout;
    return;
  }
  if (path_.empty()) throw InputError("--out: expected a file name, found ''");
  std::error_code ec;
  // the file the path names, links followed (also a link to a file not there yet)
  fs::path target = path_;
  bool in_place = kernel_file(fs::absolute(target, ec));
  for (int hops = 0; !in_place && fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
    if (hops == 40) throw InputError(path_ + ": cannot be written: " + std::strerror(ELOOP));
    fs::path to = fs::read_symlink(target, ec);
    if (ec) throw InputError(path_ + ": cannot read the link " + target.string() + ": " + ec.message());
    target = to.is_relative() ? target.parent_path() / to : to;
    in_place = kernel_file(fs::absolute(target, ec));
  }
  const fs::file_status st = fs::status(target, ec);
  if (fs::is_directory(st)) throw InputError(path_ + ": expected a file to write, found a folder");
  if (in_place || (fs::exists(st) && !fs::is_regular_file(st))) {
    // a FIFO, a device, standard output by another name: written in place
    file_.open(path_, std::ios::out);
    if (!file_) throw InputError(path_ + ": cannot be written: " + std::strerror(errno));
    stream_ = &file_;
    return;
  }
  target_ = target.string();
  // a new name beside the target, created with O_EXCL (the umask applies, as to any new file)
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::mt19937_64 rng(static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                      (static_cast<std::uint64_t>(::getpid()) << 32));
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    temp_ = (dir / ("." + target.filename().string() + ".evoik-" + std::to_string(rng() % 1000000000))).string();
    guard(temp_);  // before the file exists: a signal in between leaves nothing
    fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      const int err = errno;
      unguard();
      if (err != EEXIST)
        throw InputError(path_ + ": cannot be written: no temporary file can be created in " + dir.string() + ": " +
                         std::strerror(err));
    }
  }
  if (fd < 0) throw InputError(path_ + ": cannot be written: no free temporary name in " + dir.string());
  // a file replaced keeps its permissions (and, where root replaces it, its owner)
  if (struct stat old {}; ::stat(target_.c_str(), &old) == 0) {
    ::fchmod(fd, old.st_mode & 07777);
    if (::geteuid() == 0 && ::fchown(fd, old.st_uid, old.st_gid) != 0) {
      // the owner stays root: nothing else to do
    }
  }
  ::close(fd);
  file_.open(temp_, std::ios::out | std::ios::trunc);
  if (!file_) {
    const std::string why = std::strerror(errno);
    ::unlink(temp_.c_str());
    unguard();
    throw InputError(path_ + ": cannot be written: " + why);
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
  if (!*stream_) throw InputError(write_failed(path_));
}

void OutputFile::commit() {
  check();  // a write that failed already: its errno names the cause
  errno = 0;
  if (file_.is_open()) file_.close();
  else stream_->flush();
  check();
  if (!temp_.empty()) {
    std::error_code ec;
    fs::rename(temp_, target_, ec);
    if (ec) throw InputError(path_ + ": cannot be replaced: " + ec.message());
    unguard();
  }
  committed_ = true;
}

}  // namespace evoik::cli
