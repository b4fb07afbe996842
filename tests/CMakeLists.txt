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
target_compile_definitions(evoik_tests PRIVATE EVOIK_VERSION_STRING="${PROJECT_VERSION}")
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

# Further ctest entries (CLI scripts, install consumer, bench smoke tests) live
# in tests/*.cmake, one file per area.
file(GLOB EVOIK_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT EVOIK_TEST_CMAKE)
foreach(f IN LISTS EVOIK_TEST_CMAKE)
  include(${f})
endforeach()
