/* evoik from C (C99): a Puma 560 target of the paper's Table II solved, its
 * answer checked with evoik_fk, and a batch of targets solved in one call.
 * Built and run by the test suite (tests/c_api.cmake); exit 0 when every check
 * holds. Link with -levoik_c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "evoik/evoik.h"

static int check(int rc, const char* what) {
  if (rc != EVOIK_OK) {
    fprintf(stderr, "%s: error %d: %s\n", what, rc, evoik_last_error());
    exit(1);
  }
  return rc;
}

int main(void) {
  evoik_solver* solver = NULL;
  check(evoik_solver_create(&solver, "puma560", "{\"tol-pos\": 0.01, \"tol-ori\": 0.001}"), "evoik_solver_create");
  const int n = evoik_dof(solver);
  printf("evoik %s, %d joints, %s\n", evoik_version(), n, evoik_backend_description(solver));

  /* Table II, Puma row 3: -280, 360, 700 mm; ZYX 30, 15, -60 deg, as a quaternion */
  const double d = 3.14159265358979323846 / 180.0, a = 30 * d, b = 15 * d, c = -60 * d;
  const double target[7] = {-0.280, 0.360, 0.700,
                            sin(c / 2) * cos(b / 2) * cos(a / 2) - cos(c / 2) * sin(b / 2) * sin(a / 2),
                            cos(c / 2) * sin(b / 2) * cos(a / 2) + sin(c / 2) * cos(b / 2) * sin(a / 2),
                            cos(c / 2) * cos(b / 2) * sin(a / 2) - sin(c / 2) * sin(b / 2) * cos(a / 2),
                            cos(c / 2) * cos(b / 2) * cos(a / 2) + sin(c / 2) * sin(b / 2) * sin(a / 2)};
  double q[32], pose[7], err_mm = 0, err_deg = 0;
  int status = -1, generations = 0;
  check(evoik_solve(solver, 1, target, NULL, 0, q, &status, &generations, &err_mm, &err_deg), "evoik_solve");
  printf("status %d after %d generations, %.2e mm, %.2e deg; joints (rad):", status, generations, err_mm, err_deg);
  for (int j = 0; j < n; ++j) printf(" %.6f", q[j]);
  printf("\n");
  check(evoik_fk(solver, 1, q, pose), "evoik_fk");
  const double dp = sqrt(pow(pose[0] - target[0], 2) + pow(pose[1] - target[1], 2) + pow(pose[2] - target[2], 2)) * 1000.0;
  if (status != EVOIK_CONVERGED || dp > 0.0101) {
    fprintf(stderr, "not solved: status %d, FK of the answer %.3e mm off\n", status, dp);
    return 1;
  }

  /* a batch: the FK of 1000 joint vectors within the limits, solved in one call */
  enum { count = 1000 };
  double lo[32], hi[32];
  check(evoik_joint_limits(solver, lo, hi, NULL), "evoik_joint_limits");
  double* joints = malloc(sizeof(double) * count * (size_t)n);
  double* poses = malloc(sizeof(double) * count * 7);
  double* answers = malloc(sizeof(double) * count * (size_t)n);
  int* statuses = malloc(sizeof(int) * count);
  srand(1);
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < n; ++j) joints[i * n + j] = lo[j] + (hi[j] - lo[j]) * (rand() / (double)RAND_MAX);
  check(evoik_fk(solver, count, joints, poses), "evoik_fk");
  check(evoik_solve(solver, count, poses, NULL, 0, answers, statuses, NULL, NULL, NULL), "evoik_solve");
  int converged = 0;
  for (int i = 0; i < count; ++i) converged += statuses[i] == EVOIK_CONVERGED;
  printf("batch: %d of %d converged\n", converged, count);
  free(joints);
  free(poses);
  free(answers);
  free(statuses);
  evoik_solver_destroy(solver);
  return converged == count ? 0 : 1;
}
