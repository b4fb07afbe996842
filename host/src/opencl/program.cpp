#include "opencl/program.hpp"

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "evoik/detail/embedded.hpp"

namespace evoik::detail {
const std::vector<EmbeddedFile>& embedded_kernels();
}

namespace evoik::opencl {

namespace fs = std::filesystem;

namespace {

std::uint64_t fnv1a(const void* data, size_t size, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

bool read_file(const fs::path& p, std::string& out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

constexpr char kMagic[8] = {'E', 'V', 'O', 'I', 'K', 'C', 'L', '1'};

void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
bool get_u64(const std::string& s, size_t& pos, std::uint64_t& v) {
  if (pos + 8 > s.size()) return false;
  v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[pos + static_cast<size_t>(i)])) << (8 * i);
  pos += 8;
  return true;
}

/// The binary stored in `file` for `identity`, or empty.
std::vector<unsigned char> load_cached(const std::string& file, const std::string& identity) {
  std::string s;
  if (file.empty() || !read_file(file, s)) return {};
  size_t pos = sizeof kMagic;
  if (s.size() < pos || s.compare(0, pos, kMagic, sizeof kMagic) != 0) return {};
  std::uint64_t id_size = 0, size = 0, sum = 0;
  if (!get_u64(s, pos, id_size) || id_size > s.size() - pos) return {};
  if (s.compare(pos, id_size, identity) != 0 || id_size != identity.size()) return {};
  pos += id_size;
  if (!get_u64(s, pos, size) || !get_u64(s, pos, sum) || size == 0 || size != s.size() - pos) return {};
  if (fnv1a(s.data() + pos, size) != sum) return {};
  return std::vector<unsigned char>(s.begin() + static_cast<long>(pos), s.end());
}

/// Best effort: write to a temporary name in the folder, then rename.
void store_cached(const std::string& file, const std::string& identity, const std::vector<unsigned char>& binary) {
  if (file.empty() || binary.empty()) return;
  std::error_code ec;
  const fs::path path(file);
  fs::create_directories(path.parent_path(), ec);
  if (ec) return;
  std::string s(kMagic, sizeof kMagic);
  put_u64(s, identity.size());
  s += identity;
  put_u64(s, binary.size());
  put_u64(s, fnv1a(binary.data(), binary.size()));
  s.append(reinterpret_cast<const char*>(binary.data()), binary.size());
  // unique per process and per call: solvers on two threads may store the same program at once
  static std::atomic<unsigned long> serial{0};
  const fs::path tmp = path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." + std::to_string(serial++);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) fs::remove(tmp, ec);
}

std::string build_log(cl_program program, cl_device_id device) {
  size_t size = 0;
  if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size) != CL_SUCCESS || size == 0)
    return "(no build log)";
  std::string log(size, '\0');
  if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr) != CL_SUCCESS)
    return "(no build log)";
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n' || log.back() == ' ')) log.pop_back();
  return log.empty() ? "(empty build log)" : log;
}

std::vector<unsigned char> program_binary(cl_program program) {
  cl_uint devices = 0;
  if (clGetProgramInfo(program, CL_PROGRAM_NUM_DEVICES, sizeof devices, &devices, nullptr) != CL_SUCCESS || devices != 1)
    return {};
  size_t size = 0;
  if (clGetProgramInfo(program, CL_PROGRAM_BINARY_SIZES, sizeof size, &size, nullptr) != CL_SUCCESS || size == 0) return {};
  std::vector<unsigned char> bin(size);
  unsigned char* ptr = bin.data();
  if (clGetProgramInfo(program, CL_PROGRAM_BINARIES, sizeof ptr, &ptr, nullptr) != CL_SUCCESS) return {};
  return bin;
}

}  // namespace

std::map<std::string, std::string> kernel_files() {
  std::map<std::string, std::string> files;
  for (const auto& f : detail::embedded_kernels()) files[fs::path(f.name).filename().string()] = f.contents;
  const char* dir = std::getenv("EVOIK_KERNEL_DIR");
  if (dir && *dir) {
    std::error_code ec;
    // a development setting the user gave: bad input (exit 2), as a bad EVOIK_OPENCL_LANES is, not a missing device
    if (!fs::is_directory(dir, ec))
      throw InputError(std::string("EVOIK_KERNEL_DIR=") + printable(dir) + ": expected a folder of .cl/.h kernel files, found none");
    int replaced = 0;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".cl" && ext != ".h")) continue;
      std::string text;
      if (!read_file(entry.path(), text))
        throw InputError("EVOIK_KERNEL_DIR: cannot read " + printable(entry.path().string()));
      replaced += files.count(entry.path().filename().string()) > 0;  // (files holds the embedded names, and these)
      files[entry.path().filename().string()] = text;
    }
    // a folder that replaces none of them ran the embedded kernels, saying nothing (a wrong folder: a review)
    if (replaced == 0) {
      std::string names;
      for (const auto& f : detail::embedded_kernels()) names += (names.empty() ? "" : ", ") + fs::path(f.name).filename().string();
      throw InputError(std::string("EVOIK_KERNEL_DIR=") + printable(dir) + ": expected a folder holding some of evoik's kernel files (" +
                       names + "), found none of them");
    }
  }
  return files;
}

namespace {

void expand_into(const std::map<std::string, std::string>& files, const std::string& name, const std::string& text,
                 std::string& out, int depth) {
  if (depth > 16) throw DeviceError("kernel sources: #include nesting too deep in " + name);
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    size_t p = line.find_first_not_of(" \t");
    std::string included;
    if (p != std::string::npos && line[p] == '#') {
      p = line.find_first_not_of(" \t", p + 1);
      if (p != std::string::npos && line.compare(p, 7, "include") == 0) {
        const size_t q0 = line.find('"', p + 7);
        const size_t q1 = q0 == std::string::npos ? q0 : line.find('"', q0 + 1);
        if (q1 != std::string::npos) included = line.substr(q0 + 1, q1 - q0 - 1);
      }
    }
    const auto it = included.empty() ? files.end() : files.find(included);
    if (it == files.end()) {
      out += line;
      out += '\n';
      continue;
    }
    out += "#line 1 \"" + included + "\"\n";
    expand_into(files, included, it->second, out, depth + 1);
    out += "#line " + std::to_string(number + 1) + " \"" + name + "\"\n";
  }
}

}  // namespace

std::string expand_includes(const std::map<std::string, std::string>& files, const std::string& main) {
  const auto it = files.find(main);
  if (it == files.end()) throw DeviceError("kernel sources: no file named " + main);
  std::string out = "#line 1 \"" + main + "\"\n";
  expand_into(files, main, it->second, out, 0);
  return out;
}

std::string cache_dir() {
  const char* v = std::getenv("EVOIK_CACHE_DIR");
  if (v && *v) return v;
  v = std::getenv("XDG_CACHE_HOME");
  if (v && *v) return (fs::path(v) / "evoik").string();
  v = std::getenv("HOME");
  if (v && *v) return (fs::path(v) / ".cache" / "evoik").string();
  return {};
}

BuiltProgram build_program(cl_context context, const DeviceRef& device, const std::string& source,
                           const std::string& options, const std::string& label) {
  BuiltProgram out;
  const std::string identity = "platform=" + device.info.platform + " " + device.platform_version +
                               "\ndevice=" + device.info.name + "\ndriver=" + device.info.driver_version +
                               "\nversion=" + device.info.opencl_version + "\noptions=" + options +
                               "\nsource=" + hex(fnv1a(source.data(), source.size())) + "-" +
                               std::to_string(source.size()) + "\n";
  const std::string dir = cache_dir();
  if (!dir.empty()) out.cache_file = (fs::path(dir) / (label + "-" + hex(fnv1a(identity.data(), identity.size())) + ".bin")).string();

  cl_device_id dev = device.id;
  const std::vector<unsigned char> cached = load_cached(out.cache_file, identity);
  if (!cached.empty()) {
    const unsigned char* ptr = cached.data();
    const size_t size = cached.size();
    cl_int status = CL_SUCCESS, rc = CL_SUCCESS;
    Program p(clCreateProgramWithBinary(context, 1, &dev, &size, &ptr, &status, &rc));
    if (rc == CL_SUCCESS && status == CL_SUCCESS && p &&
        clBuildProgram(p.get(), 1, &dev, options.c_str(), nullptr, nullptr) == CL_SUCCESS) {
      out.program = std::move(p);
      out.from_cache = true;
      return out;
    }
    // a corrupt or stale binary: build from source below
  }

  const char* text = source.c_str();
  const size_t length = source.size();
  cl_int rc = CL_SUCCESS;
  Program p(clCreateProgramWithSource(context, 1, &text, &length, &rc));
  check(rc, "clCreateProgramWithSource", label);
  rc = clBuildProgram(p.get(), 1, &dev, options.c_str(), nullptr, nullptr);
  if (rc != CL_SUCCESS) {
    if (rc == CL_BUILD_PROGRAM_FAILURE || rc == CL_INVALID_BUILD_OPTIONS || rc == CL_COMPILER_NOT_AVAILABLE)
      throw DeviceError("kernel build of " + label + " failed on '" + device.info.name + "' (clBuildProgram: " +
                            error_name(rc) + ") with options '" + options + "'",
                        build_log(p.get(), dev));
    check(rc, "clBuildProgram", label);
  }
  // development: the compiler's log of every build from source ($EVOIK_OPENCL_BUILD_LOG=1)
  if (const char* show = std::getenv("EVOIK_OPENCL_BUILD_LOG"); show && std::string(show) == "1")
    std::cerr << "evoik: build log of " << label << " on '" << device.info.name << "' (options '" << options
              << "'):\n" << build_log(p.get(), dev) << "\n";
  store_cached(out.cache_file, identity, program_binary(p.get()));
  out.program = std::move(p);
  return out;
}

}  // namespace evoik::opencl
