// The kernels' per-child math (kernels/evk_math.h) compiled by the OpenCL
// device in float, against the double Eigen reference (kinematics.hpp):
// forward kinematics, the analytic and eq. (4) Jacobians, and the damped
// (pseudo-)inverse step, for every catalog robot. A small test kernel calls
// the evk_* functions with a run-time joint count and the robot blob as a
// __constant argument (generation.cl has them as build options).
#include <gtest/gtest.h>

#include <cfloat>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"
#include "kernel_math.hpp"
#include "opencl/cl_util.hpp"
#include "opencl/device.hpp"
#include "opencl/program.hpp"
#include "opencl_test_support.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

using namespace opencl;

const char* kTestKernels = R"CL(
typedef float evk_real;
#include "evk_math.h"

/* out per configuration: T_base_tool (R row-major 9, p mm 3), analytic J (6n), eq. (4) J (6n) */
__kernel void evk_test_fk(__constant evk_real* robot, int n, int modified, __global const evk_real* q,
                          __global evk_real* out) {
  const int g = (int)get_global_id(0);
  evk_real qq[EVK_MAX_JOINTS];
  for (int j = 0; j < n; ++j) qq[j] = q[g * n + j];
  __global evk_real* o = out + g * (12 + 12 * n);
  evk_frame T, T2;
  evk_fk(robot, n, modified, qq, &T);
  for (int i = 0; i < 9; ++i) o[i] = T.r[i];
  for (int i = 0; i < 3; ++i) o[9 + i] = T.p[i];
  evk_real J[6 * EVK_MAX_JOINTS];
  evk_fk_jacobian(robot, n, modified, qq, &T2, J);
  for (int c = 0; c < 6 * n; ++c) o[12 + c] = J[c];
  evk_fk_numeric_jacobian(robot, n, modified, qq, &T2, J);
  for (int c = 0; c < 6 * n; ++c) o[12 + 6 * n + c] = J[c];
}

/* dq = evk_damped_step(J, e, l2) per system */
__kernel void evk_test_damped(int n, __global const evk_real* Jg, __global const evk_real* eg,
                              __global const evk_real* l2, __global evk_real* dq) {
  const int g = (int)get_global_id(0);
  evk_real J[6 * EVK_MAX_JOINTS], e[6], d[EVK_MAX_JOINTS];
  for (int c = 0; c < 6 * n; ++c) J[c] = Jg[g * 6 * n + c];
  for (int r = 0; r < 6; ++r) e[r] = eg[g * 6 + r];
  evk_damped_step(n, J, e, l2[g], d);
  for (int j = 0; j < n; ++j) dq[g * n + j] = d[j];
}
)CL";

/// A context, queue and the test program on the default device.
struct TestDevice {
  DeviceRef device;
  Context context;
  Queue queue;
  Program program;

  TestDevice() {
    device = select_device("");
    cl_int rc = CL_SUCCESS;
    context = Context(clCreateContext(nullptr, 1, &device.id, nullptr, nullptr, &rc));
    check(rc, "clCreateContext");
    queue = Queue(clCreateCommandQueue(context.get(), device.id, 0, &rc));
    check(rc, "clCreateCommandQueue");
    auto files = kernel_files();
    files["evk_test.cl"] = kTestKernels;
    program = build_program(context.get(), device, expand_includes(files, "evk_test.cl"), "-cl-std=CL1.2", "test").program;
  }

  Mem buffer(const std::vector<float>& data, size_t size = 0) {
    cl_int rc = CL_SUCCESS;
    const size_t bytes = std::max<size_t>(1, size ? size : data.size()) * sizeof(float);
    Mem m(clCreateBuffer(context.get(), CL_MEM_READ_WRITE | (data.empty() ? 0 : CL_MEM_COPY_HOST_PTR), bytes,
                         data.empty() ? nullptr : const_cast<float*>(data.data()), &rc));
    check(rc, "clCreateBuffer");
    return m;
  }

  std::vector<float> read(const Mem& m, size_t count) {
    std::vector<float> v(count);
    check(clEnqueueReadBuffer(queue.get(), m.get(), CL_TRUE, 0, count * sizeof(float), v.data(), 0, nullptr, nullptr),
          "clEnqueueReadBuffer");
    return v;
  }

  void run(cl_kernel k, size_t items) {
    check(clEnqueueNDRangeKernel(queue.get(), k, 1, nullptr, &items, nullptr, 0, nullptr, nullptr), "clEnqueueNDRangeKernel");
    check(clFinish(queue.get()), "clFinish");
  }

  Kernel kernel(const char* name) {
    cl_int rc = CL_SUCCESS;
    Kernel k(clCreateKernel(program.get(), name, &rc));
    check(rc, "clCreateKernel", name);
    return k;
  }
};

TestDevice& test_device() {
  static TestDevice d;
  return d;
}

using test::random_joints;

/// The Jacobian in the kernels' scaled units: rows mm and deg per joint unit
/// (deg for revolute, mm for prismatic), from the SI geometric Jacobian.
Eigen::MatrixXd scaled_jacobian(const RobotModel& r, const Eigen::VectorXd& q) {
  Eigen::MatrixXd J = geometric_jacobian(r, q);
  for (int c = 0; c < r.dof(); ++c) {
    if (r.joint(c).type == JointType::Revolute) {
      J.block<3, 1>(0, c) *= 1000.0 * M_PI / 180.0;  // m/rad -> mm/deg; rows 3-5: rad/rad = deg/deg
    } else {
      J.block<3, 1>(3, c) *= 180.0 / M_PI / 1000.0;  // rad/m -> deg/mm (zero)
    }
  }
  return J;
}

/// evk_damped_step's definition in double: Marquardt damping mu diag(A) + 1e-9 trace(A) I.
Eigen::VectorXd damped_step(const Eigen::MatrixXd& J, const Eigen::VectorXd& e, double l2) {
  const int n = static_cast<int>(J.cols());
  const double mu = std::max(l2, 1e-9);
  if (n >= 6) {
    Eigen::MatrixXd A = J * J.transpose();
    const double tr = A.trace();
    for (int i = 0; i < 6; ++i) A(i, i) += mu * A(i, i) + 1e-9 * tr;
    return J.transpose() * A.llt().solve(e);
  }
  Eigen::MatrixXd A = J.transpose() * J;
  const double tr = A.trace();
  for (int i = 0; i < n; ++i) A(i, i) += mu * A(i, i) + 1e-9 * tr;
  return A.llt().solve(J.transpose() * e);
}

class OpenClKernel : public ::testing::TestWithParam<std::string> {};

TEST_P(OpenClKernel, ForwardKinematicsAndJacobiansMatchTheReference) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = test::robot_named(GetParam());
  const int n = r.dof(), count = 16;
  std::mt19937_64 rng(31337);
  std::vector<Eigen::VectorXd> qs;
  std::vector<float> q_kernel;
  for (int i = 0; i < count; ++i) {
    qs.push_back(random_joints(r, rng));
    for (int j = 0; j < n; ++j) q_kernel.push_back(static_cast<float>(qs.back()[j] * kern::to_kernel_unit(r, j)));
  }
  TestDevice& d = test_device();
  Mem robot = d.buffer(kern::robot_blob<float>(r));
  Mem q = d.buffer(q_kernel);
  const size_t per = static_cast<size_t>(12 + 12 * n);
  Mem out = d.buffer({}, per * count);
  Kernel k = d.kernel("evk_test_fk");
  const cl_int cn = n, modified = r.convention() == DhConvention::Modified;
  set_arg(k.get(), 0, robot.get(), "evk_test_fk");
  set_arg(k.get(), 1, cn, "evk_test_fk");
  set_arg(k.get(), 2, modified, "evk_test_fk");
  set_arg(k.get(), 3, q.get(), "evk_test_fk");
  set_arg(k.get(), 4, out.get(), "evk_test_fk");
  d.run(k.get(), static_cast<size_t>(count));
  const std::vector<float> o = d.read(out, per * count);
  for (int i = 0; i < count; ++i) {
    const float* v = o.data() + per * static_cast<size_t>(i);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) T.linear()(a, b) = v[3 * a + b];
      T.translation()[a] = v[9 + a] / 1000.0;
    }
    // float: a few ulps of positions up to 3 m and of unit vectors
    EXPECT_POSE_NEAR(T, tool_pose(r, qs[static_cast<size_t>(i)]), 5e-6, 2e-6) << "configuration " << i;
    const Eigen::MatrixXd ref = scaled_jacobian(r, qs[static_cast<size_t>(i)]);
    Eigen::MatrixXd J(6, n), Jn(6, n);
    for (int c = 0; c < n; ++c)
      for (int row = 0; row < 6; ++row) {
        J(row, c) = v[12 + 6 * c + row];
        Jn(row, c) = v[12 + 6 * n + 6 * c + row];
      }
    const double scale = 1.0 + ref.cwiseAbs().maxCoeff();
    EXPECT_MATRIX_NEAR(J, ref, 2e-6 * scale) << "analytic Jacobian, configuration " << i;
    // eq. (4): forward differences of 0.01 deg (or mm) in float: truncation, and in
    // the position rows cancellation of two float tool positions (mm, up to the
    // reach bound) over 0.01
    const double cancellation = 2 * FLT_EPSILON * r.reach_bound() * 1000.0 / 0.01;
    EXPECT_MATRIX_NEAR(Jn.topRows(3), ref.topRows(3), 2e-3 * scale + cancellation) << "eq. (4) Jacobian, position rows, configuration " << i;
    EXPECT_MATRIX_NEAR(Jn.bottomRows(3), ref.bottomRows(3), 2e-3 * scale) << "eq. (4) Jacobian, rotation rows, configuration " << i;
  }
}

TEST_P(OpenClKernel, DampedStepMatchesAnEigenSolve) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = test::robot_named(GetParam());
  const int n = r.dof();
  std::mt19937_64 rng(4711);
  std::vector<Eigen::MatrixXd> Js;
  std::vector<Eigen::VectorXd> es;
  std::vector<float> Jk, ek, l2k;
  const double dampings[] = {1e-4, 1e-3, 1e-2, 1e-1, 1.0};
  for (int i = 0; i < 20; ++i) {
    Js.push_back(scaled_jacobian(r, random_joints(r, rng)));
    Eigen::VectorXd e(6);
    for (int k = 0; k < 6; ++k) e[k] = std::uniform_real_distribution<double>(-5, 5)(rng);
    es.push_back(e);
    for (int c = 0; c < n; ++c)
      for (int row = 0; row < 6; ++row) Jk.push_back(static_cast<float>(Js.back()(row, c)));
    for (int k = 0; k < 6; ++k) ek.push_back(static_cast<float>(e[k]));
    l2k.push_back(static_cast<float>(dampings[i % 5]));
  }
  TestDevice& d = test_device();
  Mem J = d.buffer(Jk), e = d.buffer(ek), l2 = d.buffer(l2k), dq = d.buffer({}, static_cast<size_t>(n) * 20);
  Kernel k = d.kernel("evk_test_damped");
  const cl_int cn = n;
  set_arg(k.get(), 0, cn, "evk_test_damped");
  set_arg(k.get(), 1, J.get(), "evk_test_damped");
  set_arg(k.get(), 2, e.get(), "evk_test_damped");
  set_arg(k.get(), 3, l2.get(), "evk_test_damped");
  set_arg(k.get(), 4, dq.get(), "evk_test_damped");
  d.run(k.get(), 20);
  const std::vector<float> got = d.read(dq, static_cast<size_t>(n) * 20);
  for (int i = 0; i < 20; ++i) {
    // the float Jacobian is the kernel's input: solve the same system in double
    Eigen::MatrixXd Jf(6, n);
    for (int c = 0; c < n; ++c)
      for (int row = 0; row < 6; ++row) Jf(row, c) = Jk[static_cast<size_t>(6 * n * i + 6 * c + row)];
    const Eigen::VectorXd ref = damped_step(Jf, es[static_cast<size_t>(i)].cast<float>().cast<double>(), l2k[static_cast<size_t>(i)]);
    Eigen::VectorXd v(n);
    for (int j = 0; j < n; ++j) v[j] = got[static_cast<size_t>(n * i + j)];
    // float Cholesky of a system damped by mu >= 1e-4: condition <= ~1e4
    EXPECT_MATRIX_NEAR(v, ref, 2e-3 * (1.0 + ref.cwiseAbs().maxCoeff())) << "system " << i << ", l2 " << l2k[static_cast<size_t>(i)];
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, OpenClKernel, ::testing::ValuesIn(catalog_names()), test::StringParamName());
INSTANTIATE_TEST_SUITE_P(RandomChains, OpenClKernel,
                         ::testing::Values("random1-0", "random2-1", "random3-2", "random5-3", "random6-4", "random7-5", "random8-6",
                                           "random12-7", "random32-8"),
                         test::StringParamName());

}  // namespace
}  // namespace evoik
