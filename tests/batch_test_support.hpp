#pragma once
// Shared by the batch tests: input rows made from the reference FK, and the
// CSV files written and read back.
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"

namespace evoik::test {

/// A pose as a CSV row x,y,z,a,b,c in the robot's units (ZYX angles).
inline std::string pose_row(const RobotModel& r, const Eigen::Isometry3d& T) {
  const Units u = r.declared_units();
  const Eigen::Vector3d p = T.translation() / u.metres_per_unit(), zyx = zyx_from_rotation(T.linear()) / u.radians_per_unit();
  std::ostringstream s;
  s << std::setprecision(15) << p.x() << "," << p.y() << "," << p.z() << "," << zyx.x() << "," << zyx.y() << "," << zyx.z();
  return s.str();
}

/// A pose as a CSV row x,y,z,qx,qy,qz,qw (vector part first) or
/// x,y,z,qw,qx,qy,qz (scalar_first), position in the robot's length unit.
inline std::string quaternion_row(const RobotModel& r, const Eigen::Isometry3d& T, bool scalar_first = false) {
  const Eigen::Vector3d p = T.translation() / r.declared_units().metres_per_unit();
  const Eigen::Quaterniond q(T.linear());
  std::ostringstream s;
  s << std::setprecision(17) << p.x() << "," << p.y() << "," << p.z() << ",";
  if (scalar_first) s << q.w() << "," << q.x() << "," << q.y() << "," << q.z();
  else s << q.x() << "," << q.y() << "," << q.z() << "," << q.w();
  return s.str();
}

/// x,y,z (mm),a,b,c (deg) of the puma560's tool at random joints.
inline std::vector<std::string> target_rows(int count, std::uint64_t seed, std::vector<Eigen::Isometry3d>* poses = nullptr) {
  const RobotModel r = load_catalog_robot("puma560");
  std::mt19937_64 rng(seed);
  std::vector<std::string> rows;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(r.dof());
    for (int j = 0; j < r.dof(); ++j) q[j] = std::uniform_real_distribution<double>(r.joint(j).min, r.joint(j).max)(rng);
    const Eigen::Isometry3d T = tool_pose(r, q);
    if (poses) poses->push_back(T);
    rows.push_back(pose_row(r, T));
  }
  return rows;
}

inline void write_file(const std::filesystem::path& p, const std::string& header, const std::vector<std::string>& rows) {
  std::ofstream f(p);
  f << header << "\n";
  for (const auto& r : rows) f << r << "\n";
}

/// The fields of every line (a trailing comma gives an empty last field).
inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& p) {
  std::vector<std::vector<std::string>> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    out.push_back(fields);
  }
  return out;
}

}  // namespace evoik::test
