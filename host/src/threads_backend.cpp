#include "evoik/threads_backend.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <string>
#include <thread>
#include <type_traits>
#ifdef __linux__
#include <sys/mman.h>
#endif

#include "evoik/errors.hpp"
#include "kernel_pack.hpp"
#include "thread_pool.hpp"

namespace evoik {

namespace {

// The pack loop is compiled once per instruction set (x86-64 with GCC or
// Clang: AVX-512, AVX2 and the baseline) and the best one the CPU has is taken, or
// the one $EVOIK_THREADS_SIMD names. Each does the same IEEE operations in
// the same order (no FMA contraction): the same bits on every set, which a
// test checks; only the speed differs.
#if defined(__x86_64__) && defined(__GNUC__)
#define EVOIK_X86_SIMD 1
#endif

enum class Simd { Baseline, Avx2, Avx512 };

const char* simd_name(Simd s) {
  switch (s) {
    case Simd::Avx512: return "avx512";
    case Simd::Avx2: return "avx2";
    default: return "baseline";
  }
}

bool cpu_has(Simd s) {
#ifdef EVOIK_X86_SIMD
  __builtin_cpu_init();  // also when a backend is made by a static constructor
#ifdef __clang__  // (Clang 14 knows no x86-64-v4 here: its AVX-512 parts, as GCC's x86-64-v4 has them)
  if (s == Simd::Avx512)
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("avx512f") &&
           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl");
#else
  if (s == Simd::Avx512) return __builtin_cpu_supports("x86-64-v4");
#endif
  if (s == Simd::Avx2) return __builtin_cpu_supports("avx2");
#endif
  return s == Simd::Baseline;
}

Simd choose_simd() {
  const char* env = std::getenv("EVOIK_THREADS_SIMD");
  const std::string want = env ? env : "";
  if (want.empty() || want == "auto") {
    for (Simd s : {Simd::Avx512, Simd::Avx2})
      if (cpu_has(s)) return s;
    return Simd::Baseline;
  }
  for (Simd s : {Simd::Avx512, Simd::Avx2, Simd::Baseline}) {
    if (want != simd_name(s)) continue;
    if (!cpu_has(s))
      throw InputError(std::string("EVOIK_THREADS_SIMD=") + want + ": this CPU or build lacks it (" +
                       (s == Simd::Avx512 ? "x86-64-v4: AVX-512 F, BW, CD, DQ, VL" : "AVX2") + ")");
    return s;
  }
  throw InputError("EVOIK_THREADS_SIMD: expected auto, avx512, avx2 or baseline, got '" + want + "'");
}

/// Doubles for a population buffer, uninitialised. Buffers of megabytes are
/// asked for in transparent huge pages where Linux has them (a hint: else
/// 4 KiB pages): a batch's first generations touch every page, and a page
/// fault costs microseconds in a virtual machine (Puma, 10,000 problems: 23 MB,
/// the first solve_batch 2.3 times the time of the next on machine B).
struct FreeDoubles {
  void operator()(double* p) const { std::free(p); }
};
using Doubles = std::unique_ptr<double[], FreeDoubles>;
Doubles allocate_doubles(size_t count) {
  // (half the largest size: room for the rounding up to a whole huge page)
  if (count > std::numeric_limits<size_t>::max() / sizeof(double) / 2) throw std::bad_alloc();
  size_t bytes = std::max<size_t>(count, 1) * sizeof(double);
  void* p = nullptr;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr size_t kHugePage = size_t{2} << 20;
  if (bytes >= kHugePage) {
    bytes = (bytes + kHugePage - 1) / kHugePage * kHugePage;  // (aligned_alloc: a multiple of the alignment)
    p = std::aligned_alloc(kHugePage, bytes);
    if (p) (void)madvise(p, bytes, MADV_HUGEPAGE);
  } else {
    p = std::malloc(bytes);
  }
#else
  p = std::malloc(bytes);
#endif
  if (!p) throw std::bad_alloc();
  return Doubles(static_cast<double*>(p));
}

}  // namespace

struct ThreadsBackend::Impl {
  explicit Impl(int threads) : simd(choose_simd()), ran(simd), pool(threads) {}
  Simd simd;              // the instruction set chosen (before the pool starts: choosing may throw)
  std::atomic<Simd> ran;  // the one whose pack loop ran last (description(); a test checks the dispatch)
  void note_ran(Simd s) {  // no store, so no shared cache line written, once it holds
    if (ran.load(std::memory_order_relaxed) != s) ran.store(s, std::memory_order_relaxed);
  }
  detail::ThreadPool pool;
  bool configured = false;
  int n = 0, m = 0, u = 0;
  int modified = 0, numeric = 0;
  std::uint32_t k0 = 0, k1 = 0;
  bool single = false;               // --precision float: the float packs (kern::pf)
  std::vector<double> robot;
  std::vector<float> robot_f;        // the blob in float, for the float packs
  std::vector<double> scale;         // SI -> kernel unit per joint
  double length_mm = 1;              // mm per kernel length unit (kern::kernel_length_mm)
  std::vector<std::uint32_t> ids;
  std::vector<double> targets;       // per slot: R row-major (9), p mm (3)
  // per slot, child, joint (kernel units); grown, never cleared: every entry
  // a generation reads is written first (child 0 by load, the rest by the
  // generation before), so a batch pays no memset (allocate_doubles: huge
  // pages for large ones, first touched by load in buffer 0 and by the
  // workers in buffer 1)
  Doubles population[2];
  size_t population_size = 0;
  int current = 0;

  double* joints(int buffer, int slot, int child) {
    return population[buffer].get() + (static_cast<size_t>(slot) * static_cast<size_t>(m) + static_cast<size_t>(child)) * static_cast<size_t>(n);
  }

  // Work items are (active problem i, family l), item = i * u + l: a family's
  // parent is evaluated once (pose, error, Jacobian, Gram matrix), then each
  // of its children, exactly as one OpenCL work-item does. kLanes items form
  // a pack, evaluated together in SIMD lanes (kernel_pack.hpp); lanes are
  // independent, so any split of the packs over threads, and any batch around
  // a problem, gives the same result.
  // N > 0: the joint count as a compile-time constant, so that the kernels'
  // loops unroll as they do in OpenCL; N = 0: any n.
  // Which items share a pack: with at least kLanes active problems, the same
  // family of kLanes problems (their lanes then mostly take the same branches:
  // restarts together, steps together); otherwise the families of a problem
  // (a single solve with u = 4 is one pack of doubles, half a pack of floats). Lanes are independent, so the
  // choice changes only the speed, never a result.
  // K: the pack kind (kern::p::Kind, 4 doubles; kern::pf::Kind, 8 floats).
  static bool lanes_by_problem(int count, int lanes) { return count >= lanes; }
  /// Packs of a generation of `count` active problems, in either layout.
  int pack_count(int count, int lanes) const {
    return lanes_by_problem(count, lanes) ? (count + lanes - 1) / lanes * u : (count * u + lanes - 1) / lanes;
  }
  template <class K>
  const typename K::Real* blob() const {
    if constexpr (std::is_same_v<typename K::Real, float>) return robot_f.data();
    else return robot.data();
  }

  template <class K, int N>
  void evaluate_packs(const GenerationRequest& rq, std::vector<ChildError>& errors, int begin, int end);
  /// evaluate_packs compiled for `simd`.
  template <class K, int N>
  void evaluate_packs_for(const GenerationRequest& rq, std::vector<ChildError>& errors, int begin, int end);
  template <class K, int N>
  void evaluate_packs_baseline(const GenerationRequest& rq, std::vector<ChildError>& errors, int begin, int end);
#ifdef EVOIK_X86_SIMD
  template <class K, int N>
  __attribute__((target("avx2"))) void evaluate_packs_avx2(const GenerationRequest& rq,
                                                             std::vector<ChildError>& errors, int begin, int end);
  template <class K, int N>
  __attribute__((target("arch=x86-64-v4"))) void evaluate_packs_avx512(const GenerationRequest& rq,
                                                                       std::vector<ChildError>& errors, int begin,
                                                                       int end);
#endif
};

namespace {

template <class K>
typename K::Mask mask_of(const bool (&b)[K::kLanes]) {
  typename K::Mask m;
  for (int i = 0; i < K::kLanes; ++i) m.m[i] = b[i] ? -1 : 0;
  return m;
}

template <class K>
typename K::Pack pack_of(const double (&v)[K::kLanes]) {
  typename K::Pack p;
  for (int i = 0; i < K::kLanes; ++i) p.v[i] = static_cast<typename K::Real>(v[i]);
  return p;
}

}  // namespace

// Inlined into one function per instruction set (evaluate_packs_baseline,
// _avx2, _avx512 below; evaluate_packs_for calls the chosen one).
template <class K, int N>
inline __attribute__((always_inline)) void ThreadsBackend::Impl::evaluate_packs(const GenerationRequest& rq,
                                                                                std::vector<ChildError>& errors,
                                                                                int begin, int end) {
  using Pack = typename K::Pack;
  using Mask = typename K::Mask;
  using evk_real = Pack;  // (the kernels' constants: EVK_NO_CAP)
  constexpr int kLanes = K::kLanes;
  const auto mask_of = [](const bool (&b)[kLanes]) { return evoik::mask_of<K>(b); };
  const auto pack_of = [](const double (&v)[kLanes]) { return evoik::pack_of<K>(v); };
  const typename K::Real* blob_k = blob<K>();  // the robot in the kind's reals
  const int n = N > 0 ? N : this->n;
  const int next = 1 - current;
  const int count = static_cast<int>(rq.active.size()), items = count * u;
  const bool by_problem = lanes_by_problem(count, kLanes);
  Pack Jp[6 * EVK_MAX_JOINTS], J[6 * EVK_MAX_JOINTS], G[36], e[6], qp[EVK_MAX_JOINTS];
  Pack Rt[9], pt[3], prev_q[EVK_MAX_JOINTS], prev_e[6], qc[EVK_MAX_JOINTS], ec[6];
  Pack Jb[6 * EVK_MAX_JOINTS], Gb[36];  // a chord step's Jacobian (secant-updated) and its Gram matrix
  Pack prev_step2(0.0);                 // squared length of the step before a chord step (scaled units)
  const bool secant = n <= EVK_SECANT_MAX_JOINTS;
  for (int pack = begin; pack < end; ++pack) {
    // the lanes: items pack * kLanes + lane; past the end, copies of the last item whose results are dropped
    bool valid[kLanes], random[kLanes];
    int slot[kLanes], first[kLanes], size[kLanes];
    const double* qpl[kLanes];
    double* out[kLanes];            // the lane's children in the next buffer
    ChildError* out_errors[kLanes];  // and their errors
    typename K::Rng rng{k0, k1, static_cast<kern::evk_u32>(rq.generation), {}, {}};
    int max_size = 0;
    for (int lane = 0; lane < kLanes; ++lane) {
      // by problem: pack = group * u + family, lanes = problems group * kLanes + lane;
      // else lanes = items pack * kLanes + lane (item = problem * u + family)
      int i, l;
      if (by_problem) {
        const int group = pack / u, i0 = group * kLanes + lane;
        l = pack - group * u;
        valid[lane] = i0 < count;
        i = valid[lane] ? i0 : count - 1;
      } else {
        const int item0 = pack * kLanes + lane;
        valid[lane] = item0 < items;
        const int item = valid[lane] ? item0 : items - 1;
        i = item / u;
        l = item - i * u;
      }
      const int item = i * u + l;
      slot[lane] = rq.active[static_cast<size_t>(i)];
      out[lane] = joints(next, slot[lane], 0);
      out_errors[lane] = errors.data() + static_cast<size_t>(i) * static_cast<size_t>(m);
      const int parent = rq.parents[static_cast<size_t>(item)];
      random[lane] = parent < 0;
      qpl[lane] = joints(current, slot[lane], std::max(0, parent));
      first[lane] = (l * m + u - 1) / u;
      size[lane] = ((l + 1) * m + u - 1) / u - first[lane];
      max_size = std::max(max_size, size[lane]);
      rng.problem[lane] = ids[static_cast<size_t>(slot[lane])];
      const double* t = targets.data() + 12 * static_cast<size_t>(slot[lane]);
      for (int c = 0; c < 9; ++c) Rt[c].v[lane] = t[c];
      for (int c = 0; c < 3; ++c) pt[c].v[lane] = t[9 + c];
      for (int j = 0; j < n; ++j) qp[j].v[lane] = qpl[lane][j];
    }
    const Mask random_mask = mask_of(random);
    // every lane a restart (islands 1..u-1 in generation 0): no step reads a Jacobian, its system or the secant
    // update, so none is made
    const bool any_step = any(!random_mask);
    Pack parent_pos(0.0), parent_ori(0.0);
    Pack ps(1.0);  // the prismatic joints' step unit
    for (int c = 0; c < 6; ++c) e[c] = Pack(0.0);
    if (any_step) {
      evk_parent_eval_errors(blob_k, n, modified, numeric, qp, Rt, pt, Jp, e, &parent_pos, &parent_ori);
      ps = evk_prismatic_scale(blob_k, n, numeric, Jp);
      evk_gram(n, Jp, G);  // shared by the unmutated children
    } else {  // every lane restarts: no parent, nothing to step from
      std::fill_n(Jp, 6 * n, Pack(0.0));
      std::fill_n(G, 36, Pack(0.0));
    }
    for (int j = 0; j < n; ++j) prev_q[j] = qp[j];
    for (int c = 0; c < 6; ++c) prev_e[c] = e[c];
    const Pack parent_scale = evk_damping_scale(e);  // of the steps that take the parent's Jacobian
    // the factorised damped system of the parent's Jacobian, shared by
    // consecutive children with the same damping
    typename K::Factor F;
    double factored[kLanes];
    bool have_factor = false;
    for (int r = 0; r < max_size; ++r) {
      bool live[kLanes], copy[kLanes], chain[kLanes], next_chain = false;
      double gain[kLanes], damping[kLanes], noise[kLanes];
      bool all_copy = true;
      for (int lane = 0; lane < kLanes; ++lane) {
        live[lane] = valid[lane] && r < size[lane];
        const int k = first[lane] + std::min(r, size[lane] - 1);
        const ChildParams& cp = rq.children[static_cast<size_t>(k)];
        rng.child[lane] = static_cast<kern::evk_u32>(k);
        gain[lane] = cp.gain;
        damping[lane] = cp.damping;
        noise[lane] = cp.noise;
        chain[lane] = cp.chain && r > 0;  // a chord step from the previous child
        // whether the next child chains from this one (then it needs this step's secant update)
        next_chain = next_chain || (r + 1 < size[lane] && rq.children[static_cast<size_t>(k + 1)].chain);
        // the child copies its parent: same joints, and the errors the parent's evaluation computed
        copy[lane] = !random[lane] && cp.gain == 0.0;
        all_copy = all_copy && (copy[lane] || !live[lane]);
      }
      const Mask copy_mask = mask_of(copy);
      Pack pos, ori;
      if (all_copy) {
        for (int j = 0; j < n; ++j) qc[j] = qp[j];
        for (int c = 0; c < 6; ++c) ec[c] = e[c];
        pos = parent_pos;
        ori = parent_ori;
        if (next_chain) {  // a zero step: the secant update leaves J as it is
          std::copy_n(Jp, 6 * n, Jb);
          prev_step2 = Pack(0.0);
        }
      } else {
        // where every lane agrees, no per-lane selection
        const bool any_chain = std::count(chain, chain + kLanes, true) > 0;
        const bool all_chain = std::count(chain, chain + kLanes, true) == kLanes;
        const Pack* q0 = all_chain ? prev_q : qp;
        const Pack* e0 = all_chain ? prev_e : e;
        Pack q0m[EVK_MAX_JOINTS], e0m[6];
        const Mask chain_mask = mask_of(chain);
        if (any_chain && !all_chain) {
          for (int j = 0; j < n; ++j) q0m[j] = evk_sel(chain_mask, prev_q[j], qp[j]);
          for (int c = 0; c < 6; ++c) e0m[c] = evk_sel(chain_mask, prev_e[c], e[c]);
          q0 = q0m;
          e0 = e0m;
        }
        // the Jacobian: the parent's, or for a chord step of a chain of up
        // to 6 joints the secant-updated one of the previous child (Jb, with
        // its own Gram matrix and factor); the mutation changes it: a copy
        // where some lane has noise
        const bool noisy = std::any_of(noise, noise + kLanes, [](double s) { return s > 0.0; });
        Pack* Jc = Jp;
        const Pack* Gc = G;
        // the damping, scaled by the error where the step's Jacobian was taken
        Pack l2 = pack_of(damping) * parent_scale;
        if (any_chain && secant) {
          l2 = evk_sel(chain_mask, pack_of(damping) * evk_damping_scale(e0), l2);
          if (all_chain && !noisy) {
            Jc = Jb;  // not modified by the step (no mutation); updated in place after it
          } else {
            for (int i = 0; i < 6 * n; ++i) J[i] = all_chain ? Jb[i] : evk_sel(chain_mask, Jb[i], Jp[i]);
            Jc = J;
          }
          if (!noisy && any_step) {
            evk_gram(n, Jc, Gb);
            Gc = Gb;
            evk_damped_factor(n, Gb, l2, &F);
            have_factor = false;  // F no longer holds the parent's system
          }
        } else {
          if (noisy) {
            std::copy_n(Jp, 6 * n, J);
            Jc = J;
          }
          if (any_step && (!have_factor || !std::equal(damping, damping + kLanes, factored))) {  // same damping: same l2
            evk_damped_factor(n, G, l2, &F);
            std::copy_n(damping, kLanes, factored);
            have_factor = true;
          }
        }
        // a chord step is no longer than the (non-zero) step before it
        const Pack max_step2 = any_chain ? evk_sel(chain_mask, evk_chord_cap(prev_step2), EVK_NO_CAP) : EVK_NO_CAP;
        evk_child_eval_gram(blob_k, n, modified, random_mask, q0, Jc, Gc, &F, e0, pack_of(gain), max_step2, l2,
                            pack_of(noise), ps, rng, Rt, pt, qc, ec, &pos, &ori);
        // the step's length, and the secant update of the Jacobian it took (mutated, if so)
        if (next_chain && any_step) prev_step2 = evk_after_step(blob_k, n, Jc, q0, qc, e0, ec, ps, Jb);
        if (std::count(copy, copy + kLanes, true) > 0) {
          for (int j = 0; j < n; ++j) qc[j] = evk_sel(copy_mask, qp[j], qc[j]);
          for (int c = 0; c < 6; ++c) ec[c] = evk_sel(copy_mask, e[c], ec[c]);
          pos = evk_sel(copy_mask, parent_pos, pos);
          ori = evk_sel(copy_mask, parent_ori, ori);
        }
      }
      for (int j = 0; j < n; ++j) prev_q[j] = qc[j];
      for (int c = 0; c < 6; ++c) prev_e[c] = ec[c];
      for (int lane = 0; lane < kLanes; ++lane) {
        if (!live[lane]) continue;
        const int k = first[lane] + r;
        double* q = out[lane] + static_cast<size_t>(k) * static_cast<size_t>(n);
        for (int j = 0; j < n; ++j) q[j] = qc[j].v[lane];
        out_errors[lane][k] = {static_cast<float>(pos.v[lane] * length_mm), static_cast<float>(ori.v[lane])};
      }
    }
  }
}

template <class K, int N>
void ThreadsBackend::Impl::evaluate_packs_baseline(const GenerationRequest& rq, std::vector<ChildError>& errors,
                                                   int begin, int end) {
  note_ran(Simd::Baseline);
  evaluate_packs<K, N>(rq, errors, begin, end);
}

#ifdef EVOIK_X86_SIMD
template <class K, int N>
__attribute__((target("avx2"))) void ThreadsBackend::Impl::evaluate_packs_avx2(const GenerationRequest& rq,
                                                                                std::vector<ChildError>& errors,
                                                                                int begin, int end) {
  note_ran(Simd::Avx2);
  evaluate_packs<K, N>(rq, errors, begin, end);
}

template <class K, int N>
__attribute__((target("arch=x86-64-v4"))) void ThreadsBackend::Impl::evaluate_packs_avx512(
    const GenerationRequest& rq, std::vector<ChildError>& errors, int begin, int end) {
  note_ran(Simd::Avx512);
  evaluate_packs<K, N>(rq, errors, begin, end);
}
#endif

template <class K, int N>
void ThreadsBackend::Impl::evaluate_packs_for(const GenerationRequest& rq, std::vector<ChildError>& errors, int begin,
                                              int end) {
#ifdef EVOIK_X86_SIMD
  if (simd == Simd::Avx512) return evaluate_packs_avx512<K, N>(rq, errors, begin, end);
  if (simd == Simd::Avx2) return evaluate_packs_avx2<K, N>(rq, errors, begin, end);
#endif
  evaluate_packs_baseline<K, N>(rq, errors, begin, end);
}

void ThreadsBackend::check_thread_count(int threads, const std::string& what) {
  if (threads < 0 || threads > kMaxThreads)
    throw InputError(what + ": expected 0 (all cores) to " + std::to_string(kMaxThreads) + " worker threads, found " +
                     std::to_string(threads));
}

namespace {
int checked_workers(int threads) {
  ThreadsBackend::check_thread_count(threads, "threads backend");
  return threads > 0 ? threads : std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, ThreadsBackend::kMaxThreads);
}
}  // namespace

ThreadsBackend::ThreadsBackend(int threads) : impl_(std::make_unique<Impl>(checked_workers(threads))) {}
ThreadsBackend::~ThreadsBackend() = default;

int ThreadsBackend::threads() const { return impl_->pool.size(); }

Precision ThreadsBackend::precision() const { return impl_->single ? Precision::Float : Precision::Double; }

void ThreadsBackend::host_parallel_for(int count, const std::function<void(int, int)>& fn) {
  impl_->pool.parallel_for(count, fn);
}

std::string ThreadsBackend::description() const {
  return "threads (" + std::to_string(threads()) + " worker" + (threads() == 1 ? "" : "s") + (impl_->single ? ", float, " : ", double, ") +
         simd_name(impl_->ran.load(std::memory_order_relaxed)) + ")";
}

void ThreadsBackend::configure(const RobotModel& robot, const KernelConfig& config) {
  Impl& s = *impl_;
  kern::check_kernel_config("ThreadsBackend", robot, config);
  s.configured = false;
  s.n = robot.dof();
  s.m = config.population;
  s.u = config.parents;
  s.modified = robot.convention() == DhConvention::Modified;
  s.numeric = config.numeric_jacobian;
  s.k0 = static_cast<std::uint32_t>(config.seed);
  s.k1 = static_cast<std::uint32_t>(config.seed >> 32);
  s.single = config.precision == Precision::Float;
  s.robot = kern::robot_blob<double>(robot, config.orientation);
  s.robot_f = kern::robot_blob<float>(robot, config.orientation);
  s.length_mm = kern::kernel_length_mm(robot);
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
  const size_t size = count * static_cast<size_t>(s.m) * static_cast<size_t>(s.n);
  if (size > s.population_size) {
    s.population_size = 0;  // until both are made: a failed allocation (bad_alloc) leaves none to reuse
    for (auto& b : s.population) {
      b.reset();  // the old one first: never both in memory
      b = allocate_doubles(size);  // uninitialised (see population)
    }
    s.population_size = size;
  }
  s.current = 0;
  for (size_t i = 0; i < count; ++i) {
    const ProblemSetup& p = problems[i];
    if (p.start.size() != s.n) throw InputError("start: expected " + std::to_string(s.n) + " joint values, got " + std::to_string(p.start.size()));
    s.ids[i] = p.id;
    double* t = s.targets.data() + 12 * i;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) t[3 * r + c] = p.target.linear()(r, c);
      t[9 + r] = p.target.translation()[r] * (1000.0 / s.length_mm);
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
  const auto run = [&](auto kind, auto N) {
    using K = decltype(kind);
    const auto packs = [&](int b, int e) { s.evaluate_packs_for<K, decltype(N)::value>(rq, errors, b, e); };
    // (by reference: a std::function of the lambda itself, three pointers, was a heap allocation a generation)
    s.pool.parallel_for(s.pack_count(count, K::kLanes), std::cref(packs));
  };
  dispatch([&](auto N) {
    if (s.single) run(kern::pf::Kind{}, N);
    else run(kern::p::Kind{}, N);
  });
  s.current = 1 - s.current;
}

std::vector<Eigen::VectorXd> ThreadsBackend::gather_joints(const std::vector<std::pair<int, int>>& which) {
  Impl& s = *impl_;
  std::vector<Eigen::VectorXd> out(which.size());
  const auto read = [&](int begin, int end) {
    for (size_t r = static_cast<size_t>(begin); r < static_cast<size_t>(end); ++r) {
      const double* q = s.joints(s.current, which[r].first, which[r].second);
      Eigen::VectorXd& v = out[r];
      v.resize(s.n);
      for (int j = 0; j < s.n; ++j) v[j] = q[j] / s.scale[static_cast<size_t>(j)];
    }
  };
  // a batch's answers, thousands at the end of a generation: on the workers (an allocation each)
  if (which.size() >= 1024) s.pool.parallel_for(static_cast<int>(which.size()), std::cref(read));
  else read(0, static_cast<int>(which.size()));
  return out;
}

std::unique_ptr<Backend> make_threads_backend(int threads) { return std::make_unique<ThreadsBackend>(threads); }

}  // namespace evoik
