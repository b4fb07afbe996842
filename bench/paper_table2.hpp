#pragma once
// The paper's Table II (a)-(d), row by row: the four "arbitrarily chosen test
// cases" printed per robot. Header-only data, shared by the bench (which
// solves these rows, table2_rows.cpp) and the tests (which check the FK of
// the printed joints, tests/test_kinematics.cpp).
#include <string>
#include <vector>

namespace evoik::bench {

struct PaperRow {
  std::string robot;
  int row;                   ///< 1-based row within the robot's sub-table
  std::vector<double> pose;  ///< x, y, z (mm), phi_r, phi_p, phi_y (deg), as printed
  std::vector<double> joints;  ///< the printed joint solution, deg (Scara d3: mm)
  int iterations;            ///< "# of iterations", the proposed method (u = 4)
  int iterations_parallel;   ///< the same column, the predecessor's parallel method (u = 1)
  double error_mm;           ///< the "Error Position" column
  double error_deg;          ///< the "Error Orientation" column
};

inline const std::vector<PaperRow>& paper_table2_rows() {
  static const std::vector<PaperRow> rows = {
      {"puma560", 1, {164, 415, 165, 90, 30, 60}, {-85.4, -97.5, -23.19, 122.12, 92.59, 3.47}, 11, 46, 0.51, 0.41},
      {"puma560", 2, {543, -587, 43, 45, -15, 60}, {143.52, -143.21, 30.13, -178.31, 5.07, -74.51}, 9, 22, 0.72, 0.42},
      {"puma560", 3, {-280, 360, 700, 30, 15, -60}, {108.33, -33.85, 39.54, 3.92, 55.36, -73.34}, 13, 25, 1.02, 0.22},
      {"puma560", 4, {140, 600, 560, -60, 0, -15}, {-87.95, -122.70, 70.64, 165.35, 120.04, 143.79}, 10, 25, 1.01, 0.26},
      {"kuka", 1, {-560, 730, 1300, 45, -30, 30}, {123.12, -163.63, 68.77, 159.31, 120.49, 74.31}, 9, 33, 0.84, 0.54},
      {"kuka", 2, {560, 720, 1400, 30, 15, -60}, {40.04, 174.40, 65.23, -71.62, -61.03, 142.04}, 14, 28, 0.02, 0.00},
      {"kuka", 3, {280, 1200, 1120, -60, 0, -15}, {78.96, -136.20, 70.48, 11.59, -104.05, -44.84}, 11, 51, 0.52, 0.02},
      {"kuka", 4, {-920, -430, 822, 75, -15, 45}, {-161.98, 131.60, 99.47, 147.37, 87.36, 104.31}, 16, 31, 0.54, 0.01},
      {"pa10-7c", 1, {450, 80, 120, 90, 15, -60}, {158.49, -177.72, -35.12, 124.77, 158.94, 69.23, 92.62}, 14, 27, 0.02, 0.54},
      {"pa10-7c", 2, {-180, -260, 200, -90, -30, 90}, {108.97, -74.95, -64.13, -131.99, 57.32, -144.37, -152.85}, 11, 24, 0.94, 0.05},
      {"pa10-7c", 3, {-140, 275, 140, -90, 0, -15}, {68.16, 74.34, 36.42, 130.90, 69.87, 125.83, 71.63}, 23, 32, 0.75, 0.11},
      {"pa10-7c", 4, {-170, 100, 60, -30, 30, 15}, {83.80, -116.41, -37.95, -148.13, -21.30, 59.07, -46.61}, 12, 40, 0.75, 0.07},
      {"scara", 1, {350, 250, 120, 75, 0, 0}, {-18.89, 89.98, -34.50, -3.07}, 10, 18, 0.18, 0.28},
      {"scara", 2, {-175, -250, -200, 90, 0, 0}, {157.57, 121.64, 85.50, -170.03}, 17, 29, 0.14, 0.26},
      {"scara", 3, {300, -475, -140, 30, 0, 0}, {-33.48, -41.41, 25.50, 75.38}, 9, 16, 0.87, 0.09},
      {"scara", 4, {175, 450, 400, -30, 0, 0}, {24.65, 74.05, -314.50, 128.63}, 11, 21, 0.72, 0.02},
  };
  return rows;
}

}  // namespace evoik::bench
