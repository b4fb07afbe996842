#include "evoik/path.hpp"

#include <algorithm>
#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <sstream>
#include <tuple>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "task.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {

void PathOptions::validate() const {
  const auto bad = [](const std::string& what, double v) {
    detail::TextStream s;
    s << what << ", found " << v;
    throw InputError(s.str());
  };
  if (!(max_step_rad > 0) || !std::isfinite(max_step_rad)) bad("max_step_rad: expected a finite angle > 0 (rad)", max_step_rad);
  if (!(max_step_m > 0) || !std::isfinite(max_step_m)) bad("max_step_m: expected a finite length > 0 (m)", max_step_m);
  if (search_solutions < 2 || search_solutions > kMaxSolutions)
    bad("search_solutions: expected 2 to " + std::to_string(kMaxSolutions), search_solutions);
  if (search_generations < 1) bad("search_generations: expected 1 or more", search_generations);
  if (redundancy != Redundancy::None && redundancy != Redundancy::MidRange)
    bad("redundancy: expected None or MidRange", static_cast<double>(redundancy));
  if (!(redundancy_gain > 0 && redundancy_gain <= 1)) bad("redundancy_gain: expected a fraction in (0, 1]", redundancy_gain);
}

namespace {
/// The most joint j may move between waypoints (rad or m).
double allowed_step(const RobotModel& robot, int j, const PathOptions& p) {
  return robot.joint(j).type == JointType::Revolute ? p.max_step_rad : p.max_step_m;
}
}  // namespace

namespace {
/// arm_sweep with the geometric Jacobian at `from` given (a path measures every candidate from one configuration).
double sweep_with(const RobotModel& robot, const Eigen::MatrixXd& J, const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  const Eigen::VectorXd d = robot.joint_difference(to, from);
  const double lever = 0.1 * robot.fixed_lengths();
  double sweep = 0;
  for (int j = 0; j < robot.dof(); ++j)
    sweep += std::abs(d[j]) * (J.col(j).head<3>().norm() + (robot.joint(j).type == JointType::Revolute ? lever : 0.0));
  return sweep;
}
}  // namespace

double arm_sweep(const RobotModel& robot, const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  return sweep_with(robot, geometric_jacobian(robot, from), from, to);
}

Step largest_step(const RobotModel& robot, const Eigen::VectorXd& from, const Eigen::VectorXd& to, const PathOptions& o) {
  Step s;
  double sum = 0;
  const Eigen::VectorXd d = robot.joint_difference(to, from);
  for (int j = 0; j < robot.dof(); ++j) {
    const double ratio = std::abs(d[j]) / allowed_step(robot, j, o);
    sum += ratio;
    if (ratio > s.ratio) {
      s.ratio = ratio;
      s.joint = j;
      s.amount = std::abs(d[j]);
    }
  }
  s.norm = sum;
  return s;
}

namespace {

/// A candidate answer as the choice among them sees it: its step, and how far the arm sweeps to reach it.
struct Move {
  Step step;
  double sweep = 0;
};

/// Whether move a is the better answer: continuous before not, then the smaller sweep.
bool moves_less(const Move& a, const Move& b) {
  const bool ca = a.step.ratio <= 1.0, cb = b.step.ratio <= 1.0;
  if (ca != cb) return ca;
  return a.sweep < b.sweep;
}


}  // namespace

bool toward_mid_range(const RobotModel& robot, const SolverOptions& o, const PathOptions& p, const Eigen::Isometry3d& target,
                      Solution& s) {
  const int n = robot.dof(), rows = task_rows(o.orientation);
  if (p.redundancy != Redundancy::MidRange || n <= rows) return false;
  // the limits the solver keeps: without joint_limits, the prismatic joints' only
  const auto limited = [&](int j) {
    const Joint& jt = robot.joint(j);
    return jt.limited && jt.max > jt.min && (o.joint_limits || jt.type == JointType::Prismatic);
  };
  // Each joint measured in half its range (limited), or in its allowed step:
  // u = (q - middle) / half range, the cost the sum of u^2 over the limited
  // joints, and the pull -gain * u toward the middle.
  Eigen::VectorXd middle = Eigen::VectorXd::Zero(n), half = Eigen::VectorXd::Zero(n), scale(n);
  bool any = false;
  for (int j = 0; j < n; ++j) {
    const Joint& jt = robot.joint(j);
    if (limited(j)) {
      middle[j] = 0.5 * (jt.max + jt.min);
      half[j] = 0.5 * (jt.max - jt.min);
      any = true;
    }
    scale[j] = limited(j) ? half[j] : allowed_step(robot, j, p);
  }
  if (!any) return false;
  const auto in_half_ranges = [&](const Eigen::VectorXd& x) {  // u, 0 for the joints without limits
    return Eigen::VectorXd((half.array() > 0).select((x - middle).array() / half.array(), 0.0));
  };
  const Eigen::VectorXd pull = -p.redundancy_gain * in_half_ranges(s.joints);
  // a step moves no joint more than `most` of its allowed step
  const auto cap = [&](Eigen::VectorXd& du, const Eigen::VectorXd& unit, double most) {
    double worst = 0;
    for (int j = 0; j < n; ++j) worst = std::max(worst, std::abs(unit[j] * du[j]) / allowed_step(robot, j, p));
    if (worst > most) du *= most / worst;
  };
  Eigen::VectorXd q = s.joints;
  TaskVector e;
  TaskMatrix A;
  double mm = 0, deg = 0;
  // The first step moves along the null space and corrects the pose; the
  // others correct it, until it is as close as the solver's answer was. A
  // joint that a step would take past a limit is held where it is (its column
  // zero) and the step taken again without it, so that the others make up for
  // it: gradient projection with the joints at their limits set aside.
  for (int it = 0; it <= 4; ++it) {
    std::tie(mm, deg) = task(robot, q, target, o.orientation, e, A);
    if (it == 4 || (it > 0 && mm <= s.position_error_mm && deg <= s.orientation_error_deg)) break;
    Eigen::VectorXd du;
    for (int pass = 0;; ++pass) {
      const TaskMatrix Au = A * scale.asDiagonal();
      const Eigen::LDLT<TaskSquare> f(Au * Au.transpose() + 1e-9 * TaskSquare::Identity(rows, rows));
      du = Au.transpose() * f.solve(e);
      cap(du, scale, 0.25);
      if (it == 0) {
        const Eigen::VectorXd z = (scale.array() > 0).select(pull, 0.0);
        Eigen::VectorXd null = z - Au.transpose() * f.solve(Au * z);  // (I - Au^+ Au) z
        cap(null, scale, 0.25);
        du += null;
      }
      bool held = false;
      for (int j = 0; j < n; ++j)
        if (limited(j) && scale[j] > 0) {
          const double x = q[j] + scale[j] * du[j];
          if (x < robot.joint(j).min || x > robot.joint(j).max) scale[j] = 0, held = true;
        }
      if (!held || pass == n) break;
    }
    q += scale.cwiseProduct(du);
    for (int j = 0; j < n; ++j)
      if (limited(j)) q[j] = std::clamp(q[j], robot.joint(j).min, robot.joint(j).max);
  }
  // kept: within the tolerances, as close as the solver's answer (or within 1e-6 mm and deg of the
  // target), no joint more than half its allowed step from the answer, and nearer the middle
  const auto cost = [&](const Eigen::VectorXd& x) { return in_half_ranges(x).squaredNorm(); };
  const bool close = mm <= std::max(s.position_error_mm, 1e-6) && deg <= std::max(s.orientation_error_deg, 1e-6);
  if (!(mm <= o.tolerance_position_mm && deg <= o.tolerance_orientation_deg) || !close ||
      largest_step(robot, s.joints, q, p).ratio > 0.5 || !(cost(q) < cost(s.joints)))
    return false;
  s.joints = q;
  s.position_error_mm = mm;
  s.orientation_error_deg = deg;
  return true;
}

struct PathSolver::Impl {
  Impl(RobotModel r, SolverOptions o, std::function<std::unique_ptr<Backend>()> m, PathOptions p)
      : make_backend(std::move(m)), path(p), main(std::move(r), kept_to_its_branch(o), make_backend()), previous(main.robot().home()) {}
  /// A waypoint out of reach keeps the branch the path is on (its best pose
  /// from the islands' restarts jumped from branch to branch: J6 over 310 deg).
  static SolverOptions kept_to_its_branch(SolverOptions o) {
    o.out_of_reach_restarts = false;
    return o;
  }
  std::function<std::unique_ptr<Backend>()> make_backend;
  PathOptions path;
  Solver main;
  std::unique_ptr<Solver> search;  // built on first use
  Eigen::VectorXd previous;        // the last converged answer, or the start
  bool measured = false;           // whether `previous` is known (a start was given, or a waypoint converged)
  std::uint64_t count = 0;         // waypoints since restart()
  std::function<bool()> stop;      // PathSolver::set_stop_check, for both solvers

  Solver& searcher() {
    if (!search) {
      SolverOptions s = main.options();
      s.solutions = path.search_solutions;
      s.solution_generations = path.search_generations;
      s.order = SolutionOrder::Nearest;
      search = std::make_unique<Solver>(main.robot(), s, make_backend());
      search->set_stop_check([this] { return stop && stop(); });
    }
    return *search;
  }
};

namespace {

PathOptions checked(const PathOptions& p, const SolverOptions& o) {
  p.validate();
  if (o.solutions != 1)
    throw InputError("solutions: expected 1 for a path (the search for the nearest solution is PathOptions::search_solutions), found " +
                     std::to_string(o.solutions));
  return p;
}

}  // namespace

PathSolver::PathSolver(RobotModel robot, SolverOptions options, std::function<std::unique_ptr<Backend>()> make_backend,
                       PathOptions path)
    : impl_(std::make_unique<Impl>(std::move(robot), options, std::move(make_backend), checked(path, options))) {}
PathSolver::~PathSolver() = default;
PathSolver::PathSolver(PathSolver&&) noexcept = default;
PathSolver& PathSolver::operator=(PathSolver&&) noexcept = default;

namespace {
/// The PathSolver's state, or Error where it was moved from (robot() and the
/// other accessors crashed there).
template <typename Impl>
Impl& live(const std::unique_ptr<Impl>& impl) {
  if (!impl) throw Error("PathSolver: used after a move");
  return *impl;
}
}  // namespace

const RobotModel& PathSolver::robot() const { return live(impl_).main.robot(); }
const SolverOptions& PathSolver::options() const { return live(impl_).main.options(); }
const PathOptions& PathSolver::path_options() const { return live(impl_).path; }
std::string PathSolver::target_tolerance_problem(const Eigen::Isometry3d& waypoint) const {
  return live(impl_).main.target_tolerance_problem(waypoint);
}

std::string PathSolver::backend_description() const { return live(impl_).main.backend().description(); }
void PathSolver::set_stop_check(std::function<bool()> stop) {
  Impl& m = live(impl_);
  m.stop = std::move(stop);
  // both solvers ask the one check (a check with state of its own is not copied)
  const auto ask = [&m] { return m.stop && m.stop(); };
  m.main.set_stop_check(ask);
  if (m.search) m.search->set_stop_check(ask);
}

std::vector<PathPoint> PathSolver::solve(const std::vector<Eigen::Isometry3d>& waypoints, const Eigen::VectorXd& start) {
  // every waypoint checked before the first solve, the path's state untouched by a bad one (a NaN at
  // waypoint 1500 was found after 1500 solves, as "target: expected finite values")
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    std::string why = target_problem(waypoints[i]);
    if (why.empty()) why = target_tolerance_problem(waypoints[i]);
    if (!why.empty()) throw InputError("waypoint " + std::to_string(i) + ": " + why);
  }
  restart(start);
  std::vector<PathPoint> out;
  out.reserve(waypoints.size());
  for (const Eigen::Isometry3d& w : waypoints) out.push_back(next(w));
  return out;
}

void PathSolver::restart(const Eigen::VectorXd& start) {
  const RobotModel& robot = live(impl_).main.robot();
  const Eigen::VectorXd q = start.size() == 0 ? robot.home() : start;
  if (const std::string why = start_problem(robot, q); !why.empty()) throw InputError("start: " + why);
  impl_->previous = q;
  impl_->measured = start.size() != 0;
  impl_->count = 0;
}

PathPoint PathSolver::next(const Eigen::Isometry3d& waypoint) {
  Impl& m = live(impl_);
  const RobotModel& robot = m.main.robot();
  ProblemSetup p;
  p.id = static_cast<std::uint32_t>(m.count++);
  p.target = waypoint;
  p.start = m.previous;
  PathPoint pt;
  const auto t0 = std::chrono::steady_clock::now();
  pt.result = std::move(m.main.solve_batch({p}).front());
  Result& r = pt.result;
  if (!r.converged()) {  // its best pose; no step, and the next waypoint starts from the last converged answer
    pt.continuous = false;
    return pt;
  }
  std::vector<Solution> candidates = {Solution{r.joints, r.position_error_mm, r.orientation_error_deg, r.generations}};
  unwind_turns(robot, m.main.options(), waypoint, m.previous, candidates[0]);
  size_t chosen = 0;
  if (m.measured) {
    const auto move_to = [&](const Eigen::VectorXd& q) {
      return Move{largest_step(robot, m.previous, q, m.path), 0.0};
    };
    Move best = move_to(candidates[0].joints);
    // the search gets what is left of the waypoint's time limit (none left: no search)
    const double limit = m.main.options().time_limit_s;
    const double left = limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // (at least the 1 ns a time limit may be: less left, set_time_limit threw after the waypoint's solve succeeded)
    if (best.step.ratio > 1.0 && (limit == 0 || left >= 1e-9)) {  // jumped: the solutions nearest the previous answer, and the one that moves least
      pt.searched = true;
      if (limit > 0) m.searcher().set_time_limit(left);
      const Result s = m.searcher().solve_batch({p}).front();
      r.generations += s.generations;
      const Eigen::MatrixXd J = geometric_jacobian(robot, m.previous);  // (every candidate's sweep is from here)
      best.sweep = sweep_with(robot, J, m.previous, candidates[0].joints);
      if (s.converged())
        for (Solution x : s.solutions) {
          unwind_turns(robot, m.main.options(), waypoint, m.previous, x);
          Move mv = move_to(x.joints);
          mv.sweep = sweep_with(robot, J, m.previous, x.joints);
          if (moves_less(mv, best)) {
            best = mv;
            chosen = candidates.size();
          }
          candidates.push_back(std::move(x));
        }
    }
    pt.step = best.step;
    pt.continuous = best.step.ratio <= 1.0;
  }
  std::rotate(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(chosen), candidates.begin() + static_cast<std::ptrdiff_t>(chosen) + 1);
  // (not where the last answer already met the waypoint: a path that holds its pose holds its joints)
  if (Solution moved = candidates[0]; r.generations > 0 && toward_mid_range(robot, m.main.options(), m.path, waypoint, moved)) {
    // kept unless it turns a continuous step into a jump, or makes a jump larger
    const Step st = m.measured ? largest_step(robot, m.previous, moved.joints, m.path) : Step{};
    if (!m.measured || st.ratio <= std::max(1.0, pt.step.ratio)) {
      candidates[0] = std::move(moved);
      if (m.measured) pt.step = st;
      pt.continuous = !m.measured || st.ratio <= 1.0;
    }
  }
  // a continuous joint left a turn or more from the last answer in its numbers (not unwound: past the 1e6 rad
  // a joint without limits may take) jumps for whoever reads them, however small its step modulo a turn
  if (m.measured && pt.continuous)
    for (int j = 0; j < robot.dof(); ++j)
      if (robot.joint(j).type == JointType::Revolute && !robot.joint(j).limited && std::abs(candidates[0].joints[j] - m.previous[j]) > M_PI)
        pt.continuous = false;
  r.joints = candidates[0].joints;
  r.position_error_mm = candidates[0].position_error_mm;
  r.orientation_error_deg = candidates[0].orientation_error_deg;
  r.solutions = std::move(candidates);
  m.previous = r.joints;
  m.measured = true;
  return pt;
}

}  // namespace evoik
