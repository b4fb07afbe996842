/* Solvers made on several threads at once, each process's first use of
 * OpenCL (PoCL starts up lazily, and its start-up is not thread-safe: evoik
 * must serialise the device enumeration). Each of ROUNDS child processes
 * makes THREADS solvers at once with the backend given as argv[1]; exit 0
 * when every solver was made (or, for "auto", made on some backend), 1
 * otherwise, with each failure printed. Built and run by tests/c_api.cmake. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "evoik/evoik.h"

enum { THREADS = 4, ROUNDS = 6 };
static char options[64];
static int failed[THREADS];

static void* make(void* arg) {
  const int k = (int)(size_t)arg;
  evoik_solver* s = NULL;
  const int rc = evoik_solver_create(&s, "ur5", options);
  if (rc != EVOIK_OK) {
    fprintf(stderr, "thread %d: error %d: %s\n", k, rc, evoik_last_error());
    failed[k] = 1;
  }
  evoik_solver_destroy(s);
  return NULL;
}

static int one_round(void) {
  pthread_t t[THREADS];
  for (size_t k = 0; k < THREADS; ++k)
    if (pthread_create(&t[k], NULL, make, (void*)k) != 0) return 1;
  int bad = 0;
  for (int k = 0; k < THREADS; ++k) {
    pthread_join(t[k], NULL);
    bad |= failed[k];
  }
  return bad;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s BACKEND\n", argv[0]);
    return 2;
  }
  /* "threads": 1 where the backend takes it (the threads pool of "auto" too) */
  snprintf(options, sizeof options, strcmp(argv[1], "opencl") == 0 ? "{\"backend\": \"%s\"}" : "{\"backend\": \"%s\", \"threads\": 1}",
           argv[1]);
  int bad = 0;
  for (int r = 0; r < ROUNDS; ++r) {
    fflush(NULL);
    const pid_t pid = fork();
    if (pid < 0) return 1;
    if (pid == 0) _exit(one_round());
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      if (WIFSIGNALED(status)) fprintf(stderr, "round %d: killed by signal %d\n", r, WTERMSIG(status));
      else fprintf(stderr, "round %d: a solver was not made\n", r);
      bad = 1;
    }
  }
  printf("%s: %d rounds of %d solvers made at once: %s\n", argv[1], ROUNDS, THREADS, bad ? "FAILED" : "all made");
  return bad;
}
