#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "evoik/errors.hpp"

namespace evoik::cli {
namespace fs = std::filesystem;

namespace {

// The temporary file a signal handler removes: one at a time (the CLI writes
// one output), kept in a fixed buffer since the handler may not allocate.
char g_temp[4096];
volatile std::sig_atomic_t g_have_temp = 0;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction g_previous[3];

extern "C" void remove_temp_and_reraise(int sig) {
  if (g_have_temp) ::unlink(g_temp);
  g_have_temp = 0;
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void guard(const std::string& temp) {
  if (temp.size() >= sizeof g_temp) return;  // not guarded; the destructor still removes it
  std::memcpy(g_temp, temp.c_str(), temp.size() + 1);
  g_have_temp = 1;
  struct sigaction sa {};
  sa.sa_handler = remove_temp_and_reraise;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &sa, &g_previous[i]);
}

void unguard() {
  if (!g_have_temp) return;
  g_have_temp = 0;
  for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &g_previous[i], nullptr);
}

std::string write_failed(const std::string& path) {
  return path + ": write failed" + (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string());
}

}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path) {
  if (path_ == "-") {
    stream_ = &std::cout;
    return;
  }
  if (path_.empty()) throw InputError("--out: expected a file name, found ''");
  std::error_code ec;
  const fs::file_status st = fs::status(path_, ec);  // links followed
  if (fs::is_directory(st)) throw InputError(path_ + ": expected a file to write, found a folder");
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    // a FIFO, a device, a socket: written in place
    file_.open(path_, std::ios::out);
    if (!file_) throw InputError(path_ + ": cannot be written: " + std::strerror(errno));
    stream_ = &file_;
    return;
  }
  target_ = path_;
  if (fs::is_symlink(fs::symlink_status(path_, ec))) {
    // the file it points to is replaced, not the link (also where that file does not exist yet)
    fs::path to = fs::read_symlink(path_, ec);
    if (ec) throw InputError(path_ + ": cannot read the link: " + ec.message());
    if (to.is_relative()) to = fs::path(path_).parent_path() / to;
    target_ = to.string();
  }
  const fs::path dir = fs::path(target_).parent_path();
  std::string pattern = ((dir.empty() ? fs::path(".") : dir) / ("." + fs::path(target_).filename().string() + ".evoik-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError(path_ + ": cannot be written: " + std::strerror(errno));
  temp_ = name.data();
  // the permissions a new file gets (mkstemp's are 0600), or those of the file replaced
  const mode_t mask = ::umask(0);
  ::umask(mask);
  mode_t mode = 0666 & ~mask;
  if (struct stat old {}; ::stat(target_.c_str(), &old) == 0) mode = old.st_mode & 07777;
  ::fchmod(fd, mode);
  ::close(fd);
  guard(temp_);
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
