#include "common.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/threads_backend.hpp"

#if defined(EVOIK_HAS_OPENCL) && __has_include("evoik/opencl_backend.hpp")
#include "evoik/opencl_backend.hpp"
#define EVOIK_BENCH_OPENCL 1
#else
#define EVOIK_BENCH_OPENCL 0
#endif

namespace evoik::bench {

const std::vector<std::string>& paper_robots() {
  static const std::vector<std::string> r = {"puma560", "kuka", "pa10-7c", "scara"};
  return r;
}

const std::vector<std::string>& peer_robots() {
  static const std::vector<std::string> r = {"puma560", "kuka", "pa10-7c", "scara", "ur5", "iiwa14", "panda"};
  return r;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

Eigen::VectorXd random_joints(const RobotModel& robot, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joint(i);
    double lo = j.min, hi = j.max;
    if (!j.limited) {
      if (j.type == JointType::Revolute) {
        lo = -M_PI;
        hi = M_PI;
      } else {
        lo = -0.5;
        hi = 0.5;
      }
    }
    q[i] = lo + (hi - lo) * unit(rng);
  }
  return q;
}

std::vector<Target> make_targets(const RobotModel& robot, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ fnv1a(robot.name()));
  std::vector<Target> out;
  out.reserve(static_cast<std::size_t>(std::max(0, count)));
  for (int t = 0; t < count; ++t) {
    const Eigen::VectorXd q = random_joints(robot, rng);
    out.push_back({q, tool_pose(robot, q)});
  }
  return out;
}

std::string Tolerance::label() const {
  if (std::abs(position_mm - 0.01) < 1e-12 && std::abs(orientation_deg - 1e-5 * 180.0 / M_PI) < 1e-12)
    return "1e-5m/1e-5rad";
  std::ostringstream s;
  s << position_mm << "mm/" << orientation_deg << "deg";
  return s.str();
}

Tolerance paper_tolerance() { return {1.0, 0.5}; }
Tolerance tight_tolerance() { return {1e-5 * 1000.0, 1e-5 * 180.0 / M_PI}; }

PoseError pose_error(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::Isometry3d& target) {
  PoseError e;
  if (q.size() != robot.dof() || !q.allFinite()) {
    e.position_mm = e.orientation_deg = std::numeric_limits<double>::infinity();
    return e;
  }
  const Eigen::Isometry3d T = tool_pose(robot, q);
  e.position_mm = (T.translation() - target.translation()).norm() * 1000.0;
  e.orientation_deg = rotation_distance(T.linear(), target.linear()) * 180.0 / M_PI;
  return e;
}

bool within(const PoseError& e, const Tolerance& tol) {
  return e.position_mm <= tol.position_mm * 1.001 && e.orientation_deg <= tol.orientation_deg * 1.001;
}

bool within_limits_mod_2pi(const RobotModel& robot, const Eigen::VectorXd& q) {
  if (q.size() != robot.dof()) return false;
  Eigen::VectorXd w = q;
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joint(i);
    if (!std::isfinite(w[i])) return false;
    if (j.type != JointType::Revolute || !j.limited) continue;
    if (w[i] < j.min) w[i] += std::ceil((j.min - w[i]) / (2 * M_PI)) * 2 * M_PI;
    if (w[i] > j.max) w[i] -= std::ceil((w[i] - j.max) / (2 * M_PI)) * 2 * M_PI;
  }
  return robot.within_limits(w, 1e-9);
}

bool opencl_built() { return EVOIK_BENCH_OPENCL != 0; }


static Precision precision_of(const BackendChoice& c) {
  if (c.precision.empty()) return default_precision(c.kind);
  if (c.precision == "float") return Precision::Float;
  if (c.precision == "double") return Precision::Double;
  throw InputError("--precision: expected 'float' or 'double', found '" + c.precision + "'");
}

std::unique_ptr<Backend> make_backend(const BackendChoice& choice, int threads) {
  if (choice.kind == "threads") return std::make_unique<ThreadsBackend>(threads);
  if (choice.kind == "opencl") {
#if EVOIK_BENCH_OPENCL
    (void)precision_of(choice);  // validated here; the precision reaches the backend through SolverOptions
    OpenClOptions o;
    o.device = choice.device;  // empty: $EVOIK_DEVICE, else the first GPU, else the first device
    return make_opencl_backend(o);
#else
    throw DeviceError("--backend opencl: evoik was built without the OpenCL backend (configure with -DEVOIK_WITH_OPENCL=ON)");
#endif
  }
  throw InputError("--backend: expected 'threads' or 'opencl', found '" + choice.kind + "'");
}

std::string default_populations_text() {
  return std::to_string(kPaperPopulation) + " (paper) and " + std::to_string(kEvoikPopulation) + " (evoik)";
}

SolverOptions base_options(const BackendChoice& choice, Method method, std::uint64_t seed) {
  SolverOptions o;
  o.method = method;
  o.seed = seed;
  o.precision = precision_of(choice);
  // The paper's experiments reproduce only without joint limits (its method
  // has no answer to them; README "Results"): paper mode runs on the chain with
  // its revolute limits removed, evoik with every limit.
  o.joint_limits = method == Method::Evoik;
  return o;
}

std::string probe_opencl(const BackendChoice& choice) {
  if (!opencl_built()) return "none (evoik built without the OpenCL backend)";
  try {
    BackendChoice c = choice;
    c.kind = "opencl";
    auto b = make_backend(c, 0);
    return b->description();
  } catch (const std::exception& e) {
    return std::string("none (") + e.what() + ")";
  }
}

/// Trial (target t, seed s) of a targets x seeds experiment is problem id
/// t * seeds + s, so a single solve and a batch see the same random stream.
std::vector<ProblemSetup> trial_problems(const std::vector<Target>& targets, int seeds, const Eigen::VectorXd& home) {
  std::vector<ProblemSetup> p;
  for (std::size_t t = 0; t < targets.size(); ++t)
    for (int s = 0; s < seeds; ++s) {
      ProblemSetup q;
      q.id = static_cast<std::uint32_t>(t * static_cast<std::size_t>(seeds) + static_cast<std::size_t>(s));
      q.target = targets[t].pose;
      q.start = home;
      p.push_back(q);
    }
  return p;
}

std::vector<ProblemSetup> make_problems(const std::vector<Target>& targets, std::size_t count,
                                        const Eigen::VectorXd& start, std::uint32_t first_id) {
  std::vector<ProblemSetup> p(count);
  for (std::size_t i = 0; i < count && !targets.empty(); ++i) {
    p[i].id = first_id + static_cast<std::uint32_t>(i);
    p[i].target = targets[i % targets.size()].pose;
    p[i].start = start;
  }
  return p;
}

// ---- progress ----------------------------------------------------------------

namespace {
bool g_quiet = false;
bool stderr_is_tty() {
  static const bool tty = isatty(2) != 0;
  return tty;
}
}  // namespace

void Progress::set_quiet(bool q) { g_quiet = q; }
bool Progress::quiet() { return g_quiet; }

void note(const std::string& text) {
  if (!g_quiet) std::cerr << text << std::endl;
}

Progress::Progress(std::string task, std::size_t total) : task_(std::move(task)), total_(total), start_us_(now_us()) {
  if (g_quiet) return;
  if (stderr_is_tty()) {
    std::cerr << "\r" << task_ << ": 0/" << total_ << std::flush;
  } else {
    std::cerr << task_ << ": " << total_ << " ..." << std::endl;
  }
}

Progress::~Progress() { finish(); }

void Progress::step(std::size_t n) {
  done_ += n;
  if (g_quiet || !stderr_is_tty()) return;
  const double t = now_us();
  if (t - last_print_us_ < 1e5 && done_ < total_) return;
  last_print_us_ = t;
  std::cerr << "\r" << task_ << ": " << done_ << "/" << total_ << std::flush;
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (g_quiet) return;
  const double s = (now_us() - start_us_) * 1e-6;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  if (stderr_is_tty()) std::cerr << "\r" << task_ << ": " << done_ << "/" << total_ << " done in " << buf << "\x1b[K" << std::endl;
  else std::cerr << task_ << ": done in " << buf << std::endl;
}

// ---- files -------------------------------------------------------------------

void ensure_dir(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out: cannot create directory '" + dir + "': " + ec.message());
}

std::string join_path(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

void write_file(const std::string& dir, const std::string& name, const std::string& content) {
  ensure_dir(dir);
  const std::string path = join_path(dir, name);
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot write '" + path + "'");
  f << content;
  if (!f) throw InputError("error writing '" + path + "'");
}

bool answer_within_limits(const RobotModel& robot, const Eigen::VectorXd& q, bool solver_respects_limits) {
  return solver_respects_limits ? robot.within_limits(q, 1e-9) : within_limits_mod_2pi(robot, q);
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

nlohmann::json json_num(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

}  // namespace evoik::bench
