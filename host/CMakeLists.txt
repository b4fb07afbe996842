file(GLOB EVOIK_ROBOT_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/robots/*.yaml)
list(SORT EVOIK_ROBOT_FILES)
evoik_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_robots.cpp
  NAMESPACE evoik::detail FUNCTION embedded_robots FILES ${EVOIK_ROBOT_FILES})

set(EVOIK_SOURCES
  src/errors.cpp
  src/pose.cpp
  src/robot_model.cpp
  src/robot_file.cpp
  src/kinematics.cpp
  src/thread_pool.cpp
  src/threads_backend.cpp
  src/solver.cpp
  src/reach.cpp
  src/path.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_robots.cpp)

if(EVOIK_WITH_OPENCL)
  file(GLOB EVOIK_KERNEL_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/kernels/*.cl ${PROJECT_SOURCE_DIR}/kernels/*.h)
  list(SORT EVOIK_KERNEL_FILES)
  evoik_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_kernels.cpp
    NAMESPACE evoik::detail FUNCTION embedded_kernels FILES ${EVOIK_KERNEL_FILES})
  file(GLOB EVOIK_OPENCL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/opencl/*.cpp)
  list(APPEND EVOIK_SOURCES ${EVOIK_OPENCL_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/embedded_kernels.cpp)
endif()

add_library(evoik ${EVOIK_SOURCES})
add_library(evoik::evoik ALIAS evoik)
# evoik/version.hpp: the project's version for consumers' #if (installed beside the other headers)
configure_file(include/evoik/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/evoik/version.hpp @ONLY)
target_include_directories(evoik
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/kernels)
target_link_libraries(evoik PUBLIC Eigen3::Eigen PRIVATE yaml-cpp Threads::Threads)
# the public headers are C++17 (inline variables): a consumer gets at least that standard
target_compile_features(evoik PUBLIC cxx_std_17)
# Eigen's alignment of fixed-size types (the layout of evoik's public
# structs) and its heap allocator (who frees a VectorXd the library made):
# 16 bytes and malloc itself, x86-64 Linux's defaults without AVX, here and
# in every program that links evoik, whatever its -m flags. With -mavx a
# program got 32 bytes and Eigen's own aligned allocator, so its structs did
# not match the library's and it freed the library's vectors as its own (a
# crash in its first batch). evoik/detail/eigen_abi.hpp checks both.
# (x86-64 Linux only: elsewhere Eigen's own choices stand, and the check too.)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_compile_definitions(evoik PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(EVOIK_WITH_OPENCL)
  target_link_libraries(evoik PRIVATE OpenCL::OpenCL)
  target_compile_definitions(evoik PUBLIC EVOIK_HAS_OPENCL=1 PRIVATE CL_TARGET_OPENCL_VERSION=120)
endif()
set_target_properties(evoik PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The kernels in C++ (kernel_math.hpp, kernel_pack.hpp): sqrt without errno,
# so that packs get the vector instruction, and no FMA contraction, so that
# the threads backend's instruction sets (baseline, AVX2, AVX-512) round alike.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(evoik PRIVATE -fno-math-errno -ffp-contract=off)
endif()

# The CLI's commands and flags, also behind the C interface (its options are the solver flags)
add_library(evoik_cli_core STATIC cli/cli_common.cpp cli/commands.cpp cli/extra_commands.cpp cli/batch_command.cpp
  cli/reach_command.cpp cli/path_command.cpp cli/serve_command.cpp cli/csv_rows.cpp cli/output_file.cpp cli/json_options.cpp)
target_link_libraries(evoik_cli_core PUBLIC evoik CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(evoik_cli_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(evoik-cli cli/main.cpp)
set_target_properties(evoik-cli PROPERTIES OUTPUT_NAME evoik)
target_link_libraries(evoik-cli PRIVATE evoik_cli_core)

# The C interface (evoik/evoik.h): a shared library exporting the evoik_*
# functions only (the C++ libraries inside it stay hidden), for foreign-function
# callers (Python's ctypes) and C programs.
add_library(evoik_c SHARED capi/c_api.cpp)
add_library(evoik::evoik_c ALIAS evoik_c)
target_include_directories(evoik_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(evoik_c PRIVATE evoik_cli_core)
set_target_properties(evoik_c PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION 1)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # the C++ inside (ours, the standard library's templates) stays local
  target_link_options(evoik_c PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/capi/evoik_c.map)
  set_property(TARGET evoik_c APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/evoik_c.map)
endif()

# install: headers, library, CLI and a CMake package (find_package(evoik))
# (detail/embedded.hpp is the library's own: the catalog and kernels built in; version.hpp.in is configured)
install(DIRECTORY include/evoik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "embedded.hpp" EXCLUDE PATTERN "text_stream.hpp" EXCLUDE PATTERN "*.in" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/evoik/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evoik)
install(TARGETS evoik evoik_c EXPORT evoikTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS evoik-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# the URDF converter (Python 3, standard library only), as evoik-urdf
install(PROGRAMS tools/urdf_to_evoik.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME evoik-urdf)
# the Python module (ctypes over evoik_c, the standard library only): it finds the installed
# library by the relative path from its folder, so the install prefix may move
set(EVOIK_PYTHON_DIR "" CACHE STRING "where the evoik Python module is installed, under the prefix (empty: the folder python3 searches under the install prefix, else lib/python3/dist-packages)")
# (the folder it takes without EVOIK_PYTHON_DIR lies as deep, cmake/InstallPythonModule.cmake)
set(_evoik_py_rel "${EVOIK_PYTHON_DIR}")
if(NOT _evoik_py_rel)
  set(_evoik_py_rel "lib/python3/dist-packages")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${_evoik_py_rel}")
  set(EVOIK_PY_TO_LIB "${CMAKE_INSTALL_FULL_LIBDIR}")  # (an absolute path: os.path.join keeps it)
else()
  file(RELATIVE_PATH EVOIK_PY_TO_LIB "/prefix/${_evoik_py_rel}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
endif()
set(EVOIK_C_LIBRARY_NAME "${CMAKE_SHARED_LIBRARY_PREFIX}evoik_c${CMAKE_SHARED_LIBRARY_SUFFIX}.1")  # the soname (SOVERSION 1)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS include/evoik/evoik.h)  # (the version below)
file(STRINGS include/evoik/evoik.h _api REGEX "^#define EVOIK_C_API_VERSION [0-9]+")
string(REGEX REPLACE "^#define EVOIK_C_API_VERSION ([0-9]+).*$" "\\1" EVOIK_C_API_VERSION "${_api}")
configure_file(python/evoik.py.in ${CMAKE_BINARY_DIR}/python/evoik.py @ONLY)
if(EVOIK_PYTHON_DIR)
  install(FILES ${CMAKE_BINARY_DIR}/python/evoik.py DESTINATION ${EVOIK_PYTHON_DIR})
else()
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(EVOIK_PYTHON_SITE_DIRS "")
  if(Python3_Interpreter_FOUND)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import site; print(';'.join(site.getsitepackages()))"
                    OUTPUT_VARIABLE EVOIK_PYTHON_SITE_DIRS OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  install(CODE "set(EVOIK_PY_FILE \"${CMAKE_BINARY_DIR}/python/evoik.py\")\nset(EVOIK_PY_SITE_DIRS \"${EVOIK_PYTHON_SITE_DIRS}\")")
  install(SCRIPT ${PROJECT_SOURCE_DIR}/cmake/InstallPythonModule.cmake)
endif()
install(EXPORT evoikTargets NAMESPACE evoik:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evoik)
set(EVOIK_CONFIG_WITH_OPENCL ${EVOIK_WITH_OPENCL})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/evoikConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/evoikConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evoik)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/evoikConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/evoikConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/evoikConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evoik)
