find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp is part of one GoogleTest binary; OpenCL tests
# (test_opencl_*.cpp) only when the OpenCL backend is built.
file(GLOB EVOIK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT EVOIK_WITH_OPENCL)
  list(FILTER EVOIK_TEST_SOURCES EXCLUDE REGEX "test_opencl_[^/]*\\.cpp$")
endif()
if(NOT EVOIK_BUILD_BENCH)
  list(FILTER EVOIK_TEST_SOURCES EXCLUDE REGEX "test_bench_[^/]*\\.cpp$")
endif()
add_executable(evoik_tests ${EVOIK_TEST_SOURCES})
# ${PROJECT_SOURCE_DIR}: bench/paper_table2.hpp (header-only data, also without the bench)
target_include_directories(evoik_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/host/src ${PROJECT_SOURCE_DIR}/kernels
                                               ${PROJECT_SOURCE_DIR})
target_link_libraries(evoik_tests PRIVATE evoik evoik_c GTest::gtest GTest::gtest_main)
target_compile_definitions(evoik_tests PRIVATE EVOIK_TEST_PROJECT_VERSION="${PROJECT_VERSION}")
if(EVOIK_WITH_OPENCL)
  target_link_libraries(evoik_tests PRIVATE OpenCL::OpenCL)
  target_compile_definitions(evoik_tests PRIVATE CL_TARGET_OPENCL_VERSION=120)
endif()
if(EVOIK_BUILD_BENCH AND TARGET evoik_bench_core)
  target_link_libraries(evoik_tests PRIVATE evoik_bench_core)
endif()
target_compile_definitions(evoik_tests PRIVATE
  EVOIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EVOIK_CLI="$<TARGET_FILE:evoik-cli>")
add_dependencies(evoik_tests evoik-cli)
gtest_discover_tests(evoik_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# A sanitized build (CMakePresets.json's asan, tsan): Python, not built with the
# sanitizer, loads the sanitized libevoik_c.so only with the sanitizer's runtime
# preloaded, and with libstdc++ (the runtime finds the __cxa_throw it wraps when
# it starts, or fails its check at the library's first throw).
# EVOIK_SANITIZER_PRELOAD is that LD_PRELOAD ("" in other builds); the Python
# tests that load the library set it, and nothing else does (it would run
# cmake, make and the compiler under the sanitizer too).
set(EVOIK_SANITIZER_PRELOAD "")
foreach(_san_flag_runtime "address;libasan.so" "thread;libtsan.so")
  list(GET _san_flag_runtime 0 _san)
  list(GET _san_flag_runtime 1 _runtime)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=([a-z,]*,)?${_san}(,|$| )" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_runtime} OUTPUT_VARIABLE _runtime_path
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6 OUTPUT_VARIABLE _libstdcxx_path
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(EVOIK_SANITIZER_PRELOAD "${_runtime_path}:${_libstdcxx_path}")
  endif()
endforeach()
# LSan would report the Python interpreter's own allocations, never freed at exit
# (it is not built with ASan), as leaks: leak checking stays on in every sanitized
# program but the interpreter.
set(EVOIK_PYTHON_SANITIZER_ENV "")
if(EVOIK_SANITIZER_PRELOAD)
  set(EVOIK_PYTHON_SANITIZER_ENV "LD_PRELOAD=set:${EVOIK_SANITIZER_PRELOAD}" "ASAN_OPTIONS=string_append::detect_leaks=0")
endif()

# Further ctest entries (CLI scripts, install consumer, bench smoke tests) live
# in tests/*.cmake, one file per area.
file(GLOB EVOIK_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT EVOIK_TEST_CMAKE)
foreach(f IN LISTS EVOIK_TEST_CMAKE)
  include(${f})
endforeach()
