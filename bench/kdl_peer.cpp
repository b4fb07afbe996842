#include "kdl_peer.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "evoik/errors.hpp"

#ifdef EVOIK_BENCH_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#endif

namespace evoik::bench {

#ifdef EVOIK_BENCH_HAVE_KDL

namespace {

KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d& p = T.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d from_kdl(const KDL::Frame& F) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(static_cast<unsigned>(r), static_cast<unsigned>(c));
    T.translation()[r] = F.p[static_cast<unsigned>(r)];
  }
  return T;
}

/// The chain, segment by segment, from the D-H table (metres, radians):
/// standard: T = prod_i Rz(q_i) * DH(a_i, alpha_i, d_i, theta_i) * T_tool, since
///   Rz(theta + q) Tz(d) Tx(a) Rx(alpha) = Rz(q) Rz(theta) Tz(d) Tx(a) Rx(alpha)
///   (and Tz(q) commutes with Rz(theta) Tz(d) for a prismatic joint);
/// modified: T = DHC(1) * prod_i [ Rz(q_i) * DHC(i + 1) ] * T_tool, a fixed
///   first segment, where DHC = Rx(alpha) Tx(a) Rz(theta) Tz(d) and
///   Rz(theta) Tz(d) Rz(q) = Rz(theta + q) Tz(d);
/// a robot's base, T_base_0, is a fixed segment before all of them.
KDL::Chain make_chain(const RobotModel& robot) {
  KDL::Chain chain;
  const int n = robot.dof();
  auto joint_of = [](const Joint& j) {
    return KDL::Joint(j.type == JointType::Revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ);
  };
  const KDL::Frame tool = to_kdl(robot.T_flange_tool());
  if (robot.has_base()) chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), to_kdl(robot.T_base_0())));  // a fixed first segment
  if (robot.convention() == DhConvention::Standard) {
    for (int i = 0; i < n; ++i) {
      const Joint& j = robot.joint(i);
      KDL::Frame tip = KDL::Frame::DH(j.a, j.alpha, j.d, j.theta);
      if (i == n - 1) tip = tip * tool;
      chain.addSegment(KDL::Segment(joint_of(j), tip));
    }
  } else {
    const Joint& j0 = robot.joint(0);
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame::DH_Craig1989(j0.a, j0.alpha, j0.d, j0.theta)));
    for (int i = 0; i < n; ++i) {
      KDL::Frame tip = tool;
      if (i + 1 < n) {
        const Joint& jn = robot.joint(i + 1);
        tip = KDL::Frame::DH_Craig1989(jn.a, jn.alpha, jn.d, jn.theta);
      }
      chain.addSegment(KDL::Segment(joint_of(robot.joint(i)), tip));
    }
  }
  return chain;
}

KDL::JntArray to_jnt(const Eigen::VectorXd& q) {
  KDL::JntArray a(static_cast<unsigned>(q.size()));
  a.data = q;
  return a;
}

/// What both KDL peers share: the chain (KDL's solvers keep a reference to it,
/// so it is declared first and destroyed last), its size, the solver, the
/// settings line, and the call.
template <class IkSolver>
class KdlPeer : public PeerSolver {
 public:
  explicit KdlPeer(const RobotModel& robot) : chain_(make_chain(robot)), n_(robot.dof()) {}
  std::string settings() const override { return settings_; }
  bool solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& start, Eigen::VectorXd& q_out) override {
    KDL::JntArray qi = to_jnt(start), qo(static_cast<unsigned>(n_));
    const int rc = solver_->CartToJnt(qi, to_kdl(target), qo);
    q_out = qo.data;
    return rc >= 0;
  }

 protected:
  KDL::Chain chain_;
  int n_;
  std::unique_ptr<IkSolver> solver_;
  std::string settings_;
};

class KdlLma final : public KdlPeer<KDL::ChainIkSolverPos_LMA> {
 public:
  /// position_only: rotation weights 0 (|dp| < tol_pos at success).
  KdlLma(const RobotModel& robot, const Tolerance& tol, int max_iterations, bool position_only = false) : KdlPeer(robot) {
    // E = |L * twist| < eps with L = (1, 1, 1, w, w, w), w = tol_pos / tol_ori (m per rad),
    // eps = tol_pos: then |dp| < tol_pos and |dr| < tol_ori both hold at success.
    const double tp = tol.position_mm * 1e-3, tr = tol.orientation_deg * M_PI / 180.0;
    const double w = position_only ? 0.0 : tp / tr;
    Eigen::Matrix<double, 6, 1> L;
    L << 1, 1, 1, w, w, w;
    solver_ = std::make_unique<KDL::ChainIkSolverPos_LMA>(chain_, L, tp, max_iterations);
    std::ostringstream s;
    s << "L = (1,1,1," << w << "," << w << "," << w << "), eps = " << tp << " (|L twist| < eps), maxiter = " << max_iterations;
    settings_ = s.str();
  }
  std::string name() const override { return "KDL LMA"; }
  bool respects_limits() const override { return false; }
};

class KdlNrJl final : public KdlPeer<KDL::ChainIkSolverPos_NR_JL> {
 public:
  KdlNrJl(const RobotModel& robot, const Tolerance& tol, int max_iterations)
      : KdlPeer(robot), qmin_(static_cast<unsigned>(n_)), qmax_(static_cast<unsigned>(n_)) {
    for (int i = 0; i < n_; ++i) {
      const Joint& j = robot.joint(i);
      const double big = 1e9;  // continuous joints: no clamp
      qmin_(static_cast<unsigned>(i)) = j.limited ? j.min : -big;
      qmax_(static_cast<unsigned>(i)) = j.limited ? j.max : big;
    }
    // NR_JL stops when every twist component is below eps (m, rad): the norms
    // are then below sqrt(3) eps, so eps = min(tol_pos, tol_ori) / sqrt(3).
    const double tp = tol.position_mm * 1e-3, tr = tol.orientation_deg * M_PI / 180.0;
    const double eps = std::min(tp, tr) / std::sqrt(3.0);
    fk_ = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain_);
    vel_ = std::make_unique<KDL::ChainIkSolverVel_pinv>(chain_);
    solver_ = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(chain_, qmin_, qmax_, *fk_, *vel_,
                                                            static_cast<unsigned>(max_iterations), eps);
    std::ostringstream s;
    s << "eps = " << eps << " per twist component (min(tol_pos m, tol_ori rad) / sqrt 3), maxiter = " << max_iterations
      << ", ChainIkSolverVel_pinv defaults";
    settings_ = s.str();
  }
  // the solver refers to fk_ and vel_, which die before the base's solver_
  ~KdlNrJl() override { solver_.reset(); }
  std::string name() const override { return "KDL NR_JL"; }
  bool respects_limits() const override { return true; }

 private:
  KDL::JntArray qmin_, qmax_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> vel_;
};

}  // namespace

bool kdl_built() { return true; }

std::string kdl_description() {
#ifdef EVOIK_BENCH_KDL_VERSION
  return std::string("Orocos KDL ") + EVOIK_BENCH_KDL_VERSION;
#else
  return "Orocos KDL";
#endif
}

std::unique_ptr<PeerSolver> make_kdl_lma(const RobotModel& robot, const Tolerance& tol, int max_iterations) {
  return std::make_unique<KdlLma>(robot, tol, max_iterations);
}

std::unique_ptr<PeerSolver> make_kdl_nr_jl(const RobotModel& robot, const Tolerance& tol, int max_iterations) {
  return std::make_unique<KdlNrJl>(robot, tol, max_iterations);
}

std::vector<std::unique_ptr<PeerSolver>> make_kdl_solvers(const RobotModel& robot, const Tolerance& tol,
                                                          int max_iterations) {
  std::vector<std::unique_ptr<PeerSolver>> v;
  v.push_back(make_kdl_lma(robot, tol, max_iterations));
  v.push_back(make_kdl_nr_jl(robot, tol, max_iterations));
  return v;
}

std::unique_ptr<PeerSolver> make_kdl_position_solver(const RobotModel& robot, const Tolerance& tol, int max_iterations) {
  return std::make_unique<KdlLma>(robot, tol, max_iterations, true);
}

Eigen::Isometry3d kdl_tool_pose(const RobotModel& robot, const Eigen::VectorXd& q) {
  const KDL::Chain chain = make_chain(robot);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::Frame F;
  if (fk.JntToCart(to_jnt(q), F) < 0) throw Error("KDL forward kinematics failed");
  return from_kdl(F);
}

#else  // no KDL

bool kdl_built() { return false; }
std::string kdl_description() { return "KDL: not built"; }
std::vector<std::unique_ptr<PeerSolver>> make_kdl_solvers(const RobotModel&, const Tolerance&, int) { return {}; }
std::unique_ptr<PeerSolver> make_kdl_lma(const RobotModel&, const Tolerance&, int) { return nullptr; }
std::unique_ptr<PeerSolver> make_kdl_nr_jl(const RobotModel&, const Tolerance&, int) { return nullptr; }
std::unique_ptr<PeerSolver> make_kdl_position_solver(const RobotModel&, const Tolerance&, int) { return nullptr; }
Eigen::Isometry3d kdl_tool_pose(const RobotModel&, const Eigen::VectorXd&) {
  throw Error("KDL: not built (install liborocos-kdl-dev and reconfigure)");
}

#endif

}  // namespace evoik::bench
