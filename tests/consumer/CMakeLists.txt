# A tiny project that uses an installed evoik through its CMake package,
# built by the install_consumer test (tests/install.cmake): the C++ library
# (main.cpp) and the C interface (../c_api/example.c).
cmake_minimum_required(VERSION 3.25)
project(evoik_consumer LANGUAGES CXX C)

# An older standard asked for on purpose: evoik::evoik requires C++17 (cxx_std_17), which must win over it
# (main.cpp asserts it; the installed headers are -isystem, so a C++14 build would only warn, if that).
set(CMAKE_CXX_STANDARD 14)

find_package(evoik REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE evoik::evoik)

# The README's C++ example, as it stands there (run.cmake runs it): the
# first ```cpp block of README.md, written into the build folder.
if(DEFINED EVOIK_README)
  file(READ "${EVOIK_README}" readme)
  string(FIND "${readme}" "```cpp\n" at)
  if(at LESS 0)
    message(FATAL_ERROR "no ```cpp block in ${EVOIK_README}")
  endif()
  math(EXPR at "${at} + 7")
  string(SUBSTRING "${readme}" ${at} -1 rest)
  string(FIND "${rest}" "```" end)
  string(SUBSTRING "${rest}" 0 ${end} example)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp" "${example}")
  add_executable(readme_example "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp")
  target_link_libraries(readme_example PRIVATE evoik::evoik)
endif()

# The same program built with AVX, where the CPU has it: Eigen would align
# its fixed-size types to 32 bytes there, and the library's structs had
# another layout (a crash in the first batch; a review). The package's
# EIGEN_MAX_ALIGN_BYTES=16 keeps them one.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx EVOIK_CONSUMER_MAVX)
if(EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo cpuinfo)
endif()
if(EVOIK_CONSUMER_MAVX AND cpuinfo MATCHES "[ \t]avx[ \t\n]")
  add_executable(app_avx main.cpp)
  target_compile_options(app_avx PRIVATE -mavx)
  target_link_libraries(app_avx PRIVATE evoik::evoik)
endif()

# the C interface: the C example against the installed libevoik_c.so
add_executable(c_app ${CMAKE_CURRENT_SOURCE_DIR}/../c_api/example.c)
set_target_properties(c_app PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(c_app PRIVATE evoik::evoik_c m)
