#include "evoik/opencl_backend.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <locale>
#include <sstream>
#include <thread>

#include "kernel_math.hpp"
#include "thread_pool.hpp"
#include "opencl/cl_util.hpp"
#include "opencl/device.hpp"
#include "opencl/program.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {

using namespace opencl;

static_assert(sizeof(ChildError) == 2 * sizeof(cl_float), "ChildError must match the kernel's float2");

namespace {

std::string mib(std::uint64_t bytes) {
  detail::TextStream s;
  s.setf(std::ios::fixed);
  s.precision(bytes < 10 * 1024 * 1024 ? 1 : 0);
  s << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

size_t round_up(size_t v, size_t to) { return (v + to - 1) / to * to; }

}  // namespace

struct OpenClBackend::Impl {
  unsigned fork_count = detail::fork_count();  // made in this process, or before a fork()
  OpenClOptions options;
  DeviceRef device;
  Context context;
  Queue queue;

  // configure()
  bool configured = false;
  int n = 0, m = 0, u = 0;
  bool dbl = false;
  size_t rs = sizeof(float);  // bytes per real
  cl_uint key0 = 0, key1 = 0;
  std::vector<double> scale;  // SI -> kernel unit per joint
  double length_mm = 1;       // mm per kernel length unit (kern::kernel_length_mm)
  bool from_cache = false;
  Program program;
  Kernel generation, gather;
  size_t local_size = 0, gather_local_size = 0;
  int lanes = 1;  // problems per work-item (EVK_W)
  std::unique_ptr<detail::ThreadPool> host_pool;  // for host_parallel_for, made on first use
  Mem robot, params;
  size_t max_problems = 0;

  // load(): buffers grown on demand, never shrunk
  size_t capacity = 0;  // problems
  Mem targets, ids, population[2], control, errors;
  size_t gather_capacity = 0;
  Mem gather_which, gather_out;
  int count = 0;  // problems in the loaded batch (the stride of the layout)
  int current = 0;

  // host staging, reused between generations
  std::vector<cl_int> control_host;
  std::vector<unsigned char> params_host, staging;
  std::vector<cl_int> which_host;
  std::vector<double> params_values;  // gain, damping, noise, chain per child, before conversion
  std::vector<double> params_sent;    // what the params buffer holds (empty: nothing yet)

  size_t bytes_per_problem() const {
    return 2 * static_cast<size_t>(n) * static_cast<size_t>(m) * rs + 12 * rs + sizeof(cl_uint) +
           static_cast<size_t>(1 + u) * sizeof(cl_int) + static_cast<size_t>(m) * sizeof(ChildError);
  }

  /// A DeviceError for a batch of `problems` that does not fit, naming one
  /// that would: the estimate from the device's memory, or half the batch
  /// where the device ran out of memory below the estimate.
  DeviceError too_big(size_t problems, const std::string& cause) const {
    const size_t fit = std::max<size_t>(1, problems > max_problems ? max_problems : problems / 2);
    return DeviceError("a batch of " + std::to_string(problems) + " problems needs " + mib(problems * bytes_per_problem()) +
                       " on OpenCL device '" + device.info.name + "' (" + cause + "); use batches of at most " +
                       std::to_string(fit) + " problems (evoik batch --chunk " + std::to_string(fit) + ")");
  }
  /// A generation's run failed as out of memory: CL_OUT_OF_RESOURCES there
  /// is, on NVIDIA's driver, also how a kernel that faulted is reported.
  DeviceError generation_failed(const OutOfDeviceMemory& e) const {
    if (e.code() != CL_OUT_OF_RESOURCES) return too_big(static_cast<size_t>(count), e.what());
    const size_t fit = std::max<size_t>(1, static_cast<size_t>(count) / 2);
    return DeviceError(std::string(e.what()) + " while a generation of " + std::to_string(count) + " problems ran on OpenCL device '" +
                       device.info.name + "': the device ran out of resources, or (NVIDIA's driver reports it so) the kernel faulted or "
                       "could not launch; where it is memory, use batches of at most " +
                       std::to_string(fit) + " problems (evoik batch --chunk " + std::to_string(fit) + ")");
  }

  template <typename Real>
  void put_reals(std::vector<unsigned char>& out, const double* v, size_t count_) {
    out.resize(count_ * sizeof(Real));
    Real* p = reinterpret_cast<Real*>(out.data());
    for (size_t i = 0; i < count_; ++i) p[i] = static_cast<Real>(v[i]);
  }
  void to_device_reals(std::vector<unsigned char>& out, const std::vector<double>& v) {
    if (dbl)
      put_reals<cl_double>(out, v.data(), v.size());
    else
      put_reals<cl_float>(out, v.data(), v.size());
  }

  Mem create_buffer(cl_mem_flags flags, size_t bytes, const char* what, const void* host = nullptr) {
    cl_int rc = CL_SUCCESS;
    Mem b(clCreateBuffer(context.get(), flags | (host ? CL_MEM_COPY_HOST_PTR : 0), std::max<size_t>(bytes, 16),
                         const_cast<void*>(host), &rc));
    check(rc, "clCreateBuffer", std::string(what) + ", " + mib(bytes));
    return b;
  }

  /// Non-blocking unless `blocking`: `data` must then outlive the transfer (members staged per generation, which
  /// the blocking read of the errors waits for).
  void write(const Mem& b, size_t bytes, const void* data, const char* what, bool blocking = false) {
    if (bytes == 0) return;
    check(clEnqueueWriteBuffer(queue.get(), b.get(), blocking ? CL_TRUE : CL_FALSE, 0, bytes, data, 0, nullptr, nullptr),
          "clEnqueueWriteBuffer", what);
  }

  void ensure_capacity(size_t problems) {
    if (problems <= capacity) return;
    if (problems > max_problems) throw too_big(problems, mib(max_problems * bytes_per_problem()) + " usable");
    // release the old buffers first so that their memory can be reused
    targets.reset();
    ids.reset();
    population[0].reset();
    population[1].reset();
    control.reset();
    errors.reset();
    capacity = 0;
    const size_t pop = static_cast<size_t>(n) * static_cast<size_t>(m) * problems * rs;
    targets = create_buffer(CL_MEM_READ_ONLY, 12 * problems * rs, "targets");
    ids = create_buffer(CL_MEM_READ_ONLY, problems * sizeof(cl_uint), "problem ids");
    population[0] = create_buffer(CL_MEM_READ_WRITE, pop, "population");
    population[1] = create_buffer(CL_MEM_READ_WRITE, pop, "population");
    control = create_buffer(CL_MEM_READ_ONLY, static_cast<size_t>(1 + u) * problems * sizeof(cl_int), "control");
    errors = create_buffer(CL_MEM_WRITE_ONLY, static_cast<size_t>(m) * problems * sizeof(ChildError), "errors");
    capacity = problems;
  }

  void load(const std::vector<ProblemSetup>& problems) {
    const size_t S = problems.size();
    count = 0;
    current = 0;
    params_sent.clear();  // sent again with the batch's first generation (a failed transfer left it unsure)
    if (S == 0) return;
    ensure_capacity(S);
    count = static_cast<int>(S);  // (after: a batch too big for the device left its count behind)
    std::vector<double> t(12 * S), q(static_cast<size_t>(n) * S);
    std::vector<cl_uint> id(S);
    for (size_t s = 0; s < S; ++s) {
      const ProblemSetup& p = problems[s];
      if (p.start.size() != n)
        throw InputError("start: expected " + std::to_string(n) + " joint values, got " + std::to_string(p.start.size()));
      id[s] = p.id;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) t[static_cast<size_t>(3 * r + c) * S + s] = p.target.linear()(r, c);
        t[static_cast<size_t>(9 + r) * S + s] = p.target.translation()[r] * (1000.0 / length_mm);
      }
      for (int j = 0; j < n; ++j) q[static_cast<size_t>(j) * S + s] = p.start[j] * scale[static_cast<size_t>(j)];
    }
    std::vector<unsigned char> tb, qb;
    to_device_reals(tb, t);
    to_device_reals(qb, q);
    // blocking, once a batch: tb and id are this call's, and a failure below would free them mid-transfer
    write(targets, tb.size(), tb.data(), "targets", true);
    write(ids, S * sizeof(cl_uint), id.data(), "problem ids", true);
    // start joints: child 0 of every problem, one row of S reals per joint
    const size_t buffer_origin[3] = {0, 0, 0}, host_origin[3] = {0, 0, 0};
    const size_t region[3] = {S * rs, static_cast<size_t>(n), 1};
    check(clEnqueueWriteBufferRect(queue.get(), population[0].get(), CL_TRUE, buffer_origin, host_origin, region,
                                   static_cast<size_t>(m) * S * rs, 0, S * rs, 0, qb.data(), 0, nullptr, nullptr),
          "clEnqueueWriteBufferRect", "start joints");
    check(clFinish(queue.get()), "clFinish", "load");
  }

  void evaluate(const GenerationRequest& rq, std::vector<ChildError>& out) {
    const int active = static_cast<int>(rq.active.size());
    out.resize(static_cast<size_t>(active) * static_cast<size_t>(m));
    if (active == 0) return;
    if (rq.children.size() != static_cast<size_t>(m) || rq.parents.size() != static_cast<size_t>(active) * static_cast<size_t>(u))
      throw Error("OpenClBackend::evaluate: request sizes do not match the configuration");
    control_host.resize(static_cast<size_t>(1 + u) * static_cast<size_t>(active));
    for (int i = 0; i < active; ++i) {
      const int slot = rq.active[static_cast<size_t>(i)];
      if (slot < 0 || slot >= count) throw Error("OpenClBackend::evaluate: slot " + std::to_string(slot) + " outside the batch");
      control_host[static_cast<size_t>(i)] = slot;
    }
    for (size_t p = 0; p < rq.parents.size(); ++p) {
      const int parent = rq.parents[p];
      if (parent >= m) throw Error("OpenClBackend::evaluate: parent index " + std::to_string(parent) + " outside 0..m-1");
      control_host[static_cast<size_t>(active) + p] = parent < 0 ? -1 : parent;
    }
    std::vector<double>& pv = params_values;  // reused: no allocation per generation
    pv.resize(4 * static_cast<size_t>(m));
    for (int k = 0; k < m; ++k) {
      const ChildParams& c = rq.children[static_cast<size_t>(k)];
      pv[static_cast<size_t>(k)] = c.gain;
      pv[static_cast<size_t>(m + k)] = c.damping;
      pv[static_cast<size_t>(2 * m + k)] = c.noise;
      pv[static_cast<size_t>(3 * m + k)] = c.chain ? 1.0 : 0.0;
    }
    write(control, control_host.size() * sizeof(cl_int), control_host.data(), "control");
    if (pv != params_sent) {  // they change with the step schedule, not every generation: one transfer fewer
      to_device_reals(params_host, pv);
      write(params, params_host.size(), params_host.data(), "child parameters");
      params_sent = pv;
    }

    const cl_kernel kg = generation.get();
    const char* kn = "evk_generation";
    const cl_int c_count = active, c_stride = count;
    const cl_uint c_gen = static_cast<cl_uint>(rq.generation);
    set_arg(kg, 0, robot.get(), kn);
    set_arg(kg, 1, targets.get(), kn);
    set_arg(kg, 2, ids.get(), kn);
    set_arg(kg, 3, population[current].get(), kn);
    set_arg(kg, 4, population[1 - current].get(), kn);
    set_arg(kg, 5, control.get(), kn);
    set_arg(kg, 6, params.get(), kn);
    set_arg(kg, 7, errors.get(), kn);
    set_arg(kg, 8, c_count, kn);
    set_arg(kg, 9, c_stride, kn);
    set_arg(kg, 10, c_gen, kn);
    set_arg(kg, 11, key0, kn);
    set_arg(kg, 12, key1, kn);
    // one work-item per (problem, family), or per (lanes problems, family)
    const size_t work_items = static_cast<size_t>((active + lanes - 1) / lanes) * static_cast<size_t>(u);
    const size_t global = round_up(work_items, local_size);
    check(clEnqueueNDRangeKernel(queue.get(), kg, 1, nullptr, &global, &local_size, 0, nullptr, nullptr),
          "clEnqueueNDRangeKernel", std::string(kn) + ", " + std::to_string(work_items) + " work-items");
    const size_t items = static_cast<size_t>(active) * static_cast<size_t>(m);
    check(clEnqueueReadBuffer(queue.get(), errors.get(), CL_TRUE, 0, items * sizeof(ChildError), out.data(), 0, nullptr,
                              nullptr),
          "clEnqueueReadBuffer", "errors");
    if (length_mm != 1.0)  // positions in kernel length units: to mm
      for (size_t k = 0; k < items; ++k) out[k].position_mm = static_cast<float>(out[k].position_mm * length_mm);
    current = 1 - current;
  }

  /// Some drivers compile a kernel at its first dispatch (PoCL: once per
  /// work-group size, for grids narrower than 65535 work-items and for wider
  /// ones, with distinct buffers). Empty dispatches here (count 0: every
  /// work-item returns at once) do that in configure(), so that solves are
  /// not charged for it.
  void warm_up() {
    std::vector<Mem> dummy;  // distinct, never dereferenced with count 0
    for (int a = 0; a < 7; ++a) dummy.push_back(create_buffer(CL_MEM_READ_WRITE, 16, "warm-up"));
    const cl_int zero = 0, one = 1;
    const cl_uint none = 0;
    const cl_kernel kg = generation.get();
    const char* kn = "evk_generation";
    set_arg(kg, 0, robot.get(), kn);
    for (cl_uint a = 1; a <= 7; ++a) set_arg(kg, a, dummy[a - 1].get(), kn);
    set_arg(kg, 8, zero, kn);
    set_arg(kg, 9, one, kn);
    set_arg(kg, 10, none, kn);
    set_arg(kg, 11, none, kn);
    set_arg(kg, 12, none, kn);
    for (const size_t global : {local_size, round_up(65536, local_size)})
      check(clEnqueueNDRangeKernel(queue.get(), kg, 1, nullptr, &global, &local_size, 0, nullptr, nullptr),
            "clEnqueueNDRangeKernel", std::string(kn) + " (warm-up)");
    const cl_kernel kq = gather.get();
    for (cl_uint a = 0; a <= 2; ++a) set_arg(kq, a, dummy[a].get(), "evk_gather");
    set_arg(kq, 3, zero, "evk_gather");
    set_arg(kq, 4, one, "evk_gather");
    check(clEnqueueNDRangeKernel(queue.get(), kq, 1, nullptr, &gather_local_size, &gather_local_size, 0, nullptr, nullptr),
          "clEnqueueNDRangeKernel", "evk_gather (warm-up)");
    check(clFinish(queue.get()), "clFinish", "warm-up");
  }

  std::vector<Eigen::VectorXd> gather_joints(const std::vector<std::pair<int, int>>& which) {
    std::vector<Eigen::VectorXd> out;
    if (which.empty()) return out;
    const size_t r = which.size();
    if (r > gather_capacity) {
      gather_which.reset();
      gather_out.reset();
      gather_capacity = 0;
      const size_t cap = std::max<size_t>(r, 256);
      gather_which = create_buffer(CL_MEM_READ_ONLY, 2 * cap * sizeof(cl_int), "gather list");
      gather_out = create_buffer(CL_MEM_WRITE_ONLY, cap * static_cast<size_t>(n) * rs, "gathered joints");
      gather_capacity = cap;
    }
    which_host.resize(2 * r);
    for (size_t i = 0; i < r; ++i) {
      const auto [slot, child] = which[i];
      if (slot < 0 || slot >= count || child < 0 || child >= m)
        throw Error("OpenClBackend::gather_joints: (" + std::to_string(slot) + ", " + std::to_string(child) + ") outside the batch");
      which_host[2 * i] = slot;
      which_host[2 * i + 1] = child;
    }
    write(gather_which, which_host.size() * sizeof(cl_int), which_host.data(), "gather list");
    const cl_kernel kg = gather.get();
    const char* kn = "evk_gather";
    const cl_int c_count = static_cast<cl_int>(r), c_stride = count;
    set_arg(kg, 0, population[current].get(), kn);
    set_arg(kg, 1, gather_which.get(), kn);
    set_arg(kg, 2, gather_out.get(), kn);
    set_arg(kg, 3, c_count, kn);
    set_arg(kg, 4, c_stride, kn);
    // a fixed work-group size: drivers that compile per size (PoCL) compile once
    const size_t global = round_up(r, gather_local_size);
    check(clEnqueueNDRangeKernel(queue.get(), kg, 1, nullptr, &global, &gather_local_size, 0, nullptr, nullptr),
          "clEnqueueNDRangeKernel", kn);
    staging.resize(r * static_cast<size_t>(n) * rs);
    check(clEnqueueReadBuffer(queue.get(), gather_out.get(), CL_TRUE, 0, staging.size(), staging.data(), 0, nullptr, nullptr),
          "clEnqueueReadBuffer", "gathered joints");
    out.reserve(r);
    for (size_t i = 0; i < r; ++i) {
      Eigen::VectorXd v(n);
      for (int j = 0; j < n; ++j) {
        const size_t at = i * static_cast<size_t>(n) + static_cast<size_t>(j);
        double x;
        if (dbl) {
          cl_double d;
          std::memcpy(&d, staging.data() + at * sizeof d, sizeof d);
          x = d;
        } else {
          cl_float f;
          std::memcpy(&f, staging.data() + at * sizeof f, sizeof f);
          x = static_cast<double>(f);
        }
        v[j] = x / scale[static_cast<size_t>(j)];
      }
      out.push_back(std::move(v));
    }
    return out;
  }
};

OpenClBackend::OpenClBackend(const OpenClOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options;
  s.device = select_device(options.device);
  cl_int rc = CL_SUCCESS;
  const cl_context_properties props[] = {CL_CONTEXT_PLATFORM, reinterpret_cast<cl_context_properties>(s.device.platform), 0};
  s.context = Context(clCreateContext(props, 1, &s.device.id, nullptr, nullptr, &rc));
  check(rc, "clCreateContext", s.device.info.name);
  s.queue = Queue(clCreateCommandQueue(s.context.get(), s.device.id, 0, &rc));
  check(rc, "clCreateCommandQueue", s.device.info.name);
}

OpenClBackend::~OpenClBackend() {
  // in a fork()'s child the handles are the parent's: releasing them could
  // wait for the driver's threads, which are not in this process
  if (impl_ && impl_->fork_count != detail::fork_count()) {
    // kept, never destroyed (the vector is never freed), and reachable: no leak for LeakSanitizer to report
    static auto* abandoned = new std::vector<std::unique_ptr<Impl>>;
    abandoned->push_back(std::move(impl_));
  }
}

void OpenClBackend::check_process() const {
  if (impl_->fork_count != detail::fork_count())
    throw DeviceError("the OpenCL backend cannot run in a fork()'s child: its solver was made before the fork, and the "
                      "OpenCL driver's context and threads stay in the parent (a solver made anew in the child may hang in "
                      "the driver too); make OpenCL solvers in processes started afresh (Python: multiprocessing's "
                      "\"spawn\" or \"forkserver\" start method)");
}

std::string OpenClBackend::description() const {
  const Impl& s = *impl_;
  std::string d = "opencl (" + s.device.info.name + ", " + s.device.info.platform;
  if (s.configured) {
    d += s.dbl ? ", double" : ", float";
    if (s.lanes > 1) d += " x" + std::to_string(s.lanes);
  }
  return d + ")";
}

const DeviceInfo& OpenClBackend::device() const { return impl_->device.info; }
bool OpenClBackend::program_from_cache() const { return impl_->from_cache; }
std::size_t OpenClBackend::max_batch() const { return impl_->max_problems; }
std::size_t OpenClBackend::preferred_batch() const {
  if (impl_->device.info.type != "GPU") return Backend::preferred_batch();
  return std::min<std::size_t>(std::max<std::size_t>(impl_->max_problems, 1), std::size_t{1} << 17);
}

Precision OpenClBackend::precision() const { return impl_->dbl ? Precision::Double : Precision::Float; }

void OpenClBackend::configure(const RobotModel& robot, const KernelConfig& config) {
  check_process();
  Impl& s = *impl_;
  s.configured = false;
  kern::check_kernel_config("OpenClBackend", robot, config);
  s.n = robot.dof();
  s.m = config.population;
  s.u = config.parents;
  s.dbl = config.precision == Precision::Double;
  if (s.dbl && !s.device.info.fp64)
    throw DeviceError("--precision double: OpenCL device '" + s.device.info.name +
                      "' has no cl_khr_fp64 (double) support; use --precision float");
  s.rs = s.dbl ? sizeof(cl_double) : sizeof(cl_float);
  s.key0 = static_cast<cl_uint>(config.seed);
  s.key1 = static_cast<cl_uint>(config.seed >> 32);
  s.scale.resize(static_cast<size_t>(s.n));
  for (int j = 0; j < s.n; ++j) s.scale[static_cast<size_t>(j)] = kern::to_kernel_unit(robot, j);
  s.length_mm = kern::kernel_length_mm(robot);

  detail::TextStream opt;  // a host's global locale must not write 1024 as 1.024
  opt << "-cl-std=CL1.2 -DEVK_N=" << s.n << " -DEVK_M=" << s.m << " -DEVK_U=" << s.u
      << " -DEVK_MODIFIED=" << (robot.convention() == DhConvention::Modified ? 1 : 0)
      << " -DEVK_NUMERIC=" << (config.numeric_jacobian ? 1 : 0) << " -DEVK_DOUBLE=" << (s.dbl ? 1 : 0);
  // Lanes: a CPU device (PoCL) gets problems in OpenCL vector types, which it
  // compiles to SIMD instructions (it does not vectorize the scalar kernel
  // across work-items: its control flow is data dependent); a GPU gets one
  // problem per work-item, its own SIMD being the work-items.
  s.lanes = s.options.lanes;
  std::string lanes_from = "OpenClOptions::lanes", lanes_text = std::to_string(s.lanes);
  if (s.lanes == 0) {
    if (const char* env = std::getenv("EVOIK_OPENCL_LANES"); env && *env) {
      lanes_from = "EVOIK_OPENCL_LANES";
      lanes_text = "'" + printable(env) + "'";
      char* end = nullptr;
      const long v = std::strtol(env, &end, 10);
      s.lanes = *end == '\0' && v > 0 && v <= 16 ? static_cast<int>(v) : -1;
    } else {
      s.lanes = s.device.info.type == "CPU" ? (s.dbl ? 4 : 8) : 1;
    }
  }
  // at most 64-byte vectors: PoCL 3.1 crashed running double16 code (7 joints)
  const int max_lanes = s.dbl ? 8 : 16;
  if ((s.lanes != 1 && s.lanes != 2 && s.lanes != 4 && s.lanes != 8 && s.lanes != 16) || s.lanes > max_lanes)
    throw InputError(lanes_from + ": expected " + (s.dbl ? "1, 2, 4 or 8" : "1, 2, 4, 8 or 16") + " problems per work-item in " +
                     (s.dbl ? "double" : "float") + ", found " + lanes_text);
  opt << " -DEVK_W=" << s.lanes;
  // development: options appended as given (e.g. NVIDIA's -cl-nv-verbose,
  // which puts ptxas's register and spill counts in the build log, or
  // -cl-nv-maxrregcount=N); part of the program cache's key
  if (const char* extra = std::getenv("EVOIK_OPENCL_OPTIONS"); extra && *extra) opt << ' ' << extra;
  // float division and sqrt as the C++ side computes them, where the device can
  const auto single = device_value<cl_device_fp_config>(s.device.id, CL_DEVICE_SINGLE_FP_CONFIG, "CL_DEVICE_SINGLE_FP_CONFIG");
  if (!s.dbl && (single & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT)) opt << " -cl-fp32-correctly-rounded-divide-sqrt";
  const auto files = kernel_files();
  const std::string source = expand_includes(files, "generation.cl");
  BuiltProgram built = build_program(s.context.get(), s.device, source, opt.str(), "generation");
  s.from_cache = built.from_cache;
  s.program = std::move(built.program);
  cl_int rc = CL_SUCCESS;
  s.generation = Kernel(clCreateKernel(s.program.get(), "evk_generation", &rc));
  check(rc, "clCreateKernel", "evk_generation");
  s.gather = Kernel(clCreateKernel(s.program.get(), "evk_gather", &rc));
  check(rc, "clCreateKernel", "evk_gather");

  size_t max_wg = 0;
  check(clGetKernelWorkGroupInfo(s.generation.get(), s.device.id, CL_KERNEL_WORK_GROUP_SIZE, sizeof max_wg, &max_wg, nullptr),
        "clGetKernelWorkGroupInfo", "CL_KERNEL_WORK_GROUP_SIZE");
  // 64: measured best on PoCL (32 to 128 within 1 %), a multiple of every GPU's SIMD width
  const int asked = s.options.work_group_size;
  // PoCL keeps a work-group's private arrays on one thread's stack: beyond about
  // 1,600 problems per work-group (work-items x lanes) its kernel crashed
  const size_t cpu_cap = s.device.info.type == "CPU" ? std::max<size_t>(1, 1024 / static_cast<size_t>(s.lanes)) : max_wg;
  if (asked < 0 || static_cast<size_t>(asked) > std::min(max_wg, cpu_cap))
    throw InputError("OpenClOptions::work_group_size: expected 0 (chosen per device) or 1 to " +
                     std::to_string(std::min(max_wg, cpu_cap)) + " on '" + s.device.info.name + "' with " +
                     std::to_string(s.lanes) + " problem(s) per work-item, found " + std::to_string(asked));
  const size_t want = asked > 0 ? static_cast<size_t>(asked) : 64;
  s.local_size = std::max<size_t>(1, std::min({want, max_wg, cpu_cap}));
  check(clGetKernelWorkGroupInfo(s.gather.get(), s.device.id, CL_KERNEL_WORK_GROUP_SIZE, sizeof max_wg, &max_wg, nullptr),
        "clGetKernelWorkGroupInfo", "CL_KERNEL_WORK_GROUP_SIZE");
  s.gather_local_size = std::max<size_t>(1, std::min<size_t>(32, max_wg));

  // device memory: what one problem needs, against the limit and the largest allocation
  const std::uint64_t limit = s.options.memory_limit ? s.options.memory_limit : s.device.info.global_memory / 10 * 9;
  const size_t fixed = 3 * static_cast<size_t>(s.m) * s.rs + (EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * static_cast<size_t>(s.n)) * s.rs;
  const size_t per = s.bytes_per_problem();
  size_t fit = limit > fixed ? static_cast<size_t>((limit - fixed) / per) : 0;
  const size_t pop_per = static_cast<size_t>(s.n) * static_cast<size_t>(s.m) * s.rs;
  if (s.device.info.max_allocation) fit = std::min<size_t>(fit, static_cast<size_t>(s.device.info.max_allocation / pop_per));
  fit = std::min<size_t>(fit, static_cast<size_t>(std::numeric_limits<cl_int>::max()) / (static_cast<size_t>(s.n) * static_cast<size_t>(s.m)));
  s.max_problems = fit;
  if (fit == 0)
    throw DeviceError("OpenCL device '" + s.device.info.name + "': not one problem fits in " + mib(limit) +
                      " (one needs " + mib(fixed + per) + "); raise OpenClOptions::memory_limit or take another device");

  std::vector<unsigned char> rb;
  s.to_device_reals(rb, kern::robot_blob<double>(robot, config.orientation));
  s.robot = s.create_buffer(CL_MEM_READ_ONLY, rb.size(), "robot", rb.data());
  s.params = s.create_buffer(CL_MEM_READ_ONLY, 4 * static_cast<size_t>(s.m) * s.rs, "child parameters");
  s.params_sent.clear();
  s.capacity = 0;
  s.gather_capacity = 0;
  s.count = 0;
  s.warm_up();
  s.configured = true;
}

void OpenClBackend::load(const std::vector<ProblemSetup>& problems) {
  check_process();
  Impl& s = *impl_;
  if (!s.configured) throw Error("OpenClBackend::load before configure");
  try {
    s.load(problems);
  } catch (const OutOfDeviceMemory& e) {
    s.capacity = 0;
    throw s.too_big(problems.size(), e.what());
  }
}

void OpenClBackend::evaluate(const GenerationRequest& request, std::vector<ChildError>& errors) {
  check_process();
  Impl& s = *impl_;
  if (!s.configured) throw Error("OpenClBackend::evaluate before configure");
  try {
    s.evaluate(request, errors);
  } catch (const OutOfDeviceMemory& e) {
    throw s.generation_failed(e);
  }
}

std::vector<Eigen::VectorXd> OpenClBackend::gather_joints(const std::vector<std::pair<int, int>>& slot_child) {
  check_process();
  if (!impl_->configured) throw Error("OpenClBackend::gather_joints before configure");
  return impl_->gather_joints(slot_child);
}

void OpenClBackend::host_parallel_for(int count, const std::function<void(int, int)>& fn) {
  Impl& s = *impl_;
  // no spinning after a job: the next dispatch follows at once, and on a CPU
  // device (PoCL) spinning workers would take its cores
  if (!s.host_pool)
    s.host_pool = std::make_unique<detail::ThreadPool>(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                                                       std::chrono::microseconds{0});
  s.host_pool->parallel_for(count, fn);
}

std::unique_ptr<Backend> make_opencl_backend(const OpenClOptions& options) {
  return std::make_unique<OpenClBackend>(options);
}

}  // namespace evoik
