// The CLI's OpenCL side: `evoik devices`, `evoik solve --backend opencl|auto`,
// and the "no OpenCL platform" error (the ICD loader pointed at an empty
// vendor folder): exit 3 and the install hint.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_process.hpp"
#include "opencl_test_support.hpp"

namespace evoik {
namespace {

using test::Process;
using test::run_evoik;
using json = nlohmann::json;

const char* kHint = "install pocl-opencl-icd or your GPU vendor's OpenCL ICD";

TEST(OpenClCli, NoPlatformIsExitThreeWithTheInstallHint) {
  test::TempDir vendors("no-icd");
  const std::vector<std::pair<std::string, std::string>> env = {{"OCL_ICD_VENDORS", vendors.path().string()}};
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"devices"}, std::vector<std::string>{"devices", "--json"},
        std::vector<std::string>{"solve", "--robot", "puma560", "--target", "500,100,300,0,90,0", "--backend", "opencl"}}) {
    const Process r = run_evoik(args, env);
    EXPECT_EQ(r.code, 3) << r;
    EXPECT_NE(r.err.find(kHint), std::string::npos) << r;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line\n" << r;
    EXPECT_EQ(r.out, "") << r;
  }
  // auto without a platform: threads, and it says so
  const Process a = run_evoik({"solve", "--robot", "puma560", "--target", "500,100,300,0,90,0", "--backend", "auto"}, env);
  EXPECT_EQ(a.code, 0) << a;
  EXPECT_NE(a.err.find("picked threads"), std::string::npos) << a;
}

TEST(OpenClCli, DevicesListsTheDevice) {
  EVOIK_NEED_OPENCL();
  const DeviceInfo& d = *test::opencl_device();
  const Process r = run_evoik({"devices"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find(d.name), std::string::npos) << r;
  EXPECT_NE(r.out.find(d.platform), std::string::npos) << r;
  const Process j = run_evoik({"devices", "--json"});
  ASSERT_EQ(j.code, 0) << j;
  const json list = json::parse(j.out);
  ASSERT_TRUE(list.is_array());
  bool found = false, one_default = false;
  for (const auto& e : list) {
    if (e.at("name") == d.name && e.at("index") == d.index) {
      found = true;
      EXPECT_EQ(e.at("type"), d.type);
      EXPECT_EQ(e.at("compute_units"), d.compute_units);
      EXPECT_EQ(e.at("fp64"), d.fp64);
      EXPECT_EQ(e.at("default"), true);
    }
    one_default = one_default != e.at("default").get<bool>();
  }
  EXPECT_TRUE(found) << j;
  EXPECT_TRUE(one_default) << "exactly one default device\n" << j;
}

TEST(OpenClCli, SolveWithTheOpenClBackend) {
  EVOIK_NEED_OPENCL();
  const Process r = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "opencl", "--json"});
  ASSERT_EQ(r.code, 0) << r;
  const json out = json::parse(r.out);
  EXPECT_EQ(out.at("backend"), "opencl");
  EXPECT_EQ(out.at("converged"), true);
  EXPECT_LE(out.at("position_error_mm").get<double>(), 1.0);
  const Process dbl = run_evoik({"solve", "--robot", "panda", "--target", "0.4,0.1,0.5,0,180,0", "--backend", "opencl", "--precision", "double"});
  if (test::opencl_device()->fp64) {
    EXPECT_EQ(dbl.code, 0) << dbl;
    EXPECT_NE(dbl.out.find("double"), std::string::npos) << dbl;
  } else {
    EXPECT_EQ(dbl.code, 3) << dbl;
  }
  const Process bad = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "opencl", "--device", "99"});
  EXPECT_EQ(bad.code, 3) << bad;
  EXPECT_NE(bad.err.find("--device 99"), std::string::npos) << bad;
  // a threads-backend flag with --backend opencl is bad input (with auto it is not: either may be picked)
  const Process threads = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "opencl", "--threads", "2"});
  EXPECT_EQ(threads.code, 2) << threads;
  EXPECT_NE(threads.err.find("--threads: applies to the threads backend, and the OpenCL backend was chosen"), std::string::npos) << threads;
  const Process zero = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "opencl", "--threads", "0"});
  EXPECT_EQ(zero.code, 0) << "--threads 0 is the default\n" << zero;
  const Process either = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "auto", "--threads", "2", "--precision", "float"});
  EXPECT_EQ(either.code, 0) << either;
  // but auto with --device takes OpenCL whatever is found: --threads 2 cannot apply (it was ignored)
  const Process device = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "auto",
                                    "--device", std::to_string(test::opencl_device()->index), "--threads", "2"});
  EXPECT_EQ(device.code, 2) << device;
  EXPECT_NE(device.err.find("--threads: applies to the threads backend, and the OpenCL backend was chosen"), std::string::npos) << device;
}

TEST(OpenClCli, AutoSaysWhichBackendItPicked) {
  EVOIK_NEED_OPENCL();
  const Process r = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "auto"});
  ASSERT_EQ(r.code, 0) << r;
  const bool gpu = test::opencl_device()->type == "GPU";
  EXPECT_NE(r.err.find(gpu ? "picked opencl" : "picked threads"), std::string::npos) << r;
  // an explicit --device makes auto use OpenCL on it
  const Process d = run_evoik({"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116", "--backend", "auto", "--device",
                               std::to_string(test::opencl_device()->index)});
  ASSERT_EQ(d.code, 0) << d;
  EXPECT_NE(d.err.find("picked opencl"), std::string::npos) << d;
}

// Development knobs: $EVOIK_OPENCL_OPTIONS reaches the kernel build (and its
// cache key), $EVOIK_OPENCL_BUILD_LOG=1 prints the log of each build from source.
TEST(OpenClCli, BuildOptionsAndBuildLogFromTheEnvironment) {
  EVOIK_NEED_OPENCL();
  test::TempDir cache("options-cache");
  const std::vector<std::string> solve = {"solve", "--robot", "puma560", "--target", "351.4,-55.6,-395.5,-138,64,-116",
                                          "--backend", "opencl", "--json"};
  auto env = [&](const std::string& options) {
    return std::vector<std::pair<std::string, std::string>>{{"EVOIK_CACHE_DIR", cache.path().string()},
                                                            {"EVOIK_OPENCL_OPTIONS", options},
                                                            {"EVOIK_OPENCL_BUILD_LOG", "1"}};
  };
  // a macro that turns the kernel's name into a number: a failed build on every compiler
  // (an unknown -cl- option might be ignored by some drivers)
  const Process bad = run_evoik(solve, env("-Devk_generation=1"));
  EXPECT_EQ(bad.code, 3) << bad;
  EXPECT_NE(bad.err.find("-Devk_generation=1"), std::string::npos) << bad;
  EXPECT_NE(bad.err.find("; build log:\n  "), std::string::npos) << "the log's lines as the compiler wrote them, indented\n" << bad;
  EXPECT_EQ(bad.err.find("\\x0a"), std::string::npos) << "(it was one line of \\x0a)\n" << bad;
  EXPECT_EQ(bad.out, "") << bad;
  const Process first = run_evoik(solve, env("-DEVK_TEST_EXTRA=1"));
  ASSERT_EQ(first.code, 0) << first;
  EXPECT_NE(first.err.find("build log of generation"), std::string::npos) << first;
  EXPECT_NE(first.err.find("-DEVK_TEST_EXTRA=1"), std::string::npos) << first;
  const Process cached = run_evoik(solve, env("-DEVK_TEST_EXTRA=1"));
  ASSERT_EQ(cached.code, 0) << cached;
  EXPECT_EQ(cached.err.find("build log of generation"), std::string::npos) << "loaded from the cache\n" << cached;
  EXPECT_EQ(json::parse(cached.out).at("joints"), json::parse(first.out).at("joints"));
  const Process other = run_evoik(solve, env("-DEVK_TEST_EXTRA=2"));  // other options: another program
  ASSERT_EQ(other.code, 0) << other;
  EXPECT_NE(other.err.find("-DEVK_TEST_EXTRA=2"), std::string::npos) << other;
}

}  // namespace
}  // namespace evoik
