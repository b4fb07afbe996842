#include "evoik/threads_backend.hpp"

#include <algorithm>
#include <thread>

#include "evoik/errors.hpp"
#include "kernel_math.hpp"
#include "thread_pool.hpp"

namespace evoik {

struct ThreadsBackend::Impl {
  explicit Impl(int threads) : pool(threads) {}
  detail::ThreadPool pool;
  bool configured = false;
  int n = 0, m = 0, u = 0;
  int modified = 0, numeric = 0;
  std::uint32_t k0 = 0, k1 = 0;
  std::vector<double> robot;
  std::vector<double> scale;         // SI -> kernel unit per joint
  std::vector<std::uint32_t> ids;
  std::vector<double> targets;       // per slot: R row-major (9), p mm (3)
  std::vector<double> population[2]; // per slot, child, joint (kernel units)
  int current = 0;

  double* joints(int buffer, int slot, int child) {
    return population[buffer].data() + (static_cast<size_t>(slot) * static_cast<size_t>(m) + static_cast<size_t>(child)) * static_cast<size_t>(n);
  }

  // N > 0: the joint count as a compile-time constant, so that the kernels'
  // loops unroll as they do in OpenCL; N = 0: any n.
  template <int N>
  void evaluate_range(const GenerationRequest& rq, std::vector<ChildError>& errors, int begin, int end) {
    using namespace kern::d;
    const int n = N > 0 ? N : this->n;
    using kern::evk_rng;
    using kern::evk_u32;
    const int next = 1 - current;
    std::vector<double> Jp(static_cast<size_t>(6 * n) * static_cast<size_t>(u));
    std::vector<double> ep(static_cast<size_t>(6 * u));
    std::vector<double> Gp(static_cast<size_t>(36 * u));
    std::vector<double> perr(static_cast<size_t>(2 * u));  // parents' own errors
    double J[6 * EVK_MAX_JOINTS];
    for (int i = begin; i < end; ++i) {
      const int slot = rq.active[static_cast<size_t>(i)];
      const double* Rt = targets.data() + 12 * static_cast<size_t>(slot);
      const double* pt = Rt + 9;
      const int mode = rq.modes[static_cast<size_t>(i)] == ChildMode::Random ? EVK_MODE_RANDOM : EVK_MODE_STEP;
      const int* parents = rq.parents.data() + static_cast<size_t>(i) * static_cast<size_t>(u);
      if (mode == EVK_MODE_STEP) {
        for (int l = 0; l < u; ++l) {
          if (parents[l] < 0) continue;  // this family restarts from random joints
          double* Jl = Jp.data() + static_cast<size_t>(6 * n * l);
          double* el = ep.data() + 6 * l;
          if (l > 0 && parents[l] == parents[l - 1]) {  // same parent: same Jacobian and error
            std::copy(Jl - 6 * n, Jl, Jl);
            std::copy(el - 6, el, el);
            std::copy_n(Gp.data() + 36 * (l - 1), 36, Gp.data() + 36 * l);
            perr[2 * l] = perr[2 * l - 2];
            perr[2 * l + 1] = perr[2 * l - 1];
            continue;
          }
          evk_parent_eval_errors(robot.data(), n, modified, numeric, joints(current, slot, parents[l]), Rt, pt, Jl,
                                 el, &perr[2 * l], &perr[2 * l + 1]);
          evk_gram(n, Jl, Gp.data() + 36 * l);  // shared by the unmutated children
        }
      }
      const evk_rng base{k0, k1, ids[static_cast<size_t>(slot)], static_cast<evk_u32>(rq.generation), 0};
      for (int k = 0; k < m; ++k) {
        const int l = k * u / m;
        const ChildParams& cp = rq.children[static_cast<size_t>(k)];
        evk_rng rng = base;
        rng.child = static_cast<evk_u32>(k);
        const int child_mode = parents[l] < 0 ? EVK_MODE_RANDOM : mode;
        if (child_mode == EVK_MODE_STEP && cp.gain == 0.0) {
          // the child copies its parent: same joints, and the errors the
          // parent's evaluation computed with the same FK
          std::copy_n(joints(current, slot, parents[l]), n, joints(next, slot, k));
          errors[static_cast<size_t>(i) * static_cast<size_t>(m) + static_cast<size_t>(k)] = {
              static_cast<float>(perr[2 * l]), static_cast<float>(perr[2 * l + 1])};
          continue;
        }
        if (child_mode == EVK_MODE_STEP) std::copy_n(Jp.data() + static_cast<size_t>(6 * n * l), 6 * n, J);
        double pos, ori;
        evk_child_eval_gram(robot.data(), n, modified, child_mode, joints(current, slot, std::max(0, parents[l])), J,
                       Gp.data() + 36 * l, ep.data() + 6 * l, cp.gain, cp.damping, cp.noise, rng, Rt, pt,
                       joints(next, slot, k), &pos, &ori);
        errors[static_cast<size_t>(i) * static_cast<size_t>(m) + static_cast<size_t>(k)] = {static_cast<float>(pos), static_cast<float>(ori)};
      }
    }
  }
};

ThreadsBackend::ThreadsBackend(int threads)
    : impl_(std::make_unique<Impl>(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency()))) {}
ThreadsBackend::~ThreadsBackend() = default;

int ThreadsBackend::threads() const { return impl_->pool.size(); }

std::string ThreadsBackend::description() const {
  return "threads (" + std::to_string(threads()) + " worker" + (threads() == 1 ? "" : "s") + ", double)";
}

void ThreadsBackend::configure(const RobotModel& robot, const KernelConfig& config) {
  Impl& s = *impl_;
  s.n = robot.dof();
  s.m = config.population;
  s.u = config.parents;
  s.modified = robot.convention() == DhConvention::Modified;
  s.numeric = config.numeric_jacobian;
  s.k0 = static_cast<std::uint32_t>(config.seed);
  s.k1 = static_cast<std::uint32_t>(config.seed >> 32);
  s.robot = kern::robot_blob<double>(robot);
  s.scale.resize(static_cast<size_t>(s.n));
  for (int j = 0; j < s.n; ++j) s.scale[static_cast<size_t>(j)] = kern::to_kernel_unit(robot, j);
  s.configured = true;
}

void ThreadsBackend::load(const std::vector<ProblemSetup>& problems) {
  Impl& s = *impl_;
  if (!s.configured) throw Error("ThreadsBackend::load before configure");
  const size_t count = problems.size();
  s.ids.resize(count);
  s.targets.resize(12 * count);
  for (auto& b : s.population) b.assign(count * static_cast<size_t>(s.m) * static_cast<size_t>(s.n), 0.0);
  s.current = 0;
  for (size_t i = 0; i < count; ++i) {
    const ProblemSetup& p = problems[i];
    if (p.start.size() != s.n) throw InputError("start: expected " + std::to_string(s.n) + " joint values, got " + std::to_string(p.start.size()));
    s.ids[i] = p.id;
    double* t = s.targets.data() + 12 * i;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) t[3 * r + c] = p.target.linear()(r, c);
      t[9 + r] = p.target.translation()[r] * 1000.0;
    }
    double* q = s.joints(0, static_cast<int>(i), 0);
    for (int j = 0; j < s.n; ++j) q[j] = p.start[j] * s.scale[static_cast<size_t>(j)];
  }
}

void ThreadsBackend::evaluate(const GenerationRequest& rq, std::vector<ChildError>& errors) {
  Impl& s = *impl_;
  const int count = static_cast<int>(rq.active.size());
  errors.resize(static_cast<size_t>(count) * static_cast<size_t>(s.m));
  s.pool.parallel_for(count, [&](int begin, int end) {
    switch (s.n) {
      case 4: s.evaluate_range<4>(rq, errors, begin, end); break;
      case 6: s.evaluate_range<6>(rq, errors, begin, end); break;
      case 7: s.evaluate_range<7>(rq, errors, begin, end); break;
      default: s.evaluate_range<0>(rq, errors, begin, end); break;
    }
  });
  s.current = 1 - s.current;
}

std::vector<Eigen::VectorXd> ThreadsBackend::gather_joints(const std::vector<std::pair<int, int>>& which) {
  Impl& s = *impl_;
  std::vector<Eigen::VectorXd> out;
  out.reserve(which.size());
  for (const auto& [slot, child] : which) {
    const double* q = s.joints(s.current, slot, child);
    Eigen::VectorXd v(s.n);
    for (int j = 0; j < s.n; ++j) v[j] = q[j] / s.scale[static_cast<size_t>(j)];
    out.push_back(v);
  }
  return out;
}

std::unique_ptr<Backend> make_threads_backend(int threads) { return std::make_unique<ThreadsBackend>(threads); }

}  // namespace evoik
