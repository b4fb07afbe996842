// evoik batch --robot R --targets IN.csv --out OUT.csv [--chunk N] [--start q] [--progress]
//
// IN: a header line, then one target per row: x,y,z,a,b,c (robot units, ZYX),
// optionally followed by n start joints (robot units). Rows are read, solved
// and written one chunk at a time, so memory is bounded by the chunk size
// (three chunks: see below).
// OUT: index,converged,generations,q1..qn,position_error_mm,orientation_error_deg
// (with --status-column also status, last), written to a temporary file and
// renamed onto OUT at the end (output_file.hpp: also "-" for standard output,
// links, FIFOs). A malformed row is written as
// `index,invalid,` and empty fields, and reported on stderr as
// IN:LINE: expected ..., found ...
// Exit: 0 every valid row converged, 1 some did not, 2 IN unreadable or OUT
// unwritable, 3 no usable OpenCL device (main.cpp maps the errors).
//
// Reading, solving and writing overlap: while the solver works on chunk k, one
// thread parses chunk k + 1 and another formats and writes chunk k - 1 (so
// memory holds three chunks). Rows, messages and output keep the file's order.
// Chunks under kThreadedChunk rows are read and written on the caller instead,
// in the same order (a thread per chunk would cost more than it overlaps).

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <atomic>
#include <future>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <vector>

#include "batch_command.hpp"
#include "csv_rows.hpp"
#include "output_file.hpp"
#include "evoik/errors.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik::cli {

namespace {

namespace fs = std::filesystem;


/// One data row: a problem, or the reason it is invalid.
struct Row {
  std::uint64_t index = 0;
  bool valid = false;
  ProblemSetup problem;
};

constexpr int kThreadedChunk = 256;

/// Rows read together, with what their reading had to say.
struct Chunk {
  std::vector<Row> rows;
  std::string messages;           ///< IN:LINE: ... lines of its invalid rows, printed when it is written
  std::streamoff position = -1;   ///< input position after it (progress: ETA)
  bool more = false;              ///< whether the input may have rows after it
};


class BatchCommand : public Command {
 public:
  explicit BatchCommand(CLI::App& app)
      : Command(app.add_subcommand("batch", "Inverse kinematics of many targets: CSV in, CSV out, streamed in chunks. Exit 0: every valid row "
                                            "converged (a header alone too); 1: some did not, or none of the rows was valid; 2: bad input; 3: no usable OpenCL device")) {
    sub_->add_option("--robot", robot_, "Catalog name or robot file")->required();
    sub_->add_option("--targets", in_, "Input CSV ('-' for standard input): a header line of 6 or 6+n columns, then x,y,z,a,b,c[,q1,...,qn] per row (robot units, ZYX; 7 or 7+n columns x,y,z and a quaternion with --rotation); malformed rows are written as 'index,invalid' and reported on stderr")
        ->required()
        ->transform(stdin_dash);
    add_rotation_option(sub_, rotation_);
    sub_->add_option("--out", out_, "Output CSV (- for standard output): index,converged,generations,q1..qn,position_error_mm,orientation_error_deg (with --solutions K: index,solution,..., a line per solution); written to a temporary file and renamed into place at the end")
        ->required();
    sub_->add_option("--chunk", chunk_,
                     "Rows solved together (default 4096; on an OpenCL GPU 131072, or what fits its memory); memory is "
                     "bounded by three chunks")
        ->transform(decimal_integer(1, 1 << 24));
    sub_->add_option("--start", start_, "Start joints q1,...,qn in the robot's units for rows without their own (default: home)");
    sub_->add_option("--first-id", first_id_,
                     "the problem id of the first row, 0 to 2^32 - 1 (default 0): row i (counted from 0, the output's index) "
                     "is problem N + i, modulo 2^32, which keys its random numbers; the parts of a split file get the whole "
                     "file's answers with their first row's index here, and solve --problem-id reproduces a row")
        ->transform(decimal_integer(0, kMaxProblemId));
    sub_->add_flag("--progress", progress_asked_, "Report progress on stderr even when it is not a terminal");
    sub_->add_flag("--status-column", status_column_,
                   "Append a status column: converged, generation-cap, out-of-reach, stalled (--stall) or invalid");
    flags_.add_to(sub_);
    hide_options(sub_, {"--time-limit-ms"});  // per solve call, and a chunk is one call: refused where given
  }

  int run() override {
    const RobotModel robot = load_robot_noted(robot_);
    const Eigen::VectorXd default_start = start_.empty() ? robot.home() : parse_joints(robot, "--start", start_, flags_.ignore_limits);
    SolverOptions options = flags_.options();
    if (options.time_limit_s > 0)
      throw InputError("--time-limit-ms: does not apply to batch (the limit is per solve, and batch solves a chunk of rows at once)");

    const int n = robot.dof();
    columns_ = PoseColumns{rotation_from_string(rotation_)};
    const std::size_t k = columns_.count();
    const std::unique_ptr<std::istream> input = open_targets(in_, {k, k + static_cast<std::size_t>(n)},
                                    "a header line of " + std::to_string(k) + " columns (" + columns_.list() + ") or " +
                                        std::to_string(k + n) + " (" + columns_.list() + "," + joint_columns(n) + ")" +
                                        rotation_read_anyway(options.orientation),
                                    &columns_);
    std::istream& in = *input;
    std::error_code ec;
    const std::uintmax_t file_size = fs::file_size(in_, ec);

    std::string note;
    auto backend = make_backend(flags_, &note, &options);
    if (!note.empty()) std::cerr << note << "\n";
    Solver solver(robot, options, std::move(backend));
    // a target the solver would refuse alone (a float backend's tolerance too
    // far out) is an invalid row, not a refused chunk
    row_solver_ = &solver;

    OutputFile output(out_);
    std::ostream& out = output.stream();
    several_ = options.solutions > 1;
    out << (several_ ? "index,solution,converged,generations" : "index,converged,generations");
    for (int j = 1; j <= n; ++j) out << ",q" << j;
    out << ",position_error_mm,orientation_error_deg" << (status_column_ ? ",status\n" : "\n");

    progress_ = Progress(progress_asked_);
    if (chunk_ == 0) chunk_ = static_cast<int>(std::min<std::size_t>(solver.backend().preferred_batch(), 1 << 24));
    // one reader and one writer at a time: each future is collected before the next is started
    const auto policy = chunk_ >= kThreadedChunk ? std::launch::async : std::launch::deferred;
    const auto read_next = [&] { return std::async(policy, [&] { return read_chunk(in, robot, default_start); }); };
    std::future<Chunk> reading = read_next();
    std::future<void> writing;
    for (;;) {
      Chunk chunk = reading.get();
      if (chunk.rows.empty()) break;
      if (chunk.more) reading = read_next();
      if (write_failed_.load()) writing.get();  // rethrows: no solve for an output that cannot be written
      std::vector<ProblemSetup> problems;
      for (Row& r : chunk.rows)
        if (r.valid) problems.push_back(std::move(r.problem));  // the writer needs rows' indices, not problems
      std::vector<Result> results;
      try {
        results = solver.solve_batch(problems);
      } catch (...) {
        // the rows before this chunk are written and this chunk's messages said, then the error
        if (writing.valid()) {
          try {
            writing.get();
          } catch (...) {
          }
        }
        std::cerr << chunk.messages;
        throw;
      }
      if (writing.valid()) writing.get();
      writing = std::async(policy, [&, c = std::move(chunk), res = std::move(results)] {
        try {
          write_chunk(output, robot, c, res, file_size);
        } catch (...) {
          write_failed_ = true;
          throw;
        }
      });
      if (!reading.valid()) break;
    }
    if (writing.valid()) writing.get();
    if (in.bad()) throw InputError(in_ + ": read failed after line " + std::to_string(line_number_));
    output.finish();  // every byte written (a write that failed: its error), so that the closing line claims a whole file
    // 0: every valid row converged (invalid rows are reported, not failures);
    // 1: some did not, or rows there were and none was valid
    const int code = converged_ == valid_ && (valid_ > 0 || rows_ == 0) ? 0 : 1;
    // the closing line: with the progress, and where rows failed or were
    // invalid whether or not stderr is a terminal (a log then has the counts)
    if (progress_.shown() || code != 0 || invalid_ > 0) {
      detail::TextStream m;
      m << "evoik batch: " << rows_ << (rows_ == 1 ? " row (" : " rows (") << valid_ << " valid, " << converged_ << " converged, " << invalid_ << " invalid) in "
        << std::fixed << std::setprecision(1) << progress_.seconds() << " s";
      if (const double rate = progress_.seconds() > 0 ? static_cast<double>(rows_) / progress_.seconds() : 0; rate > 0)
        m << " (" << std::setprecision(rate < 100 ? 2 : 0) << rate << " rows/s)";  // (a slow input's read "0 rows/s")
      m << ", chunks of " << chunk_ << " -> " << output_name(out_);
      // rows that ran to the cap: where they took most of the time, say what cuts them short
      if (capped_ > 0) {
        m << "; " << capped_ << " ran to --max-generations " << flags_.max_generations;
        if (flags_.stall == 0 && 2 * capped_generations_ > generations_)
          m << ", " << std::setprecision(0) << 100.0 * static_cast<double>(capped_generations_) / static_cast<double>(generations_)
            << " % of the generations (--stall N gives up on targets that make no progress)";
        if (const std::string hint = fewer_joints_hint(robot, options.orientation); !hint.empty()) m << "; " << hint;
      }
      progress_.closing(m.str());
    }
    // the closing line checked as every message about the rows is (a standard error that cannot take it lost
    // it, and the output was kept: exit 1 beside a lost count), then the file put in place
    output.check();
    output.commit();
    return code;
  }

 private:
  /// The next chunk_ rows of `in` (on the reader thread).
  Chunk read_chunk(std::istream& in, const RobotModel& robot, const Eigen::VectorXd& default_start) {
    Chunk c;
    c.rows.reserve(static_cast<size_t>(chunk_));
    std::string line;
    bool too_long = false;
    while (c.rows.size() < static_cast<size_t>(chunk_) && (c.more = read_line(in, line, too_long))) {
      ++line_number_;
      if (!too_long && trim(line).empty()) continue;  // blank lines are not rows
      Row r;
      r.index = next_index_++;
      if (too_long) {
        c.messages += one_line(in_ + ":" + std::to_string(line_number_) + ": expected a row of at most " + std::to_string(kMaxLine) +
                               " characters, found a longer one") + "\n";
        r.valid = false;
      } else {
        r.valid = parse_row(robot, line, line_number_, default_start, r.problem, c.messages);
      }
      r.problem.id = static_cast<std::uint32_t>(first_id_ + r.index);  // (modulo 2^32)
      c.rows.push_back(std::move(r));
    }
    c.position = c.more ? static_cast<std::streamoff>(in.tellg()) : -1;
    return c;
  }

  /// Writes a solved chunk, its messages and the progress (on the writer thread).
  void write_chunk(OutputFile& output, const RobotModel& robot, const Chunk& c, const std::vector<Result>& results,
                   std::uintmax_t file_size) {
    std::ostream& out = output.stream();
    const int n = robot.dof();
    std::cerr << c.messages;  // (flushes a tied std::cout: --out -)
    output.check();           // a failed earlier write, with its cause still in errno
    errno = 0;                // what a failed write sets names the cause (errno is per thread)
    size_t next_result = 0;
    for (const Row& r : c.rows) {
      ++rows_;
      if (!r.valid) {
        ++invalid_;
        out << r.index << (several_ ? ",," : ",") << "invalid,";
        for (int j = 0; j < n + 2; ++j) out << ',';
        out << (status_column_ ? ",invalid\n" : "\n");
        continue;
      }
      const Result& res = results[next_result++];
      ++valid_;
      if (res.converged()) ++converged_;
      generations_ += static_cast<std::uint64_t>(res.generations);
      if (res.status == Status::GenerationCap) {
        ++capped_;
        capped_generations_ += static_cast<std::uint64_t>(res.generations);
      }
      if (res.joints.size() != n) throw Error("row " + std::to_string(r.index) + ": the solver returned no joints");
      const auto line = [&](const std::string& solution, const Eigen::VectorXd& joints, double pos, double ori) {
        const Eigen::VectorXd q = robot.joints_to_declared(joints);
        out << r.index << (several_ ? "," + solution : "") << ',' << (res.converged() ? "true" : "false") << ',' << res.generations;
        for (int j = 0; j < n; ++j) out << ',' << Exact{q[j]};
        out << ',' << ErrorDigits{pos} << ',' << ErrorDigits{ori};  // as the solver carries them (in float); joints Exact
        if (status_column_) out << ',' << to_string(res.status);
        out << '\n';
      };
      if (several_ && res.converged()) {  // a line per solution, numbered from 0 (0: the answer)
        for (size_t k = 0; k < res.solutions.size(); ++k)
          line(std::to_string(k), res.solutions[k].joints, res.solutions[k].position_error_mm, res.solutions[k].orientation_error_deg);
      } else {
        line("", res.joints, res.position_error_mm, res.orientation_error_deg);
      }
    }
    output.check();
    if (progress_.due()) report(c.position, file_size, c.more);  // (about a line a second: a chunk of 1 wrote one a row)
  }

  /// Parses one data row into `p`; on error appends IN:LINE: expected ..., found ... to `messages` and returns false.
  bool parse_row(const RobotModel& robot, const std::string& line, std::uint64_t line_number,
                 const Eigen::VectorXd& default_start, ProblemSetup& p, std::string& messages) const {
    const std::string why = batch_row(robot, columns_, line, default_start, flags_.ignore_limits, row_solver_, p);
    if (why.empty()) return true;
    messages += one_line(in_ + ":" + std::to_string(line_number) + ": " + why) + "\n";
    return false;
  }

  void report(std::streamoff pos, std::uintmax_t file_size, bool more) const {
    const double s = progress_.seconds();
    const double rate = s > 0 ? static_cast<double>(rows_) / s : 0.0;
    detail::TextStream m;
    m << "evoik batch: " << rows_ << " rows, " << std::fixed << std::setprecision(0) << rate << " rows/s";
    if (more && file_size > 0) {
      if (pos > 0) {
        const double fraction = static_cast<double>(pos) / static_cast<double>(file_size);
        if (fraction > 0 && fraction < 1) m << ", ETA " << duration_text(s / fraction - s);
      }
    }
    progress_.line(m.str());
  }

  std::string robot_, in_, out_, start_;
  int chunk_ = 0;  // 0: the backend's preferred_batch()
  std::uint32_t first_id_ = 0;  // --first-id
  bool progress_asked_ = false;
  bool status_column_ = false;  // --status-column
  Progress progress_;
  SolverFlags flags_;
  // the run's state: the reader's (line_number_, next_index_) and the writer's (the rest)
  std::uint64_t line_number_ = 1, next_index_ = 0;
  std::uint64_t rows_ = 0, invalid_ = 0, valid_ = 0, converged_ = 0;
  std::uint64_t capped_ = 0, generations_ = 0, capped_generations_ = 0;  // rows at the generation cap, and generations
  std::string rotation_ = "zyx";
  PoseColumns columns_;  // set by run() from rotation_
  bool several_ = false;  // --solutions > 1: a line per solution, with its number
  const Solver* row_solver_ = nullptr;  // run()'s, while it runs: each row's target checked with target_tolerance_problem
  std::atomic<bool> write_failed_{false};  // set by the writer; the caller stops solving
};

}  // namespace

std::string batch_row(const RobotModel& robot, const PoseColumns& columns, const std::string& line, const Eigen::VectorXd& default_start,
                      bool ignore_limits, const Solver* solver, ProblemSetup& p) {
  const int n = robot.dof();
  const std::vector<std::string> fields = split_fields(line);
  const size_t count = fields.size(), k = columns.count();
  if (count != k && count != k + static_cast<size_t>(n))
    return "expected " + std::to_string(k) + " values (" + columns.list() + ") or " + std::to_string(k + n) + " (" + columns.list() +
           "," + joint_columns(n) + "), found " + fields_found(fields);
  std::vector<double> v;
  if (std::string why = row_numbers(fields, v, columns); !why.empty()) return why;
  if (std::string why = row_pose(robot, v, p.target, columns); !why.empty()) return why;
  if (solver)
    if (std::string why = solver->target_tolerance_problem(p.target); !why.empty()) return flag_message(why);
  if (count == k) {
    p.start = default_start;
    return {};
  }
  const std::vector<double> declared(v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return joints_from_values(robot, declared, ignore_limits, p.start);
}

std::unique_ptr<Command> make_batch_command(CLI::App& app) { return std::make_unique<BatchCommand>(app); }

}  // namespace evoik::cli
