#include "evoik/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "evoik/errors.hpp"
#include "evoik/threads_backend.hpp"

namespace evoik {

std::string to_string(Method m) { return m == Method::Evoik ? "evoik" : "paper"; }

std::string to_string(Status s) {
  switch (s) {
    case Status::Converged: return "converged";
    case Status::GenerationCap: return "generation-cap";
    case Status::OutOfReach: return "out-of-reach";
  }
  return "?";
}

Method method_from_string(const std::string& s) {
  if (s == "evoik") return Method::Evoik;
  if (s == "paper") return Method::Paper;
  throw InputError("--method: expected 'evoik' or 'paper', found '" + s + "'");
}

void SolverOptions::validate() const {
  auto fail = [](const std::string& what) { throw InputError(what); };
  if (population < 1 || population > 4096) fail("population: expected 1 to 4096, found " + std::to_string(population));
  if (parents < 1 || parents > population)
    fail("parents: expected 1 to population (" + std::to_string(population) + "), found " + std::to_string(parents));
  if (!(noise >= 0) || !std::isfinite(noise)) fail("noise: expected a finite value >= 0");
  if (!(tolerance_position_mm > 0) || !std::isfinite(tolerance_position_mm)) fail("tol-pos: expected a finite value > 0 (mm)");
  if (!(tolerance_orientation_deg > 0) || !std::isfinite(tolerance_orientation_deg)) fail("tol-ori: expected a finite value > 0 (deg)");
  if (!(weight_position >= 0) || !(weight_orientation >= 0) || weight_position + weight_orientation <= 0)
    fail("fitness weights: expected values >= 0, not both 0");
  if (max_generations < 1) fail("max-generations: expected >= 1, found " + std::to_string(max_generations));
}

namespace {

// Stagnation: generations without a relative improvement of the best fitness.
constexpr int kRestartAfter = 8;       // evoik: restart from random joints
constexpr int kOutOfReachStop = 20;    // unreachable targets: stop
constexpr double kImprovement = 1e-3;  // relative

/// The paper's attenuation: 1 at first, decreasing towards a floor.
double paper_alpha(int t) { return std::max(0.3, std::pow(0.96, t)); }

/// Per-child parameters of generation t.
std::vector<ChildParams> schedule(const SolverOptions& o, int t) {
  const int m = o.population, u = o.parents;
  std::vector<ChildParams> c(static_cast<size_t>(m));
  if (o.method == Method::Paper) {
    for (auto& p : c) p = {paper_alpha(t), 0.0, o.noise};
    return c;
  }
  // evoik: a ladder of damping (relative lambda^2) and step lengths, so that
  // each parent's children span a trust region; one child copies the best
  // parent (elitism) and one carries the paper's Jacobian noise.
  static const double damping[] = {1e-6, 1e-3, 1e-2, 1e-4, 1e-1, 1e-5};
  static const double gain[] = {1.0, 1.0, 1.0, 0.6, 1.0, 1.0};
  if (t == 0) {
    // every child starts from the same configuration: make all m different
    static const double g0[] = {1.0, 0.7, 0.45, 0.25};
    static const double d0[] = {1e-6, 1e-4, 1e-3, 1e-2, 1e-1, 1.0};
    for (int k = 0; k < m; ++k) c[static_cast<size_t>(k)] = {g0[(k / 6) % 4], d0[k % 6], k >= 24 ? o.noise : 0.0};
    return c;
  }
  for (int k = 0; k < m; ++k) {
    const int family = k * u / m;
    const int first = (family * m + u - 1) / u;  // first child of this family
    const int r = k - first;
    ChildParams p{gain[r % 6], damping[r % 6], r % 6 == 5 ? o.noise : 0.0};
    if (r >= 6) p.gain *= 0.8;
    c[static_cast<size_t>(k)] = p;
  }
  if (m > 1) c[0] = {0.0, 0.0, 0.0};  // elite: the best parent survives
  return c;
}

struct ProblemState {
  bool done = false;
  bool out_of_reach = false;
  std::vector<int> parents;
  ChildMode mode = ChildMode::Step;
  double best_fitness = std::numeric_limits<double>::infinity();
  double best_pos = 0, best_ori = 0;
  int best_child = -1;           // in the last generation, if it holds the best
  Eigen::VectorXd best_joints;   // saved best (before restarts / without elitism)
  double saved_fitness = std::numeric_limits<double>::infinity();
  double saved_pos = 0, saved_ori = 0;
  double reference = std::numeric_limits<double>::infinity();  // fitness at the last improvement
  int stagnant = 0;
};

}  // namespace

struct Solver::Impl {
  RobotModel robot;
  SolverOptions options;
  std::unique_ptr<Backend> backend;

  Impl(RobotModel r, SolverOptions o, std::unique_ptr<Backend> b)
      : robot(std::move(r)), options(o), backend(std::move(b)) {}

  std::vector<Result> run(const std::vector<ProblemSetup>& input) {
    const SolverOptions& o = options;
    const int m = o.population, u = o.parents;
    std::vector<ProblemSetup> problems = input;
    for (auto& p : problems) {
      if (p.start.size() == 0) p.start = robot.home();
      if (p.start.size() != robot.dof())
        throw InputError("start: expected " + std::to_string(robot.dof()) + " joint values, got " + std::to_string(p.start.size()));
      if (!robot.within_limits(p.start, 1e-9)) throw InputError("start: expected joint values within the limits");
      if (!p.target.matrix().allFinite()) throw InputError("target: expected finite values");
    }
    const size_t count = problems.size();
    std::vector<Result> results(count);
    if (count == 0) return results;
    backend->load(problems);

    std::vector<ProblemState> state(count);
    for (size_t i = 0; i < count; ++i) {
      state[i].parents.assign(static_cast<size_t>(u), 0);
      state[i].out_of_reach = problems[i].target.translation().norm() * 1000.0 >
                              robot.reach_bound() * 1000.0 + o.tolerance_position_mm;
    }
    const bool elitist = o.method == Method::Evoik && m > 1;

    std::vector<int> active(count);
    std::iota(active.begin(), active.end(), 0);
    GenerationRequest rq;
    std::vector<ChildError> errors;
    std::vector<double> fitness(static_cast<size_t>(m));
    std::vector<int> order(static_cast<size_t>(m));
    std::vector<std::pair<int, int>> to_gather;
    std::vector<std::pair<int, int>> gather_role;  // (slot, 0 finish / 1 save best)

    auto finish = [&](int slot, Status status, int generations) {
      ProblemState& s = state[static_cast<size_t>(slot)];
      s.done = true;
      Result& r = results[static_cast<size_t>(slot)];
      r.status = status;
      r.generations = generations;
    };

    int t = 0;
    for (; t < o.max_generations && !active.empty(); ++t) {
      rq.generation = t;
      rq.children = schedule(o, t);
      rq.active = active;
      rq.parents.resize(active.size() * static_cast<size_t>(u));
      rq.modes.resize(active.size());
      for (size_t i = 0; i < active.size(); ++i) {
        ProblemState& s = state[static_cast<size_t>(active[i])];
        std::copy(s.parents.begin(), s.parents.end(), rq.parents.begin() + static_cast<long>(i) * u);
        rq.modes[i] = s.mode;
      }
      backend->evaluate(rq, errors);

      to_gather.clear();
      gather_role.clear();
      for (size_t i = 0; i < active.size(); ++i) {
        const int slot = active[i];
        ProblemState& s = state[static_cast<size_t>(slot)];
        const ChildError* e = errors.data() + i * static_cast<size_t>(m);
        const bool was_random = s.mode == ChildMode::Random;
        s.mode = ChildMode::Step;
        int winner = -1;
        for (int k = 0; k < m; ++k) {
          const double f = o.weight_position * e[k].position_mm + o.weight_orientation * e[k].orientation_deg;
          fitness[static_cast<size_t>(k)] = std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
          if (e[k].position_mm <= o.tolerance_position_mm && e[k].orientation_deg <= o.tolerance_orientation_deg &&
              (winner < 0 || fitness[static_cast<size_t>(k)] < fitness[static_cast<size_t>(winner)]))
            winner = k;
        }
        if (winner >= 0) {
          Result& r = results[static_cast<size_t>(slot)];
          r.position_error_mm = e[winner].position_mm;
          r.orientation_error_deg = e[winner].orientation_deg;
          to_gather.push_back({slot, winner});
          gather_role.push_back({slot, 0});
          finish(slot, Status::Converged, t + 1);
          continue;
        }
        // selection
        if (o.method == Method::Paper) {
          // Algorithm 1: each parent's best child becomes that parent
          for (int l = 0; l < u; ++l) {
            int best = -1;
            for (int k = 0; k < m; ++k)
              if (k * u / m == l && (best < 0 || fitness[static_cast<size_t>(k)] < fitness[static_cast<size_t>(best)])) best = k;
            s.parents[static_cast<size_t>(l)] = best;
          }
          std::stable_sort(s.parents.begin(), s.parents.end(), [&](int a, int b) { return fitness[static_cast<size_t>(a)] < fitness[static_cast<size_t>(b)]; });
        } else {
          std::iota(order.begin(), order.end(), 0);
          std::partial_sort(order.begin(), order.begin() + u, order.end(), [&](int a, int b) {
            return fitness[static_cast<size_t>(a)] < fitness[static_cast<size_t>(b)] || (fitness[static_cast<size_t>(a)] == fitness[static_cast<size_t>(b)] && a < b);
          });
          std::copy(order.begin(), order.begin() + u, s.parents.begin());
        }
        const int best = s.parents[0];
        const double fbest = fitness[static_cast<size_t>(best)];
        s.best_child = best;
        s.best_fitness = fbest;
        s.best_pos = e[best].position_mm;
        s.best_ori = e[best].orientation_deg;
        const bool improved_saved = fbest < s.saved_fitness;
        if (fbest < s.reference * (1.0 - kImprovement)) {
          s.reference = fbest;
          s.stagnant = 0;
        } else {
          ++s.stagnant;
        }
        (void)was_random;
        bool save = !elitist && improved_saved;
        if (s.out_of_reach && s.stagnant >= kOutOfReachStop) {
          to_gather.push_back({slot, best});
          gather_role.push_back({slot, 1});
          finish(slot, Status::OutOfReach, t + 1);
          continue;
        }
        if (o.method == Method::Evoik && s.stagnant >= kRestartAfter && !s.out_of_reach) {
          save = save || improved_saved;
          s.mode = ChildMode::Random;
          s.stagnant = 0;
          s.reference = std::numeric_limits<double>::infinity();
        }
        if (save && improved_saved) {
          to_gather.push_back({slot, best});
          gather_role.push_back({slot, 1});
        }
      }
      if (!to_gather.empty()) {
        const std::vector<Eigen::VectorXd> q = backend->gather_joints(to_gather);
        for (size_t g = 0; g < q.size(); ++g) {
          const int slot = gather_role[g].first;
          ProblemState& s = state[static_cast<size_t>(slot)];
          Result& r = results[static_cast<size_t>(slot)];
          if (r.status == Status::Converged && s.done) {
            r.joints = robot.normalized(q[g]);
          } else {
            s.best_joints = q[g];
            s.saved_fitness = s.best_fitness;
            s.saved_pos = s.best_pos;
            s.saved_ori = s.best_ori;
          }
        }
      }
      // finished out-of-reach problems: use their best
      std::vector<int> still;
      for (int slot : active) {
        ProblemState& s = state[static_cast<size_t>(slot)];
        if (!s.done) {
          still.push_back(slot);
        } else if (results[static_cast<size_t>(slot)].status != Status::Converged) {
          fill_best(results[static_cast<size_t>(slot)], s);
        }
      }
      active.swap(still);
    }
    if (!active.empty()) {
      // Generation cap: the best of the last generation, or a better saved one.
      std::vector<std::pair<int, int>> which;
      for (int slot : active) which.push_back({slot, state[static_cast<size_t>(slot)].best_child});
      const std::vector<Eigen::VectorXd> q = backend->gather_joints(which);
      for (size_t g = 0; g < q.size(); ++g) {
        const int slot = active[g];
        ProblemState& s = state[static_cast<size_t>(slot)];
        if (s.best_fitness <= s.saved_fitness) {
          s.best_joints = q[g];
          s.saved_fitness = s.best_fitness;
          s.saved_pos = s.best_pos;
          s.saved_ori = s.best_ori;
        }
        Result& r = results[static_cast<size_t>(slot)];
        r.status = s.out_of_reach ? Status::OutOfReach : Status::GenerationCap;
        r.generations = t;
        fill_best(r, s);
      }
    }
    return results;
  }

  void fill_best(Result& r, const ProblemState& s) const {
    r.joints = robot.normalized(s.best_joints);
    r.position_error_mm = s.saved_pos;
    r.orientation_error_deg = s.saved_ori;
  }
};

Solver::Solver(RobotModel robot, SolverOptions options, std::unique_ptr<Backend> backend) {
  options.validate();
  if (!backend) throw Error("Solver: no backend");
  KernelConfig config;
  config.population = options.population;
  config.parents = options.parents;
  config.numeric_jacobian = options.method == Method::Paper;
  config.precision = options.precision;
  config.seed = options.seed;
  backend->configure(robot, config);
  impl_ = std::make_unique<Impl>(std::move(robot), options, std::move(backend));
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

Result Solver::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& start) {
  ProblemSetup p;
  p.id = 0;
  p.target = target;
  p.start = start;
  return impl_->run({p})[0];
}

std::vector<Result> Solver::solve_batch(const std::vector<ProblemSetup>& problems) { return impl_->run(problems); }

const RobotModel& Solver::robot() const { return impl_->robot; }
const SolverOptions& Solver::options() const { return impl_->options; }
const Backend& Solver::backend() const { return *impl_->backend; }

}  // namespace evoik
