#pragma once
// The backend interface: what the host loop (Solver) asks of a compute device.
//
// A backend evaluates one generation for a batch of problems. It owns the
// population (joint values of every child of every problem), so a device
// backend keeps it in device memory: per generation it receives the chosen
// parent indices and per-child parameters, and returns only the errors.
// Joints cross back only for the children the host asks for.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "evoik/robot_model.hpp"

namespace evoik {

enum class Precision { Float, Double };
/// A backend's precision where none is asked for: float for "opencl" (what
/// GPU kernels are tuned for), double for "threads" (its reference
/// arithmetic) and any other name.
inline Precision default_precision(const std::string& backend_name) {
  return backend_name == "opencl" ? Precision::Float : Precision::Double;
}

/// What of a target's orientation a solve must reach.
enum class Orientation {
  Full,   ///< the whole rotation (the default)
  ZAxis,  ///< the tool's z axis along the target's; the rotation about it is free (drilling, welding, suction)
  None,   ///< none: position only
};

/// Fixed for the life of a solver (a device backend builds its program from it).
struct KernelConfig {
  int population = 24;            ///< m: children per problem and generation (a Solver sets its resolved one; 24 here is
                                  ///< the paper's, kPaperPopulation, not the evoik method's default of 16)
  int parents = 4;                ///< u: parents per problem
  bool numeric_jacobian = false;  ///< eq. (4) finite differences instead of the analytic Jacobian
  Precision precision = Precision::Double;
  std::uint64_t seed = 0;
  Orientation orientation = Orientation::Full;
};

/// One problem of a batch. `id` keys its random stream, so the same problem
/// gets the same answer whatever batch or chunk it is solved in.
struct ProblemSetup {
  std::uint32_t id = 0;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  ///< T_base_tool, metres
  Eigen::VectorXd start;                                     ///< SI joint values
};

/// Parameters of one child slot k in 0..m-1, identical for every problem.
struct ChildParams {
  double gain = 1;       ///< step multiplier alpha_t * alpha_k (0: the child copies its parent)
  /// Marquardt's mu of the child's damped system A + mu diag(A) (see evk_damped_solve), scaled by
  /// min(1, |e| / 300) with |e| the error (mm, deg) where the step's Jacobian was taken (evk_damping_scale)
  double damping = 0;
  double noise = 0;      ///< sigma of the white noise added to each Jacobian entry (eq. 6)
  /// true: a chord step. The child starts from the previous child of its family
  /// (that child's joints and pose error) and takes a step no longer than the
  /// previous one. On chains of up to EVK_SECANT_MAX_JOINTS (6) joints it steps
  /// with the Jacobian the previous child stepped with, corrected by Broyden's
  /// rank-one secant update along that step (evk_secant_update): another
  /// Newton-like step for one small factorisation and one FK, no new Jacobian.
  /// On longer chains it steps with the parent's Jacobian. Its own noise, if
  /// any, mutates that Jacobian. Ignored for the first child of a family.
  bool chain = false;
};

struct GenerationRequest {
  int generation = 0;
  std::vector<ChildParams> children;  ///< size m
  std::vector<int> active;            ///< problem slots (indices into the loaded batch)
  /// active.size() * u entries: for each active problem, the indices (0..m-1)
  /// of its parents among the children of the previous generation. In
  /// generation 0 index 0 refers to the start configuration. A negative index
  /// restarts that family: its children are drawn uniformly within the limits.
  std::vector<int> parents;
};

/// Errors of one child against its problem's target.
struct ChildError {
  float position_mm;
  float orientation_deg;
};

class Backend {
 public:
  virtual ~Backend() = default;
  /// "threads" or "opencl"; description() adds the device.
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  /// Once per solver: keeps a copy of the robot, builds kernels, sizes buffers.
  virtual void configure(const RobotModel& robot, const KernelConfig& config) = 0;
  /// Loads a batch: its targets and start joints. Replaces the previous batch.
  virtual void load(const std::vector<ProblemSetup>& problems) = 0;
  /// Evaluates one generation; `errors` gets active.size() * m entries.
  virtual void evaluate(const GenerationRequest& request, std::vector<ChildError>& errors) = 0;
  /// SI joints of (slot, child) pairs from the last evaluated generation.
  virtual std::vector<Eigen::VectorXd> gather_joints(
      const std::vector<std::pair<int, int>>& slot_child) = 0;
  /// Runs fn(begin, end) on ranges covering [0, count), possibly at once on
  /// several host threads: the Solver's per-problem host work (its input
  /// checks and set-up, also before load(); selection and termination; the
  /// answers), where fn touches each index's own state only. Never called
  /// while another call runs. Default: fn(0, count) here.
  virtual void host_parallel_for(int count, const std::function<void(int, int)>& fn) {
    if (count > 0) fn(0, count);
  }
  /// Problems per solve_batch that keep this backend busy (after configure()):
  /// what a streaming caller such as `evoik batch` takes per chunk. CPUs are
  /// saturated by a few thousand.
  virtual std::size_t preferred_batch() const { return 4096; }
  /// What the errors are computed in (after configure()): with Float the
  /// Solver allows for their rounding (float_margins in solver.hpp).
  virtual Precision precision() const { return Precision::Double; }
};

}  // namespace evoik
