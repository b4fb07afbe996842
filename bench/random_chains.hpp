#pragma once
// Random serial chains: "any serial manipulator, revolute and prismatic joints
// in any mix", drawn from a seed, for the property tests (tests/) and the
// chains experiment of evoik-bench. Header-only so that the tests have it
// without the bench, like paper_table2.hpp.
//
// Per joint, independently: prismatic with probability 0.3; a = 0 (0.4) or
// uniform in [0.05, 0.5] m; d = 0 (0.5) or uniform in [0.05, 0.4] m; alpha 0,
// +90 deg, -90 deg (0.25 each) or uniform in [-180, 180] deg; theta 0 (0.5) or
// uniform in [-180, 180] deg. Revolute joints are limited to +-w with w
// uniform in [90, 180] deg (0.8) or continuous; prismatic ones to [-l1, l2]
// with l1, l2 uniform in [0.1, 0.4] m. Standard or modified D-H (0.5 each);
// a tool offset (0.5) of up to 0.1 m per axis turned by random ZYX angles.
// Home is all zeros, inside every range. So chains have parallel, orthogonal
// and skew axes, coincident origins (a = d = 0), several prismatic joints
// (parallel ones too), and redundancy past six joints.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "evoik/pose.hpp"
#include "evoik/robot_model.hpp"

namespace evoik::bench {

/// Chain `index` of `dof` joints for a seed (index and dof mixed into the
/// stream, so that each chain is reproducible on its own). SI units declared.
inline RobotModel random_chain(std::uint64_t seed, int dof, int index = 0) {
  std::mt19937_64 g(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(dof) * 1000003ull + static_cast<std::uint64_t>(index));
  // uniform in [0, 1) from the engine's top 53 bits: mt19937_64's output is fixed by the standard, where
  // std::uniform_real_distribution's is not, so every standard library draws the same chains
  const auto u = [&g] { return static_cast<double>(g() >> 11) * 0x1.0p-53; };
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(); };
  const double deg = M_PI / 180.0;
  std::vector<Joint> joints;
  for (int i = 0; i < dof; ++i) {
    Joint j;
    j.type = u() < 0.3 ? JointType::Prismatic : JointType::Revolute;
    j.a = u() < 0.4 ? 0.0 : in(0.05, 0.5);
    j.d = u() < 0.5 ? 0.0 : in(0.05, 0.4);
    const double pick = u();
    j.alpha = pick < 0.25 ? 0.0 : pick < 0.5 ? 90 * deg : pick < 0.75 ? -90 * deg : in(-180, 180) * deg;
    j.theta = u() < 0.5 ? 0.0 : in(-180, 180) * deg;
    if (j.type == JointType::Prismatic) {
      j.limited = true;
      j.min = -in(0.1, 0.4);
      j.max = in(0.1, 0.4);
    } else if (u() < 0.8) {
      j.limited = true;
      j.max = in(90, 180) * deg;
      j.min = -j.max;
    }
    joints.push_back(j);
  }
  const DhConvention convention = u() < 0.5 ? DhConvention::Standard : DhConvention::Modified;
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  if (u() < 0.5) {
    const Eigen::Vector3d xyz(in(-0.1, 0.1), in(-0.1, 0.1), in(-0.1, 0.1));
    const Eigen::Vector3d zyx(in(-M_PI, M_PI), in(-M_PI / 2, M_PI / 2), in(-M_PI, M_PI));
    tool = pose_from_xyz_zyx(xyz, zyx);
  }
  return RobotModel("random" + std::to_string(dof) + "-" + std::to_string(index), convention, Units{}, std::move(joints),
                    Eigen::VectorXd::Zero(dof), tool);
}

}  // namespace evoik::bench
