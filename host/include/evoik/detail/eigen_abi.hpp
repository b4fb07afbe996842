#pragma once
// The Eigen settings evoik's public types depend on: the alignment of
// fixed-size types (Isometry3d in ProblemSetup and RobotModel) and the heap
// allocator of dynamic ones (the VectorXd in a Result, which the library
// allocates and the program frees). evoik is built with
// EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MALLOC_ALREADY_ALIGNED=1 (malloc, which
// aligns to 16 bytes on 64-bit Linux), and its CMake target passes both on.
// A program that includes these headers otherwise and builds with AVX
// (-mavx, -march=native) got 32 bytes and Eigen's own aligned allocator:
// other struct layouts than the library's, and vectors freed the wrong way
// (a crash in its first batch). This stops that build instead.
#include <Eigen/Core>

#if defined(__x86_64__) && defined(__linux__)  // (where evoik's CMake sets them; elsewhere Eigen's defaults stand)
static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == 16 && EIGEN_MAX_ALIGN_BYTES == 16 && EIGEN_MALLOC_ALREADY_ALIGNED == 1,
              "evoik is built with EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MALLOC_ALREADY_ALIGNED=1: link the evoik::evoik "
              "CMake target (it passes both on), or compile with -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1");
#endif
