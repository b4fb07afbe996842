// evoik batch: CSV in, CSV out, streamed in chunks; on the threads backend,
// and on OpenCL where a device exists.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "batch_test_support.hpp"
#include "cli_process.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "test_helpers.hpp"
#if EVOIK_HAS_OPENCL
#include "opencl_test_support.hpp"
#endif

namespace evoik {
namespace {

namespace fs = std::filesystem;
using test::Process;
using test::read_text;
using test::run_evoik;
using test::read_csv;
using test::target_rows;
using test::TempDir;
using test::write_file;

constexpr double kDeg = M_PI / 180.0;

/// The names in a folder, sorted (temporaries included: they start with '.').
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

const std::string kHeader = "index,converged,generations,q1,q2,q3,q4,q5,q6,position_error_mm,orientation_error_deg";

// --rotation quat-xyzw / quat-wxyz: 7 columns (7 + n with start joints); the
// same targets in both orders give the same answers, each reaching its pose by
// the reference FK; a row whose quaternion is not a unit one is invalid.
TEST(BatchCliRotation, QuaternionRowsInBothOrders) {
  TempDir dir("batch-quat");
  const RobotModel r = load_catalog_robot("puma560");
  std::vector<Eigen::Isometry3d> poses;
  (void)target_rows(6, 71, &poses);
  std::vector<std::string> xyzw, wxyz;
  for (const Eigen::Isometry3d& T : poses) {
    xyzw.push_back(test::quaternion_row(r, T));
    wxyz.push_back(test::quaternion_row(r, T, true));
  }
  // row 4: the pose of known joints, started there: the answer is those joints, in one generation
  const Eigen::VectorXd known = (Eigen::VectorXd(6) << 10, -20, 30, 40, 50, 60).finished();
  poses[4] = tool_pose(r, known * kDeg);
  xyzw[4] = test::quaternion_row(r, poses[4]) + ",10,-20,30,40,50,60";
  wxyz[4] = test::quaternion_row(r, poses[4], true) + ",10,-20,30,40,50,60";
  xyzw.push_back(test::quaternion_row(r, poses[0]) + ",0,0,0,0,0,500");  // a start outside the limits
  wxyz.push_back(test::quaternion_row(r, poses[0], true) + ",0,0,0,0,0,500");
  xyzw.insert(xyzw.begin() + 2, "100,200,300,0,0,0,0");  // no rotation at all
  wxyz.insert(wxyz.begin() + 2, "100,200,300,2,0,0,0");  // twice a unit quaternion
  write_file(dir / "xyzw.csv", "x,y,z,qx,qy,qz,qw", xyzw);
  write_file(dir / "wxyz.csv", "x,y,z,qw,qx,qy,qz", wxyz);
  const Process a = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "xyzw.csv").string(), "--out", (dir / "a.csv").string(),
                               "--rotation", "quat-xyzw", "--threads", "2"});
  const Process b = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "wxyz.csv").string(), "--out", (dir / "b.csv").string(),
                               "--rotation", "quat-wxyz", "--threads", "2"});
  EXPECT_EQ(a.code, 0) << a;
  EXPECT_EQ(b.code, 0) << b;
  EXPECT_NE(a.err.find("xyzw.csv:4: expected a unit quaternion (qx,qy,qz,qw, norm 1 within 0.001), found norm 0"), std::string::npos) << a;
  EXPECT_NE(b.err.find("wxyz.csv:4: expected a unit quaternion (qw,qx,qy,qz, norm 1 within 0.001), found norm 2"), std::string::npos) << b;
  const auto ra = read_csv(dir / "a.csv"), rb = read_csv(dir / "b.csv");
  ASSERT_EQ(ra.size(), 9u);
  ASSERT_EQ(rb.size(), 9u);
  EXPECT_EQ(ra[3][1], "invalid");
  EXPECT_EQ(rb[3][1], "invalid");
  EXPECT_EQ(ra[8][1], "invalid");
  EXPECT_NE(a.err.find("xyzw.csv:9: expected q6 within [-266, 266] deg, found 500"), std::string::npos) << a;
  EXPECT_EQ(ra[6][2], "0") << "row 5 starts at its answer: the start itself, in generation 0";
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(std::stod(ra[6][static_cast<size_t>(3 + j)]), known[j], 1e-9) << "q" << j + 1;
  for (size_t i = 1; i < ra.size() - 1; ++i) {
    if (i == 3) continue;
    EXPECT_EQ(ra[i], rb[i]) << "row " << i - 1 << ": the same quaternion in either order";
    ASSERT_EQ(ra[i][1], "true") << "row " << i - 1;
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = std::stod(ra[i][static_cast<size_t>(3 + j)]) * kDeg;
    EXPECT_POSE_NEAR(tool_pose(r, q), poses[i < 3 ? i - 1 : i - 2], 1e-3 * 1.001, 0.5 * kDeg * 1.001) << "row " << i - 1;
  }
  // a header naming the other order is refused: its quaternions would be read as other rotations (exit 2, no output)
  const auto refused = [&](const fs::path& in, const std::string& says) {
    const Process p = run_evoik({"batch", "--robot", "puma560", "--targets", in.string(), "--out", (dir / "s.csv").string(), "--rotation",
                                 "quat-xyzw"});
    EXPECT_EQ(p.code, 2) << p;
    EXPECT_NE(p.err.find(says), std::string::npos) << p;
    EXPECT_FALSE(fs::exists(dir / "s.csv"));
  };
  // (it said "expected ... 7 columns ..., found 7 in ...", which read as a count's error; a review)
  refused(dir / "wxyz.csv", "wxyz.csv:1: expected the pose columns of --rotation quat-xyzw (x,y,z,qx,qy,qz,qw), found those of "
                            "--rotation quat-wxyz in 'x,y,z,qw,qx,qy,qz': give --rotation quat-wxyz, or name the columns as they are");
  // quoted names too, as Python's csv.QUOTE_NONNUMERIC writes them (they were taken, and the rotations misread)
  std::string rows = read_text(dir / "wxyz.csv");
  rows = "\"x\",\"y\",\"z\",\" qw\",\"qx\",\"QY\",\"qz\"" + rows.substr(rows.find('\n'));
  write_file(dir / "quoted.csv", rows, {});
  refused(dir / "quoted.csv", "found those of --rotation quat-wxyz in ");
  // the quaternion's order by its parts' names, whatever the position's names and the parts' prefix (only the
  // exact headers were known: px,py,pz,qw,qx,qy,qz was read as xyzw, identity as a half turn; a review)
  const std::string body = rows.substr(rows.find('\n'));
  for (const char* header : {"px,py,pz,qw,qx,qy,qz", "x,y,z,quat_w,quat_x,quat_y,quat_z", "pos_x,pos_y,pos_z,W,X,Y,Z"}) {
    write_file(dir / "named.csv", header + body, {});
    refused(dir / "named.csv", "found those of --rotation quat-wxyz in '" + std::string(header) + "'");
  }
  // an order neither --rotation reads is refused too (x,y,z,qz,qy,qx,qw was read as xyzw: qz as qx; a review)
  write_file(dir / "named.csv", "x,y,z,qz,qy,qx,qw" + body, {});
  refused(dir / "named.csv", "named.csv:1: expected the pose columns of --rotation quat-xyzw (x,y,z,qx,qy,qz,qw), found the quaternion's "
                             "parts in the order zyxw in 'x,y,z,qz,qy,qx,qw': evoik reads xyzw (--rotation quat-xyzw) or wxyz");
  // names of the order asked for are taken, as are names that say no order ("qa,qb,qc,qd", "x,y,z,qx,qy,qz,qx")
  for (const char* header : {"x,y,z,qw,qx,qy,qz", "p_x,p_y,p_z,quat.w,quat.x,quat.y,quat.z", "x,y,z,qa,qb,qc,qd", "x,y,z,qw,qx,qy,qx"}) {
    write_file(dir / "named.csv", header + body, {});
    const Process named = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "named.csv").string(), "--out",
                                     (dir / "s.csv").string(), "--rotation", "quat-wxyz"});
    EXPECT_EQ(named.code, 0) << header << "\n" << named;
    EXPECT_EQ(read_text(dir / "s.csv"), read_text(dir / "b.csv")) << header;
    fs::remove(dir / "s.csv");
  }
  // six columns are zyx's, not a quaternion's
  write_file(dir / "six.csv", "x,y,z,a,b,c", target_rows(2, 5));
  const Process c = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "six.csv").string(), "--out", (dir / "c.csv").string(),
                               "--rotation", "quat-xyzw"});
  EXPECT_EQ(c.code, 2) << c;
  EXPECT_NE(c.err.find("six.csv:1: expected a header line of 7 columns (x,y,z,qx,qy,qz,qw) or 13 (x,y,z,qx,qy,qz,qw,q1..q6), found 6"),
            std::string::npos)
      << c;
  EXPECT_FALSE(fs::exists(dir / "c.csv"));
}

class BatchCli : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
#if EVOIK_HAS_OPENCL
    if (GetParam() == "opencl") EVOIK_NEED_OPENCL();
#else
    if (GetParam() == "opencl") GTEST_SKIP() << "built without OpenCL";
#endif
  }
  Process batch(const fs::path& in, const fs::path& out, std::vector<std::string> extra = {},
                const std::string& shell_prefix = "") const {
    std::vector<std::string> args = {"batch", "--robot", "puma560", "--targets", in.string(), "--out", out.string(), "--backend", GetParam()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_evoik(args, {}, shell_prefix);
  }
};

TEST_P(BatchCli, ChunkBoundariesDoNotChangeTheAnswers) {
  TempDir dir("batch");
  std::vector<Eigen::Isometry3d> poses;
  write_file(dir / "in.csv", "x,y,z,a,b,c", target_rows(10, 7, &poses));
  const Process small = batch(dir / "in.csv", dir / "out3.csv", {"--chunk", "3"});
  ASSERT_EQ(small.code, 0) << small;
  EXPECT_EQ(small.err, "") << "quiet when stderr is not a terminal\n" << small;
  const Process big = batch(dir / "in.csv", dir / "out100.csv", {"--chunk", "100"});
  ASSERT_EQ(big.code, 0) << big;
  const std::string a = read_text(dir / "out3.csv"), b = read_text(dir / "out100.csv");
  EXPECT_EQ(a, b) << "chunk 3 and chunk 100 differ";
  // no temporary left beside them (.out3.csv.evoik-N: a check of "out3.csv.tmp", a name never used, could not fail)
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"in.csv", "out100.csv", "out3.csv"}));
  const auto rows = read_csv(dir / "out3.csv");
  ASSERT_EQ(rows.size(), 11u);
  std::string header;
  for (size_t i = 0; i < rows[0].size(); ++i) header += (i ? "," : "") + rows[0][i];
  EXPECT_EQ(header, kHeader);
  const RobotModel r = load_catalog_robot("puma560");
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 11u) << i;
    EXPECT_EQ(rows[i][0], std::to_string(i - 1));
    EXPECT_EQ(rows[i][1], "true");
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = std::stod(rows[i][static_cast<size_t>(3 + j)]) * kDeg;
    EXPECT_POSE_NEAR(tool_pose(r, q), poses[i - 1], 1.01e-3 + 1e-6, 0.505 * kDeg) << "row " << i - 1;
    EXPECT_LE(std::stod(rows[i][9]), 1.0);
    EXPECT_LE(std::stod(rows[i][10]), 0.5);
  }
}

TEST_P(BatchCli, InvalidRowsAreReportedAndTheRunGoesOn) {
  TempDir dir("batch");
  const std::vector<std::string> good = target_rows(3, 11);
  const std::vector<std::string> rows = {
      good[0],
      "1,2,3",                                  // line 3: wrong column count
      "730.9,308.4,abc,129.5,0.48,92.1",        // line 4: not a number
      "730.9,308.4,144.2,129.5,0.48,nan",       // line 5: NaN
      good[1] + ",10,300,30,40,50,60",          // line 6: start q2 outside [-225, 45]
      good[2] + ",10,-20,30,40,50,60",          // line 7: valid, with its own start
      "",                                       // a blank line is not a row
      "1e39,0,0,0,0,0",                         // line 9: farther than any target may be
      good[1],
      "0x2D8,308.4,144.2,129.5,0.48,92.1",      // line 11: hex is not a number here
      "730.9,308.4,144.2,129.5,0.48,92.1,",     // line 12: a trailing comma, named
  };
  write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const Process r = batch(dir / "in.csv", dir / "out.csv", {"--chunk", "2"});
  EXPECT_EQ(r.code, 0) << "every valid row converged\n" << r;
  const std::string in = (dir / "in.csv").string();
  for (const std::string& expected : {in + ":3: expected 6 values (x,y,z,a,b,c) or 12 (x,y,z,a,b,c,q1..q6), found 3",
                                      in + ":4: expected a number in column 3 (z), found 'abc'",
                                      in + ":5: expected a finite number in column 6 (c), found 'nan'",
                                      in + ":6: expected q2 within [-225, 45] deg, found 300",
                                      in + ":9: expected a position within 1e+06 m of the base, found 1e+36 m",
                                      in + ":11: expected a number in column 1 (x), found '0x2D8'",
                                      in + ":12: expected 6 values (x,y,z,a,b,c) or 12 (x,y,z,a,b,c,q1..q6), found 7, the last "
                                           "one empty: a trailing comma?"})
    EXPECT_NE(r.err.find(expected + "\n"), std::string::npos) << expected << "\n" << r;
  EXPECT_NE(r.err.find("evoik batch: 10 rows (3 valid, 3 converged, 7 invalid) in "), std::string::npos)
      << "a summary where rows were invalid, without a terminal too\n" << r;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 8) << r;
  const auto out = read_csv(dir / "out.csv");
  ASSERT_EQ(out.size(), 11u) << read_text(dir / "out.csv");
  const std::vector<std::string> status = {"true", "invalid", "invalid", "invalid", "invalid", "true", "invalid", "true", "invalid",
                                           "invalid"};
  for (size_t i = 0; i < status.size(); ++i) {
    ASSERT_EQ(out[i + 1].size(), 11u) << i;
    EXPECT_EQ(out[i + 1][0], std::to_string(i));
    EXPECT_EQ(out[i + 1][1], status[i]) << "row " << i;
    if (status[i] == "invalid") {
      for (size_t f = 2; f < 11; ++f) EXPECT_EQ(out[i + 1][f], "") << "row " << i << " field " << f;
    }
  }
  // an unreachable target: written, not converged, exit 1
  write_file(dir / "far.csv", "x,y,z,a,b,c", {good[0], "5000,0,0,0,0,0"});
  const Process far = batch(dir / "far.csv", dir / "far-out.csv");
  EXPECT_EQ(far.code, 1) << far;
  EXPECT_NE(far.err.find("evoik batch: 2 rows (2 valid, 1 converged, 0 invalid) in "), std::string::npos) << far;
  const auto fo = read_csv(dir / "far-out.csv");
  ASSERT_EQ(fo.size(), 3u);
  EXPECT_EQ(fo[2][1], "false");
}

// --status-column: a last column says how each row ended; the others are the
// ones written without it.
TEST_P(BatchCli, StatusColumnSaysHowEachRowEnded) {
  TempDir dir("batch");
  const std::vector<std::string> good = target_rows(2, 11);
  // converged, invalid, out of reach, never converging (the origin: an orientation the wrist cannot take there)
  write_file(dir / "in.csv", "x,y,z,a,b,c", {good[0], "1,2,3", "5000,0,0,0,0,0", "0,0,0,0,0,0", good[1]});
  const Process plain = batch(dir / "in.csv", dir / "plain.csv", {"--max-generations", "200"});
  const Process with = batch(dir / "in.csv", dir / "with.csv", {"--max-generations", "200", "--status-column"});
  const Process stall = batch(dir / "in.csv", dir / "stall.csv", {"--max-generations", "200", "--status-column", "--stall", "20"});
  for (const Process* p : {&plain, &with, &stall}) EXPECT_EQ(p->code, 1) << *p;
  const auto a = read_csv(dir / "plain.csv"), b = read_csv(dir / "with.csv"), c = read_csv(dir / "stall.csv");
  ASSERT_EQ(b.size(), 6u);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(b[0].back(), "status");
  const std::vector<std::string> capped = {"converged", "invalid", "out-of-reach", "generation-cap", "converged"};
  const std::vector<std::string> stalled = {"converged", "invalid", "out-of-reach", "stalled", "converged"};
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(b[i].size(), a[i].size() + 1) << "line " << i;
    EXPECT_EQ(std::vector<std::string>(b[i].begin(), b[i].end() - 1), a[i]) << "line " << i;
    if (i == 0) continue;
    EXPECT_EQ(b[i].back(), capped[i - 1]) << "row " << i - 1;
    EXPECT_EQ(c[i].back(), stalled[i - 1]) << "row " << i - 1;
  }
  EXPECT_EQ(b[4][2], "200");
  EXPECT_LT(std::stoi(c[4][2]), 200);
}

TEST_P(BatchCli, EmptyHeaderOnlyAndOneRowFiles) {
  TempDir dir("batch");
  std::ofstream(dir / "empty.csv").close();
  const Process e = batch(dir / "empty.csv", dir / "out.csv");
  EXPECT_EQ(e.code, 2) << e;
  EXPECT_NE(e.err.find("expected a header line"), std::string::npos) << e;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"empty.csv"}) << "no output, no temporary";

  write_file(dir / "header.csv", "x,y,z,a,b,c", {});
  const Process h = batch(dir / "header.csv", dir / "out.csv");
  EXPECT_EQ(h.code, 0) << h;
  EXPECT_EQ(read_text(dir / "out.csv"), kHeader + "\n");

  write_file(dir / "one.csv", "x,y,z,a,b,c", target_rows(1, 3));
  const Process o = batch(dir / "one.csv", dir / "one-out.csv", {"--start", "10,-20,30,0,10,0"});
  EXPECT_EQ(o.code, 0) << o;
  const auto rows = read_csv(dir / "one-out.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_EQ(rows[1][1], "true");
}

TEST_P(BatchCli, UnreadableInputLeavesNoOutput) {
  TempDir dir("batch");
  const Process m = batch(dir / "missing.csv", dir / "out.csv");
  EXPECT_EQ(m.code, 2) << m;
  // as a robot file that will not open says it (it said "missing.csv: cannot be read: No such file or directory")
  EXPECT_NE(m.err.find("missing.csv: expected a readable CSV file, found no such file\n"), std::string::npos) << m;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{});
  fs::create_directory(dir / "folder.csv");
  const Process f = batch(dir / "folder.csv", dir / "out.csv");
  EXPECT_EQ(f.code, 2) << f;
  EXPECT_NE(f.err.find("folder.csv: expected a readable CSV file, found a directory\n"), std::string::npos) << f;
  fs::remove(dir / "folder.csv");
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{});
  // an error after the output was opened (here: an unusable device) leaves no file either
  write_file(dir / "in.csv", "x,y,z,a,b,c", target_rows(2, 5));
  // (threads: --device does not apply, bad input)
  const Process d = batch(dir / "in.csv", dir / "out.csv", {"--device", "no-such-device"});
  EXPECT_EQ(d.code, GetParam() == "opencl" ? 3 : 2) << d;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"in.csv"});
}

// A write that fails midway (here: the file size limit; evoik ignores its
// signal, so that the write fails with EFBIG) is an error naming the output, exit 2, and
// leaves neither the output nor its temporary behind; with chunks written on
// the caller (64 rows) and overlapped with the solve (256 rows).
TEST_P(BatchCli, FailedWriteLeavesNoOutput) {
  TempDir dir("batch");
  write_file(dir / "in.csv", "x,y,z,a,b,c", target_rows(1200, 41));
  for (const char* chunk : {"64", "256"}) {
    // 16 blocks of 512 bytes (dash) or 1 KiB (bash): far less than 1,200 rows
    const Process r = batch(dir / "in.csv", dir / "out.csv", {"--chunk", chunk}, "ulimit -f 16; ");
    EXPECT_EQ(r.code, 2) << "chunks of " << chunk << "\n" << r;
    EXPECT_NE(r.err.find("out.csv: write failed: File too large"), std::string::npos) << r;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line\n" << r;
    EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"in.csv"}) << chunk;
  }
}

TEST_P(BatchCli, ProgressOnRequest) {
  TempDir dir("batch");
  write_file(dir / "in.csv", "x,y,z,a,b,c", target_rows(5, 9));
  const Process r = batch(dir / "in.csv", dir / "out.csv", {"--progress", "--chunk", "2"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("rows/s"), std::string::npos) << r;
  EXPECT_NE(r.err.find("5 rows (5 valid, 5 converged, 0 invalid)"), std::string::npos) << r;
  EXPECT_NE(r.err.find("chunks of 2 ->"), std::string::npos) << r;
  // about a line a second, not one a chunk (chunks of 1 wrote a line a row: a review)
  write_file(dir / "many.csv", "x,y,z,a,b,c", target_rows(400, 9));
  const auto t0 = std::chrono::steady_clock::now();
  const Process f = batch(dir / "many.csv", dir / "out4.csv", {"--progress", "--chunk", "1"});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(f.code, 0) << f;
  const auto lines = static_cast<double>(std::count(f.err.begin(), f.err.end(), '\n'));
  EXPECT_LE(lines, 2 + seconds) << "in " << seconds << " s:\n" << f;
  EXPECT_NE(f.err.find("400 rows (400 valid, 400 converged, 0 invalid) in "), std::string::npos) << f;
  // without --chunk: 4096 rows on the threads backend and on CPU OpenCL devices (GPUs get more)
  const Process d = batch(dir / "in.csv", dir / "out2.csv", {"--progress"});
  ASSERT_EQ(d.code, 0) << d;
  bool gpu = false;
#if EVOIK_HAS_OPENCL
  gpu = GetParam() == "opencl" && test::opencl_device() && test::opencl_device()->type == "GPU";
#endif
  EXPECT_EQ(d.err.find("chunks of 4096 ->") != std::string::npos, !gpu) << d;
  // a row that runs to the cap (the origin: inside the reach bound, an orientation the wrist cannot take there)
  // is counted, and where such rows take most of the generations the summary names --stall; with it, none runs there
  std::vector<std::string> capped = target_rows(3, 9);
  capped.push_back("0,0,0,0,0,0");
  write_file(dir / "cap.csv", "x,y,z,a,b,c", capped);
  const Process c = batch(dir / "cap.csv", dir / "out3.csv", {"--progress", "--max-generations", "200"});
  EXPECT_EQ(c.code, 1) << c;
  EXPECT_NE(c.err.find("4 rows (4 valid, 3 converged, 0 invalid)"), std::string::npos) << c;
  EXPECT_NE(c.err.find("; 1 ran to --max-generations 200, "), std::string::npos) << c;
  EXPECT_NE(c.err.find(" % of the generations (--stall N gives up on targets that make no progress)"), std::string::npos) << c;
  const Process st = batch(dir / "cap.csv", dir / "out4.csv", {"--progress", "--max-generations", "200", "--stall", "20"});
  EXPECT_EQ(st.code, 1) << st;
  EXPECT_NE(st.err.find("4 rows (4 valid, 3 converged, 0 invalid)"), std::string::npos) << st;
  EXPECT_EQ(st.err.find("ran to --max-generations"), std::string::npos) << st;
  const std::vector<std::vector<std::string>> out = read_csv(dir / "out4.csv");
  ASSERT_EQ(out.size(), 5u) << st;
  EXPECT_EQ(out[4][0], "3");
  EXPECT_EQ(out[4][1], "false");
  EXPECT_LT(std::stoi(out[4][2]), 200) << ": stalled before the cap";
}

// Reading, solving and writing overlap across chunks: rows, the messages of
// invalid rows and the output keep the file's order over many chunks.
TEST_P(BatchCli, ManyChunksKeepTheFilesOrder) {
  TempDir dir("batch");
  std::vector<std::string> rows = target_rows(23, 31);
  for (size_t i : {2u, 9u, 10u, 17u}) rows[i] = "1,2,three,4,5,6";
  write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const Process r = batch(dir / "in.csv", dir / "out.csv", {"--chunk", "3"});
  EXPECT_EQ(r.code, 0) << r;
  std::ifstream out(dir / "out.csv");
  std::string line;
  std::getline(out, line);  // header
  for (int i = 0; i < 23; ++i) {
    ASSERT_TRUE(std::getline(out, line)) << "row " << i;
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(i)) << line;
    const bool bad = i == 2 || i == 9 || i == 10 || i == 17;
    EXPECT_EQ(line.find(",invalid,") != std::string::npos, bad) << line;
  }
  EXPECT_FALSE(std::getline(out, line)) << "extra row: " << line;
  size_t at = 0;
  for (int i : {2, 9, 10, 17}) {  // IN:LINE messages in order; line = row + 2 (header, 1-based)
    const size_t p = r.err.find("in.csv:" + std::to_string(i + 2) + ": expected a number in column 3", at);
    ASSERT_NE(p, std::string::npos) << "row " << i << "\n" << r;
    at = p;
  }
}

// A row's random numbers are keyed by its problem id: its index plus
// --first-id. The part of a file from row 5 on, given --first-id 5, gets the
// whole file's answers, and `solve --problem-id 8` and serve's "problem_id"
// reproduce row 8 (solve and serve were problem 0 alone, and a row moved in
// its file landed on another branch in 11,670 of 20,000 rows; a review).
TEST_P(BatchCli, ARowIsTheProblemOfItsIndexPlusTheFirstId) {
  TempDir dir("batch");
  const std::vector<std::string> rows = target_rows(12, 41);
  write_file(dir / "all.csv", "x,y,z,a,b,c", rows);
  write_file(dir / "part.csv", "x,y,z,a,b,c", std::vector<std::string>(rows.begin() + 5, rows.end()));
  const Process all = batch(dir / "all.csv", dir / "all.out.csv", {"--seed", "7"});
  ASSERT_EQ(all.code, 0) << all;
  const Process part = batch(dir / "part.csv", dir / "part.out.csv", {"--seed", "7", "--first-id", "5"});
  ASSERT_EQ(part.code, 0) << part;
  const auto a = read_csv(dir / "all.out.csv"), b = read_csv(dir / "part.out.csv");
  ASSERT_EQ(a.size(), 13u);
  ASSERT_EQ(b.size(), 8u);
  int differ = 0;
  for (size_t i = 1; i < b.size(); ++i) {
    EXPECT_EQ(b[i][0], std::to_string(i - 1)) << "the index counts the file's rows";
    EXPECT_EQ(std::vector<std::string>(b[i].begin() + 1, b[i].end()), std::vector<std::string>(a[i + 5].begin() + 1, a[i + 5].end()))
        << "row " << i + 4 << " of the whole file";
  }
  const Process shifted = batch(dir / "part.csv", dir / "shifted.out.csv", {"--seed", "7"});
  const auto c = read_csv(dir / "shifted.out.csv");
  for (size_t i = 1; i < c.size(); ++i) differ += std::vector<std::string>(c[i].begin() + 1, c[i].end()) != std::vector<std::string>(a[i + 5].begin() + 1, a[i + 5].end());
  EXPECT_GT(differ, 0) << "without --first-id, other ids: the test would not tell";
  // row 8 alone, by solve and by serve
  std::vector<std::string> solve = {"solve", "--robot", "puma560", "--target=" + rows[8], "--seed", "7", "--problem-id", "8", "--json",
                                    "--backend", GetParam()};
  const Process one = run_evoik(solve);
  ASSERT_EQ(one.code, 0) << one;
  const nlohmann::json answer = nlohmann::json::parse(one.out);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(answer.at("joints")[static_cast<size_t>(j)].get<double>(), std::stod(a[9][static_cast<size_t>(3 + j)])) << one;
  size_t third = 0;  // past the third comma: x,y,z | a,b,c
  for (int k = 0; k < 3; ++k) third = rows[8].find(',', third) + 1;
  const std::string xyz = rows[8].substr(0, third - 1), abc = rows[8].substr(third);
  write_file(dir / "req.jsonl", R"({"id":"r8","problem_id":8,"target":{"position":[)" + xyz + R"(],"zyx":[)" + abc + "]}}", {});
  const Process served = run_evoik({"serve", "--robot", "puma560", "--seed", "7", "--backend", GetParam()}, {}, "", (dir / "req.jsonl").string());
  ASSERT_EQ(served.code, 0) << served;
  const std::string last = served.out.substr(served.out.rfind('\n', served.out.size() - 2) + 1);
  EXPECT_EQ(nlohmann::json::parse(last).at("joints"), answer.at("joints")) << served;
  // ids are 32 bits
  for (const auto& [args, says] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"batch", "--robot", "puma560", "--targets", (dir / "all.csv").string(), "--out", (dir / "x.csv").string(), "--first-id", "4294967296"},
            "--first-id: expected an integer from 0 to 4294967295, found '4294967296'"},
           {{"solve", "--robot", "puma560", "--target=" + rows[8], "--problem-id", "-1"},
            "--problem-id: expected an integer from 0 to 4294967295, found '-1'"}}) {
    const Process bad = run_evoik(args);
    EXPECT_EQ(bad.code, 2) << bad;
    EXPECT_NE(bad.err.find(says), std::string::npos) << bad;
  }
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
}

// '-' reads standard input (batch, path and fk --joints-file), as --out -
// writes standard output; its messages name /dev/stdin. It said "-: cannot be
// read: No such file or directory".
TEST(BatchCliInput, ADashReadsStandardInput) {
  TempDir dir("dash");
  write_file(dir / "in.csv", "x,y,z,a,b,c", target_rows(4, 3));
  const Process file = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out", "-"});
  ASSERT_EQ(file.code, 0) << file;
  const Process dash = run_evoik({"batch", "--robot", "puma560", "--targets", "-", "--out", "-"}, {}, "", (dir / "in.csv").string());
  EXPECT_EQ(dash.code, 0) << dash;
  EXPECT_EQ(dash.out, file.out);
  const Process path = run_evoik({"path", "--robot", "puma560", "--targets", "-", "--out", "-"}, {}, "", (dir / "in.csv").string());
  EXPECT_NE(path.out.find("index,converged,continuous"), std::string::npos) << path;
  EXPECT_EQ(std::count(path.out.begin(), path.out.end(), '\n'), 5) << path;
  write_file(dir / "joints.csv", "q1,q2,q3,q4,q5,q6", {"10,20,30,40,50,60"});
  const Process fk = run_evoik({"fk", "--robot", "puma560", "--joints-file", "-", "--out", "-"}, {}, "", (dir / "joints.csv").string());
  EXPECT_EQ(fk.code, 0) << fk;
  EXPECT_EQ(fk.out.rfind("x,y,z,a,b,c\n", 0), 0u) << fk;
  // descriptor 0 as it is, not opened again: a file the shell read a line of already
  write_file(dir / "later.csv", "a line before", {"q1,q2,q3,q4,q5,q6", "10,20,30,40,50,60"});
  const std::string later = "{ read -r line; " + test::shell_quote(EVOIK_CLI) + " fk --robot puma560 --joints-file - --out - >" +
                            test::shell_quote((dir / "later.out").string()) + " 2>&1; } <" + test::shell_quote((dir / "later.csv").string());
  EXPECT_EQ(std::system(later.c_str()), 0) << read_text(dir / "later.out");
  EXPECT_EQ(read_text(dir / "later.out"), fk.out);
  // a closed standard input says so (it said "No such file or directory")
  const std::string closed = test::shell_quote(EVOIK_CLI) + " batch --robot puma560 --targets - --out - <&- 2>" + test::shell_quote((dir / "closed.err").string());
  EXPECT_EQ(WEXITSTATUS(std::system(closed.c_str())), 2);
  EXPECT_NE(read_text(dir / "closed.err").find("/dev/stdin: expected a readable CSV file, found a standard input that cannot be read: Bad file descriptor"), std::string::npos) << read_text(dir / "closed.err");
  write_file(dir / "bad.csv", "x,y", {});
  const Process bad = run_evoik({"batch", "--robot", "puma560", "--targets", "-", "--out", "-"}, {}, "", (dir / "bad.csv").string());
  EXPECT_EQ(bad.code, 2) << bad;
  EXPECT_NE(bad.err.find("/dev/stdin:1: expected a header line of 6 columns"), std::string::npos) << bad;
}

// A file of x,y,z alone with --orientation none: refused, saying that the
// rotation's columns are read there too (it said only "found 3").
TEST(BatchCliInput, PositionsAloneSayTheRotationIsReadAnyway) {
  TempDir dir("positions");
  write_file(dir / "p.csv", "x,y,z", {"-280,360,700"});
  for (const char* command : {"batch", "path"}) {
    const Process p = run_evoik({command, "--robot", "puma560", "--targets", (dir / "p.csv").string(), "--out", "-", "--orientation", "none"});
    EXPECT_EQ(p.code, 2) << p;
    EXPECT_NE(p.err.find("(the rotation's columns are read with --orientation none too, and ignored), found 3 in 'x,y,z'"), std::string::npos) << p;
  }
}

// The header is checked (a headerless file would lose its first row), no
// line can take unbounded memory, messages show at most 40 characters of a
// value, and a file whose every row is invalid does not exit 0.
TEST(BatchCliInput, HeaderLongLinesAndNothingValid) {
  TempDir dir("batch");
  const auto run = [&](const std::string& in) {
    return run_evoik({"batch", "--robot", "puma560", "--targets", (dir / in).string(), "--out", (dir / "out.csv").string(),
                      "--threads", "1"});
  };
  const std::vector<std::string> rows = target_rows(2, 21);
  write_file(dir / "noheader.csv", rows[0], {rows[1]});
  const Process noheader = run("noheader.csv");
  EXPECT_EQ(noheader.code, 2) << noheader;
  EXPECT_NE(noheader.err.find("noheader.csv:1: expected a header line of 6 columns (x,y,z,a,b,c) or 12 (x,y,z,a,b,c,q1..q6), "
                              "found a row of numbers"),
            std::string::npos)
      << noheader;
  write_file(dir / "foo.csv", "foo", {rows[0]});
  const Process foo = run("foo.csv");
  EXPECT_EQ(foo.code, 2) << foo;
  EXPECT_NE(foo.err.find("foo.csv:1: expected a header line of 6 columns"), std::string::npos) << foo;
  EXPECT_NE(foo.err.find("found 1 in 'foo'"), std::string::npos) << foo;
  write_file(dir / "bom.csv", "\xEF\xBB\xBF" + rows[0], {rows[1]});  // a byte order mark does not hide a missing header
  EXPECT_EQ(run("bom.csv").code, 2);
  const Process zero = run_evoik({"batch", "--robot", "puma560", "--targets", "/dev/zero", "--out", (dir / "out.csv").string()});
  EXPECT_EQ(zero.code, 2) << zero;
  EXPECT_NE(zero.err.find("/dev/zero:1: expected a header line"), std::string::npos) << zero;
  EXPECT_NE(zero.err.find("found a line of more than 65536 characters"), std::string::npos) << zero;

  write_file(dir / "long.csv", "x,y,z,a,b,c",
             {"1,2," + std::string(100000, '9') + ",4,5,6", "1,2," + std::string(1000, 'x') + ",4,5,6", rows[0]});
  const Process longer = run("long.csv");
  EXPECT_EQ(longer.code, 0) << "the valid row converged\n" << longer;
  EXPECT_NE(longer.err.find("long.csv:2: expected a row of at most 65536 characters, found a longer one\n"), std::string::npos) << longer;
  EXPECT_NE(longer.err.find("long.csv:3: expected a number in column 3 (z), found '" + std::string(40, 'x') + "...' (1000 characters)\n"),
            std::string::npos)
      << longer;
  const auto out = read_csv(dir / "out.csv");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[1][1], "invalid");
  EXPECT_EQ(out[2][1], "invalid");
  EXPECT_EQ(out[3][1], "true");

  // a row of exactly 65536 characters is taken with either line end (the CR of CRLF once counted); one more is not
  const std::string full = rows[0] + std::string(65536 - rows[0].size(), ' ');  // (a field's spaces are trimmed)
  ASSERT_EQ(full.size(), 65536u);
  for (const char* end : {"\n", "\r\n"}) {
    std::ofstream(dir / "edge.csv", std::ios::binary) << "x,y,z,a,b,c" << end << full << end << full << " " << end;
    const Process edge = run("edge.csv");
    EXPECT_EQ(edge.code, 0) << "every valid row converged\n" << edge;
    const auto rows_out = read_csv(dir / "out.csv");
    ASSERT_EQ(rows_out.size(), 3u) << edge;
    EXPECT_EQ(rows_out[1][1], "true") << (end[0] == '\r' ? "CRLF" : "LF") << "\n" << edge;
    EXPECT_EQ(rows_out[2][1], "invalid") << edge;
    EXPECT_NE(edge.err.find("edge.csv:3: expected a row of at most 65536 characters, found a longer one"), std::string::npos) << edge;
  }
  // what is no header: a blank first line; UTF-16 (with its byte order mark or without: NUL bytes); exit 2, no OUT
  std::filesystem::remove(dir / "out.csv");
  const std::string utf16 = std::string("x\0,\0y\0,\0z\0,\0a\0,\0b\0,\0c\0\n\0", 24);
  const std::vector<std::pair<std::string, std::string>> no_header = {
      {"\n" + std::string("x,y,z,a,b,c\n") + rows[0] + "\n", "blank.csv:1: expected a header line of 6 columns (x,y,z,a,b,c) or 12 "
                                                              "(x,y,z,a,b,c,q1..q6), found a blank line (the header must be the file's first line)"},
      {"  \r\n" + std::string("x,y,z,a,b,c\n"), "blank.csv:1: expected a header line of 6 columns (x,y,z,a,b,c) or 12 "
                                                 "(x,y,z,a,b,c,q1..q6), found a blank line"},
      {"\xFF\xFE" + utf16, "blank.csv:1: expected UTF-8 (or ASCII) text, found a UTF-16 byte order mark: save it as UTF-8"},
      {utf16, "blank.csv:1: expected UTF-8 (or ASCII) text, found a NUL byte (UTF-16 or a binary file?): save it as UTF-8"},
      // a CRLF header quoted without its CR (it read 'x,y,z,a,b\x0d')
      {"x,y,z,a,b\r\n1,2,3,4,5\r\n", "blank.csv:1: expected a header line of 6 columns (x,y,z,a,b,c) or 12 (x,y,z,a,b,c,q1..q6), found 5 in "
                                     "'x,y,z,a,b'\n"},
      // (UTF-32 LE's mark begins as UTF-16 LE's, and was named so)
      {std::string("\xFF\xFE\0\0x\0\0\0", 8), "blank.csv:1: expected UTF-8 (or ASCII) text, found a UTF-32 byte order mark"},
      {std::string("\0\0\xFE\xFF\0\0\0x", 8), "blank.csv:1: expected UTF-8 (or ASCII) text, found a UTF-32 byte order mark"}};
  for (const auto& [text, says] : no_header) {
    std::ofstream(dir / "blank.csv", std::ios::binary) << text;
    const Process r = run("blank.csv");
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r;
    EXPECT_NE(r.err.find(says), std::string::npos) << r;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv")) << says;
  }

  write_file(dir / "bad.csv", "x,y,z,a,b,c", {"1,2,3", "x,y,z,a,b,c"});
  const Process bad = run("bad.csv");
  EXPECT_EQ(bad.code, 1) << "rows, none valid\n" << bad;
  EXPECT_EQ(read_csv(dir / "out.csv").size(), 3u);
}

// --solutions K: a line per solution, numbered from 0 (0: the answer), each
// reaching its row's target by the reference FK; other rows one line, the
// solution field empty.
TEST(BatchCliSolutions, ALinePerSolution) {
  TempDir dir("batch");
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::string> rows = target_rows(3, 51, &poses);
  rows.insert(rows.begin() + 1, "1,2,3");
  write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const Process r = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                               (dir / "out.csv").string(), "--threads", "1", "--solutions", "4"});
  ASSERT_EQ(r.code, 0) << r;
  const auto out = read_csv(dir / "out.csv");
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out[0][0] + "," + out[0][1], "index,solution");
  ASSERT_EQ(out[0].size(), 12u);
  const RobotModel puma = load_catalog_robot("puma560");
  std::map<int, int> lines;
  for (size_t i = 1; i < out.size(); ++i) {
    ASSERT_EQ(out[i].size(), 12u) << i;
    const int index = std::stoi(out[i][0]);
    if (index == 1) {
      EXPECT_EQ(out[i][1], "");
      EXPECT_EQ(out[i][2], "invalid");
      continue;
    }
    EXPECT_EQ(out[i][1], std::to_string(lines[index]++)) << "numbered in order";
    EXPECT_EQ(out[i][2], "true");
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = std::stod(out[i][4 + static_cast<size_t>(j)]) * kDeg;
    const Eigen::Isometry3d& target = poses[static_cast<size_t>(index == 0 ? 0 : index - 1)];
    EXPECT_LE((tool_pose(puma, q).translation() - target.translation()).norm() * 1000, 1.0 + 1e-3) << i;
  }
  for (int index : {0, 2, 3}) {
    EXPECT_GE(lines[index], 2) << "row " << index;
    EXPECT_LE(lines[index], 4) << "row " << index;
  }
}

// --out as the user means it: "-" is standard output; a link's file is
// replaced and the link kept; a FIFO is written in place, not replaced.
TEST(BatchCliOutput, StandardOutputLinksAndFifos) {
  TempDir dir("batch");
  write_file(dir / "in.csv", "x,y,z,a,b,c", target_rows(3, 17));
  const auto run = [&](const std::string& out) {
    return run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out", out, "--threads", "1"});
  };
  const Process ref = run((dir / "ref.csv").string());
  ASSERT_EQ(ref.code, 0) << ref;
  const std::string want = read_text(dir / "ref.csv");
  ASSERT_EQ(want.substr(0, kHeader.size()), kHeader);

  const Process to_stdout = run("-");
  EXPECT_EQ(to_stdout.code, 0) << to_stdout;
  EXPECT_EQ(to_stdout.out, want);

  fs::create_directory(dir / "data");
  { std::ofstream(dir / "data" / "old.csv") << "old\n"; }
  fs::create_symlink("data/old.csv", dir / "link.csv");
  fs::permissions(dir / "data" / "old.csv", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::create_symlink("link.csv", dir / "chain.csv");  // chain.csv -> link.csv -> data/old.csv
  const Process via_link = run((dir / "chain.csv").string());
  EXPECT_EQ(via_link.code, 0) << via_link;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link.csv")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "chain.csv")));
  EXPECT_EQ(read_text(dir / "data" / "old.csv"), want);
  EXPECT_EQ(files_in(dir / "data"), std::vector<std::string>{"old.csv"});
  EXPECT_EQ(fs::status(dir / "data" / "old.csv").permissions(), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read)
      << "a replaced file keeps its permissions";
  if (::geteuid() == 0) {  // root replacing another user's file keeps its owner
    ASSERT_EQ(::chown((dir / "data" / "old.csv").c_str(), 65534, 65534), 0) << std::strerror(errno);
    EXPECT_EQ(run((dir / "link.csv").string()).code, 0);
    struct stat st {};
    ASSERT_EQ(::stat((dir / "data" / "old.csv").c_str(), &st), 0);
    EXPECT_EQ(st.st_uid, 65534u);
    EXPECT_EQ(st.st_gid, 65534u);
  }

  // /dev/stdout redirected to a file: written through, not replaced
  const std::string cmd = "'" + std::string(EVOIK_CLI) + "' batch --robot puma560 --targets " + test::shell_quote((dir / "in.csv").string()) +
                          " --out /dev/stdout --threads 1 > " + test::shell_quote((dir / "redirected.csv").string());
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(read_text(dir / "redirected.csv"), want);

  // a FIFO: a reader drains it while evoik writes (non-blocking, so that a
  // regression that replaced the FIFO cannot hang the test)
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  std::atomic<bool> done{false};
  std::string got;
  std::thread reader([&] {
    char buf[4096];
    for (;;) {
      const ssize_t k = ::read(fd, buf, sizeof buf);
      if (k > 0) got.append(buf, static_cast<size_t>(k));
      else if (done.load() && k <= 0) break;
      else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  const Process to_fifo = run(fifo.string());
  done = true;
  reader.join();
  ::close(fd);
  EXPECT_EQ(to_fifo.code, 0) << to_fifo;
  EXPECT_TRUE(fs::is_fifo(fifo)) << "the FIFO was replaced";
  EXPECT_EQ(got, want);
}

// Input whose read fails (a folder as standard input: EISDIR; a hung-up terminal, a reset socket) is bad input,
// named as a failed read: it was "a line of more than 65536 characters", and mid-file an invalid row and exit 0
// (a review). batch, path and fk's joints file alike; no output left.
TEST(BatchCliInput, AReadThatFailsIsNamedAndLeavesNoOutput) {
  TempDir dir("batch");
  const std::string folder = (dir / "folder").string();
  fs::create_directory(folder);
  const std::vector<std::vector<std::string>> runs = {
      {"batch", "--robot", "puma560", "--targets", "-", "--out", (dir / "out.csv").string()},
      {"path", "--robot", "puma560", "--targets", "-", "--out", (dir / "out.csv").string()},
      {"fk", "--robot", "puma560", "--joints-file", "-", "--out", (dir / "out.csv").string()}};
  for (const auto& args : runs) {
    const Process r = run_evoik(args, {}, "", folder);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_NE(r.err.find(": read failed at line 1 (a folder, or a device that failed?)"), std::string::npos) << r;
    EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"folder"}) << r;
  }
}

// An interrupted batch (SIGINT, as Ctrl-C) leaves no temporary file behind; so do the other signals that end a
// process and can be caught (SIGXCPU: `ulimit -t`; they left .out.csv.evoik-N, a review).
TEST(BatchCliOutput, InterruptLeavesNoTemporary) {
  TempDir dir("batch");
  // inside the reach sphere, an orientation the wrist cannot take: each row
  // runs to the generation cap, many seconds on one thread in all
  write_file(dir / "in.csv", "x,y,z,a,b,c", std::vector<std::string>(3000, "0,0,0,0,0,0"));
  const Process r = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                               (dir / "out.csv").string(), "--threads", "1"},
                              {}, "timeout -s INT 1 ");
  ASSERT_EQ(r.code, 124) << "interrupted by timeout\n" << r;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"in.csv"});
  for (const char* sig : {"USR1", "ALRM", "XCPU"}) {
    const Process other = run_evoik({"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(), "--out",
                                     (dir / "out.csv").string(), "--threads", "1"},
                                    {}, std::string("timeout -s ") + sig + " 0.5 ");
    EXPECT_EQ(other.code, 124) << sig << "\n" << other;
    EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"in.csv"}) << sig;
  }
  // a signal ignored when evoik starts (nohup: SIGHUP) stays ignored
  write_file(dir / "in.csv", "x,y,z,a,b,c", std::vector<std::string>(1500, "0,0,0,0,0,0"));  // about a second
  const auto t0 = std::chrono::steady_clock::now();
  const std::string cmd = "trap '' HUP; '" + std::string(EVOIK_CLI) + "' batch --robot puma560 --targets " +
                          test::shell_quote((dir / "in.csv").string()) + " --out " + test::shell_quote((dir / "out.csv").string()) +
                          " --threads 1 --max-generations 200 2>/dev/null & pid=$!; sleep 0.2; kill -HUP $pid; wait $pid";
  const int status = std::system(cmd.c_str());
  Process kept;
  kept.command = cmd;
  kept.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  EXPECT_GT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(200)) << "ran past the signal";
  EXPECT_EQ(kept.code, 1) << "not killed (129): finished, the targets unreachable\n" << kept;
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"in.csv", "out.csv"}));
}

// --ignore-limits lets revolute start joints outside the limits through, in
// --start as in a row's start columns; prismatic limits still hold.
TEST(BatchCliLimits, IgnoreLimitsCoversStartAndRows) {
  TempDir dir("batch");
  const std::vector<std::string> rows = target_rows(2, 12);
  write_file(dir / "in.csv", "x,y,z,a,b,c", rows);
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"batch", "--robot", "puma560", "--targets", (dir / "in.csv").string(),
                                     "--out", (dir / "out.csv").string(), "--threads", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_evoik(args);
  };
  const Process checked = run({"--start", "170,0,0,0,0,0"});
  EXPECT_EQ(checked.code, 2) << checked;
  EXPECT_NE(checked.err.find("--start: expected q1 within [-160, 160] deg, found 170"), std::string::npos) << checked;
  const Process ignored = run({"--start", "170,0,0,0,0,0", "--ignore-limits"});
  EXPECT_EQ(ignored.code, 0) << ignored;
  write_file(dir / "in.csv", "x,y,z,a,b,c,q1,q2,q3,q4,q5,q6", {rows[0] + ",170,0,0,0,0,0"});
  const Process row_checked = run({});
  EXPECT_NE(row_checked.err.find("in.csv:2: expected q1 within [-160, 160] deg, found 170"), std::string::npos) << row_checked;
  EXPECT_NE(read_text(dir / "out.csv").find("0,invalid"), std::string::npos) << read_text(dir / "out.csv");
  const Process row_ignored = run({"--ignore-limits"});
  EXPECT_EQ(row_ignored.code, 0) << row_ignored;
  EXPECT_EQ(read_text(dir / "out.csv").find("invalid"), std::string::npos) << read_text(dir / "out.csv");
}

// Joints are printed so that they read back as the answer: an answer at a
// limit given to many digits is taken back by fk and batch (10 significant
// digits printed it past the limit, refused), and at a tolerance of 1e-6 mm
// the printed joints meet it (23 of 100 Kuka rows did not).
TEST(BatchCliOutput, PrintedJointsAreTheAnswer) {
  TempDir dir("batch-exact");
  write_file(dir / "pl.yaml",
             "name: pl\nconvention: standard\nunits: {length: m, angle: deg}\njoints:\n"
             "  - {type: revolute, a: 0.3, alpha: 0, d: 0, theta: 0, min: -170, max: 170}\n"
             "  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, min: -0.1, max: 0.123456789056}\n",
             {});
  write_file(dir / "in.csv", "x,y,z,a,b,c", {"0.3,0,0.2,0,0,0"});  // beyond the quill's stroke: it ends at its limit
  const Process pl = run_evoik({"batch", "--robot", (dir / "pl.yaml").string(), "--targets", (dir / "in.csv").string(), "--out",
                                (dir / "out.csv").string(), "--orientation", "none", "--threads", "1", "--max-generations", "50"});
  EXPECT_EQ(pl.code, 1) << pl;
  const auto rows = read_csv(dir / "out.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][4], "0.123456789056") << "the limit, as the file gives it";
  write_file(dir / "q.csv", "q1,q2", {rows[1][3] + "," + rows[1][4]});
  const Process back = run_evoik({"fk", "--robot", (dir / "pl.yaml").string(), "--joints-file", (dir / "q.csv").string(), "--out",
                                  (dir / "fk.csv").string()});
  EXPECT_EQ(back.code, 0) << back;

  const RobotModel kuka = load_catalog_robot("kuka");
  std::mt19937_64 rng(5);
  std::vector<Eigen::Isometry3d> targets;
  std::vector<std::string> lines;
  for (int i = 0; i < 20; ++i) {
    targets.push_back(tool_pose(kuka, test::random_joints(kuka, rng)));
    const Eigen::Vector3d p = targets.back().translation() * 1000, zyx = zyx_from_rotation(targets.back().linear()) / kDeg;
    std::ostringstream line;  // the Kuka's file is in mm and degrees
    line << std::setprecision(17) << p[0] << ',' << p[1] << ',' << p[2] << ',' << zyx[0] << ',' << zyx[1] << ',' << zyx[2];
    lines.push_back(line.str());
  }
  write_file(dir / "kuka.csv", "x,y,z,a,b,c", lines);
  const Process tight = run_evoik({"batch", "--robot", "kuka", "--targets", (dir / "kuka.csv").string(), "--out",
                                   (dir / "kuka-out.csv").string(), "--tol-pos", "1e-6", "--tol-ori", "1e-6", "--threads", "1"});
  EXPECT_EQ(tight.code, 0) << tight;
  const auto out = read_csv(dir / "kuka-out.csv");
  ASSERT_EQ(out.size(), 21u);
  for (size_t i = 1; i < out.size(); ++i) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = std::stod(out[i][3 + static_cast<size_t>(j)]);
    const Eigen::Isometry3d T = tool_pose(kuka, kuka.joints_from_declared(q));
    const auto [mm, deg] = pose_errors(T, targets[i - 1], Orientation::Full);
    EXPECT_LE(mm, 1e-6 * (1 + 1e-6)) << "row " << i;
    EXPECT_LE(deg, 1e-6 * (1 + 1e-6)) << "row " << i;
  }
}

#if EVOIK_HAS_OPENCL
// On a float backend a robot without a reach bound (an unlimited prismatic
// joint) has a float margin that grows with the target's distance: a row too
// far for the tolerance is an invalid row, and the run goes on (the Solver
// refused the whole chunk, and no output was left).
TEST(BatchCliFloat, ARowTooFarForTheToleranceIsInvalid) {
  EVOIK_NEED_OPENCL();
  TempDir dir("batch-float");
  write_file(dir / "lin.yaml", test::kRailRobot, {});
  write_file(dir / "in.csv", "x,y,z,a,b,c", {"0.5,0,0.5,0,0,0", "0.5,0,8000,0,0,0", "0,0.5,0.3,0,0,0"});
  const Process r = run_evoik({"batch", "--robot", (dir / "lin.yaml").string(), "--targets", (dir / "in.csv").string(), "--out",
                               (dir / "out.csv").string(), "--orientation", "none", "--backend", "opencl", "--tol-pos", "0.01"});
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("in.csv:3: --tol-pos: 0.01 mm is finer than a float backend resolves on lin"), std::string::npos) << r;
  const auto rows = read_csv(dir / "out.csv");
  ASSERT_EQ(rows.size(), 4u) << r;
  EXPECT_EQ(rows[1][1], "true");
  EXPECT_EQ(rows[2][1], "invalid");
  EXPECT_EQ(rows[3][1], "true");
}
#endif

// A file name with a line break in it: every message stays one line, the
// name's control characters escaped (a row's message and the command's were
// two lines; the fuzz hunt).
TEST(BatchCliNames, AFileNameWithALineBreakKeepsEachMessageOneLine) {
  TempDir dir("batch-names");
  const fs::path in = dir / "in\nx.csv";
  write_file(in, "x,y,z,a,b,c", {"1,2", "-280,360,700,30,15,-60"});
  const Process bad_row = run_evoik({"batch", "--robot", "puma560", "--targets", in.string(), "--out", (dir / "o\ny.csv").string()});
  EXPECT_EQ(bad_row.code, 0) << bad_row;
  EXPECT_NE(bad_row.err.find("in\\x0ax.csv:2: expected 6 values"), std::string::npos) << bad_row;
  EXPECT_NE(bad_row.err.find("/o\\x0ay.csv\n"), std::string::npos) << "the summary names the output\n" << bad_row;
  EXPECT_EQ(std::count(bad_row.err.begin(), bad_row.err.end(), '\n'), 2) << "the row's message and the summary\n" << bad_row;
  const Process missing = run_evoik({"batch", "--robot", (dir / "no\nne.yaml").string(), "--targets", in.string(), "--out", "-"});
  EXPECT_EQ(missing.code, 2) << missing;
  EXPECT_NE(missing.err.find("no\\x0ane.yaml: expected a readable robot file"), std::string::npos) << missing;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing;
}

// A chunk larger than the memory the system gives (here 1 GB of address space)
// is a request too large, exit 2 and one line naming --chunk, not exit 4's
// "internal error" (std::bad_alloc, a hostile-input review), and no file left.
TEST(BatchCliMemory, AChunkTheMemoryCannotHoldIsExit2) {
  if (test::kSanitizerRuntime) GTEST_SKIP() << "a sanitizer's runtime does not start under ulimit -v";
  TempDir dir("batch-memory");
  const std::string in = (dir / "t.csv").string();
  write_file(in, "x,y,z,a,b,c", {"-280,360,700,30,15,-60"});
  const std::string out = (dir / "o.csv").string();
  const Process p = run_evoik({"batch", "--robot", "puma560", "--targets", in, "--out", out, "--chunk", "16777216"}, {},
                              "ulimit -v 1000000; timeout 60 ");
  EXPECT_EQ(p.code, 2) << p;
  EXPECT_EQ(p.err, "evoik: out of memory: the system refused an allocation (ask for less at once: a smaller --chunk in batch and reach, "
                   "fewer --solutions, a smaller --population)\n") << p;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"t.csv"}) << "no output, no temporary file";
}

INSTANTIATE_TEST_SUITE_P(Backends, BatchCli, ::testing::Values("threads", "opencl"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace evoik
