// The kernel GPUs run (one problem per work-item, EVK_W = 1) under Oclgrind,
// an OpenCL device simulator that checks every access of every work-item
// against its buffer's bounds, reports data races between work-items and
// misuse of the OpenCL API. No GPU is attached to the machines these tests run
// on: this is the check that the GPU kernel, the host's buffers and its calls
// fit together, on the kernel's main paths (analytic and eq. (4) Jacobians,
// inverse, left and right pseudo-inverse, both D-H conventions, a prismatic
// joint, float, and double on the Scara, z-axis and position-only targets,
// random restarts, several solutions, a batch with invalid rows and partly
// filled work-groups, the GPU tuning switches).
// Each answer is also compared
// with PoCL running the same scalar kernel (EVOIK_OPENCL_LANES=1).
//
// Oclgrind 21.10 (Debian 12) limits what it can check:
// - the vector kernels (EVK_W > 1, what CPU devices run) are checked for
//   memory errors only: Oclgrind computes `!` of an integer vector as x ^ 1
//   instead of (x == 0 ? -1 : 0), so their lane masks, and the answers, come
//   out wrong there (PoCL computes them as the OpenCL C specification says);
// - no --uninitialized: it counts a buffer written at an offset
//   (clEnqueueWriteBuffer with offset > 0, clEnqueueWriteBufferRect) as
//   uninitialised, which is how the start joints reach the population.
//
// Without oclgrind on the PATH these tests skip; with EVOIK_REQUIRE_OPENCL=1
// (CI) they fail instead.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "batch_test_support.hpp"
#include "cli_process.hpp"
#include "opencl_test_support.hpp"

namespace evoik {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using test::Process;
using test::read_text;
using test::run_evoik;
using test::shell_quote;
using test::TempDir;
using Env = std::vector<std::pair<std::string, std::string>>;

bool have_oclgrind() { return std::system("command -v oclgrind >/dev/null 2>&1") == 0; }

#define EVOIK_NEED_OCLGRIND()                                                                                     \
  do {                                                                                                            \
    EVOIK_NEED_OPENCL(); /* the PoCL reference */                                                                 \
    if (!have_oclgrind()) {                                                                                       \
      if (test::opencl_required()) FAIL() << "EVOIK_REQUIRE_OPENCL=1 but oclgrind is not on the PATH (apt-get install oclgrind)"; \
      GTEST_SKIP() << "oclgrind is not on the PATH (apt-get install oclgrind)";                                   \
    }                                                                                                             \
  } while (0)

struct Checked {
  Process run;
  std::string log;  // what Oclgrind reported: empty when it found nothing
};

/// The CLI under `oclgrind --check-api --data-races`, with a fresh program
/// cache (so that the kernels are built from source there), `env` set.
Checked under_oclgrind(const std::vector<std::string>& args, const Env& env = {}) {
  TempDir dir("oclgrind");
  std::string prefix = "EVOIK_CACHE_DIR=" + shell_quote((dir / "cache").string()) + " ";
  for (const auto& [name, value] : env) prefix += name + "=" + shell_quote(value) + " ";
  prefix += "oclgrind --check-api --data-races --log " + shell_quote((dir / "log").string()) + " ";
  Checked c;
  c.run = run_evoik(args, {}, prefix);
  c.log = fs::exists(dir / "log") ? read_text(dir / "log") : std::string();
  return c;
}

/// The same command on the default device (PoCL in tests), scalar kernel.
Process on_pocl(const std::vector<std::string>& args, Env env = {}) {
  TempDir dir("pocl-ref");
  env.push_back({"EVOIK_OPENCL_LANES", "1"});
  env.push_back({"EVOIK_CACHE_DIR", (dir / "cache").string()});
  return run_evoik(args, env);
}

std::string log_head(const std::string& log) { return log.substr(0, 4000); }

struct SolveCase {
  std::string name;
  std::vector<std::string> args;  // after `solve --backend opencl --json`
  int code;                       // expected exit code
  double joint_tol;               // robot units, where the generation counts agree
  Env env = {};                   // more settings for both runs
};

void PrintTo(const SolveCase& c, std::ostream* os) { *os << c.name; }

class OclgrindSolve : public ::testing::TestWithParam<SolveCase> {};

TEST(Oclgrind, TheSimulatorIsTheDevice) {
  EVOIK_NEED_OCLGRIND();
  const Checked g = under_oclgrind({"devices"});
  EXPECT_EQ(g.log, "") << log_head(g.log);
  EXPECT_EQ(g.run.code, 0) << g.run;
  EXPECT_NE(g.run.out.find("Oclgrind Simulator"), std::string::npos) << g.run;
}

TEST_P(OclgrindSolve, SolveHasNoMemoryErrorsRacesOrApiMisuseAndAgreesWithPocl) {
  EVOIK_NEED_OCLGRIND();
  std::vector<std::string> args = {"solve", "--backend", "opencl", "--json"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  Env env = GetParam().env;
  env.push_back({"EVOIK_OPENCL_LANES", "1"});
  const Checked g = under_oclgrind(args, env);
  EXPECT_EQ(g.log, "") << "Oclgrind found:\n" << log_head(g.log) << "\n" << g.run;
  ASSERT_EQ(g.run.code, GetParam().code) << g.run;
  const Process p = on_pocl(args, GetParam().env);
  ASSERT_EQ(p.code, GetParam().code) << p;
  const json a = json::parse(g.run.out), b = json::parse(p.out);
  EXPECT_EQ(a["status"], b["status"]) << g.run << "\n" << p;
  EXPECT_EQ(a["generations"], b["generations"]) << g.run << "\n" << p;
  ASSERT_EQ(a["joints"].size(), b["joints"].size());
  if (a["generations"] == b["generations"]) {
    for (size_t j = 0; j < a["joints"].size(); ++j)
      EXPECT_NEAR(a["joints"][j].get<double>(), b["joints"][j].get<double>(), GetParam().joint_tol)
          << "joint " << j + 1 << "\n" << g.run << "\n" << p;
  }
  if (a.contains("solutions") || b.contains("solutions")) {
    EXPECT_EQ(a["solutions"].size(), b["solutions"].size()) << g.run << "\n" << p;
  }
}

// Targets: Table II rows and the FK of chosen joints (panda: q = 0.3, -0.5,
// 0.2, -2, 0.4, 1.8, 0.5 rad), so that each converges in a few generations.
INSTANTIATE_TEST_SUITE_P(
    GpuKernel, OclgrindSolve,
    ::testing::Values(
        SolveCase{"Puma6JointInverseFloat", {"--robot", "puma560", "--target", "-280,360,700,30,15,-60"}, 0, 1e-3},
        SolveCase{"KukaSeveralSolutions", {"--robot", "kuka", "--target", "-560,730,1300,45,-30,30", "--solutions", "4"}, 0, 1e-3},
        SolveCase{"PandaModifiedRightPseudoInverse",
                  {"--robot", "panda", "--target", "0.3396,0.2497,0.6815,-0.0645,-0.0996,-2.7331"}, 0, 1e-4},
        // numeric Jacobian and noise: log/sin/cos may round differently, steps amplify it
        SolveCase{"PandaPaperMethodNumericJacobian",
                  {"--robot", "panda", "--target", "0.3396,0.2497,0.6815,-0.0645,-0.0996,-2.7331", "--method", "paper",
                   "--max-generations", "100"},
                  0, 1e-2},
        SolveCase{"ScaraPrismaticLeftPseudoInverseDouble",
                  {"--robot", "scara", "--target", "300,200,-200,30,0,180", "--precision", "double"}, 0, 1e-6},
        // the GPU tuning switches (bench/gpu-check.sh times them)
        SolveCase{"PumaInlinedAndUnrolled", {"--robot", "puma560", "--target", "-280,360,700,30,15,-60"}, 0, 1e-3,
                  {{"EVOIK_OPENCL_OPTIONS", "-DEVK_INLINE=1 -DEVK_UNROLL=1"}}},
        SolveCase{"KukaToolZAxisOnly",
                  {"--robot", "kuka", "--target", "-560,730,1300,45,-30,100", "--orientation", "z-axis"}, 0, 1e-3},
        SolveCase{"PumaPositionOnly", {"--robot", "puma560", "--target", "300,-200,500", "--orientation", "none"}, 0, 1e-3},
        SolveCase{"Pa10SevenJoints", {"--robot", "pa10-7c", "--target", "300,200,500,10,20,30"}, 0, 1e-3},
        SolveCase{"Ur5UnreachableGivesABestPose", {"--robot", "ur5", "--target", "3,0,0,0,0,0", "--max-generations", "60"}, 1, 1e-3}),
    [](const ::testing::TestParamInfo<SolveCase>& i) { return i.param.name; });

TEST(Oclgrind, GpuKernelBatchHasNoMemoryErrorsAndAgreesWithPocl) {
  EVOIK_NEED_OCLGRIND();
  TempDir dir("oclgrind-batch");
  std::vector<std::string> rows = test::target_rows(37, 11);
  rows[5] = "1,2,3";                                // invalid: column count
  rows[20] = "5000,0,0,0,0,0";                      // unreachable
  rows[30] += ",10,-20,30,40,50,60";                // its own start
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  // chunks of 16 and a last one of 5: the work-groups are partly filled, and problems finish at different generations
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out", (dir / out).string(),
                                    "--backend", "opencl", "--chunk", "16", "--max-generations", "60", "--solutions", "2"};
  };
  const Checked g = under_oclgrind(args("grind.csv"), {{"EVOIK_OPENCL_LANES", "1"}});
  EXPECT_EQ(g.log, "") << "Oclgrind found:\n" << log_head(g.log) << "\n" << g.run;
  EXPECT_EQ(g.run.code, 1) << "the unreachable row\n" << g.run;
  const Process p = on_pocl(args("pocl.csv"));
  EXPECT_EQ(p.code, 1) << p;
  const auto a = test::read_csv(dir / "grind.csv"), b = test::read_csv(dir / "pocl.csv");
  ASSERT_EQ(a.size(), b.size()) << read_text(dir / "grind.csv") << "\n" << read_text(dir / "pocl.csv");
  ASSERT_GT(a.size(), 38u) << "a line per solution: more lines than rows";
  for (size_t i = 1; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size()) << "line " << i;
    for (size_t f = 0; f < 4; ++f) EXPECT_EQ(a[i][f], b[i][f]) << "line " << i << " field " << f;  // index, solution, converged, generations
    if (a[i][2] == "invalid" || a[i][3] != b[i][3]) continue;
    for (size_t f = 4; f < 10; ++f) EXPECT_NEAR(std::stod(a[i][f]), std::stod(b[i][f]), 1e-3) << "line " << i << " field " << f;
  }
}

TEST(Oclgrind, VectorKernelsHaveNoMemoryErrors) {
  EVOIK_NEED_OCLGRIND();
  TempDir dir("oclgrind-lanes");
  std::vector<std::string> rows = test::target_rows(13, 5);
  rows[4] = "5000,0,0,0,0,0";
  test::write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  // 13 problems: two 8-lane work-items, the second with 3 lanes past the last problem
  for (const auto& [lanes, precision] : std::vector<std::pair<std::string, std::string>>{{"8", "float"}, {"4", "double"}}) {
    const Checked g = under_oclgrind({"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                                      (dir / "out.csv").string(), "--backend", "opencl", "--precision", precision,
                                      "--max-generations", "8"},
                                     {{"EVOIK_OPENCL_LANES", lanes}});
    EXPECT_EQ(g.log, "") << lanes << " lanes, " << precision << ": Oclgrind found:\n" << log_head(g.log) << "\n" << g.run;
    EXPECT_TRUE(g.run.code == 0 || g.run.code == 1) << g.run;
  }
}

// The check can fail: a kernel that reads one target value past its problem's
// (past the buffer for the last problem) is reported.
TEST(Oclgrind, AnOutOfBoundsReadIsReported) {
  EVOIK_NEED_OCLGRIND();
  TempDir dir("oclgrind-oob");
  std::string source = read_text(fs::path(EVOIK_SOURCE_DIR) / "kernels" / "generation.cl");
  const std::string read = "tmp[v] = targets[c * stride + lane_slot[v]];";
  const size_t at = source.find(read);
  ASSERT_NE(at, std::string::npos) << "generation.cl no longer reads the targets as this test expects";
  source.replace(at, read.size(), "tmp[v] = targets[c * stride + lane_slot[v] + 1];");
  fs::create_directories(dir / "kernels");
  std::ofstream(dir / "kernels" / "generation.cl") << source;
  const Checked g = under_oclgrind({"solve", "--robot", "puma560", "--target", "-280,360,700,30,15,-60", "--backend", "opencl",
                                    "--max-generations", "2"},
                                   {{"EVOIK_OPENCL_LANES", "1"}, {"EVOIK_KERNEL_DIR", (dir / "kernels").string()}});
  EXPECT_NE(g.log.find("Invalid read"), std::string::npos) << log_head(g.log) << "\n" << g.run;
}

}  // namespace
}  // namespace evoik
