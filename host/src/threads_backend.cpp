#include "evoik/threads_backend.hpp"

#include <algorithm>
#include <thread>
#include <type_traits>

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

  // Work items are (active problem i, family l), item = i * u + l: a family's
  // parent is evaluated once (pose, error, Jacobian, Gram matrix), then each
  // of its children, exactly as one OpenCL work-item does. Items are
  // independent, so any split over threads gives the same result; a single
  // problem still spreads over the workers.
  // N > 0: the joint count as a compile-time constant, so that the kernels'
  // loops unroll as they do in OpenCL; N = 0: any n.
  template <int N>
  void evaluate_range(const GenerationRequest& rq, std::vector<ChildError>& errors, int begin, int end) {
    using namespace kern::d;
    const int n = N > 0 ? N : this->n;
    using kern::evk_rng;
    using kern::evk_u32;
    const int next = 1 - current;
    double Jp[6 * EVK_MAX_JOINTS] = {}, J[6 * EVK_MAX_JOINTS] = {}, G[36] = {}, e[6] = {};
    for (int item = begin; item < end; ++item) {
      const int i = item / u, l = item - i * u;
      const int slot = rq.active[static_cast<size_t>(i)];
      const double* Rt = targets.data() + 12 * static_cast<size_t>(slot);
      const double* pt = Rt + 9;
      const int parent = rq.parents[static_cast<size_t>(i) * static_cast<size_t>(u) + static_cast<size_t>(l)];
      // a negative parent index restarts the family: random children
      const int mode = rq.modes[static_cast<size_t>(i)] == ChildMode::Random || parent < 0 ? EVK_MODE_RANDOM : EVK_MODE_STEP;
      const double* qp = joints(current, slot, std::max(0, parent));
      double parent_pos = 0, parent_ori = 0;
      if (mode == EVK_MODE_STEP) {
        evk_parent_eval_errors(robot.data(), n, modified, numeric, qp, Rt, pt, Jp, e, &parent_pos, &parent_ori);
        evk_gram(n, Jp, G);  // shared by the unmutated children
      }
      const evk_rng base{k0, k1, ids[static_cast<size_t>(slot)], static_cast<evk_u32>(rq.generation), 0};
      const int first = (l * m + u - 1) / u, last = ((l + 1) * m + u - 1) / u;
      double prev_e[6] = {};
      const double* prev_q = qp;
      for (int k = first; k < last; ++k) {
        const ChildParams& cp = rq.children[static_cast<size_t>(k)];
        ChildError& out = errors[static_cast<size_t>(i) * static_cast<size_t>(m) + static_cast<size_t>(k)];
        if (mode == EVK_MODE_STEP && cp.gain == 0.0) {
          // the child copies its parent: same joints, and the errors the
          // parent's evaluation computed with the same FK
          std::copy_n(qp, n, joints(next, slot, k));
          out = {static_cast<float>(parent_pos), static_cast<float>(parent_ori)};
          std::copy_n(e, 6, prev_e);
          prev_q = qp;
          continue;
        }
        evk_rng rng = base;
        rng.child = static_cast<evk_u32>(k);
        if (mode == EVK_MODE_STEP) std::copy_n(Jp, 6 * n, J);
        double pos, ori, ec[6];
        const bool chain = cp.chain && k > first;  // a chord step from the previous child
        evk_child_eval_gram(robot.data(), n, modified, mode == EVK_MODE_RANDOM, chain ? prev_q : qp, J, G, chain ? prev_e : e, cp.gain,
                            cp.damping, cp.noise, rng, Rt, pt, joints(next, slot, k), ec, &pos, &ori);
        std::copy_n(ec, 6, prev_e);
        prev_q = joints(next, slot, k);
        out = {static_cast<float>(pos), static_cast<float>(ori)};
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
  auto dispatch = [&](auto&& body) {
    switch (s.n) {
      case 4: body(std::integral_constant<int, 4>{}); break;
      case 6: body(std::integral_constant<int, 6>{}); break;
      case 7: body(std::integral_constant<int, 7>{}); break;
      default: body(std::integral_constant<int, 0>{}); break;
    }
  };
  dispatch([&](auto N) {
    s.pool.parallel_for(count * s.u, [&](int b, int e) { s.evaluate_range<decltype(N)::value>(rq, errors, b, e); });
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
