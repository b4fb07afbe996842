# evoik-bench: the paper's experiments, the peers (Orocos KDL, optional), batch
# throughput and a report. The statistics and experiment code is the static
# library evoik_bench_core, linked into evoik-bench and into the test binary.

option(EVOIK_BENCH_WITH_KDL "Compare with Orocos KDL when it is installed (liborocos-kdl-dev)" ON)

add_library(evoik_bench_core STATIC
  stats.cpp
  common.cpp
  kdl_peer.cpp
  table2.cpp
  table2_rows.cpp
  figures.cpp
  peers.cpp
  solutions.cpp
  orientation.cpp
  reach.cpp
  path.cpp
  budget.cpp
  chains.cpp
  stall.cpp
  report.cpp)
# users include "bench/stats.hpp" etc.
target_include_directories(evoik_bench_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evoik_bench_core PUBLIC evoik nlohmann_json::nlohmann_json)

set(EVOIK_BENCH_KDL_FOUND OFF)
if(EVOIK_BENCH_WITH_KDL)
  # The Debian package ships a config file without an imported target.
  find_package(orocos_kdl QUIET)
  find_path(EVOIK_KDL_INCLUDE_DIR kdl/chainiksolverpos_lma.hpp HINTS ${orocos_kdl_INCLUDE_DIRS})
  find_library(EVOIK_KDL_LIBRARY NAMES orocos-kdl HINTS ${orocos_kdl_LIBRARY_DIRS})
  if(EVOIK_KDL_INCLUDE_DIR AND EVOIK_KDL_LIBRARY)
    set(EVOIK_BENCH_KDL_FOUND ON)
    target_include_directories(evoik_bench_core SYSTEM PRIVATE ${EVOIK_KDL_INCLUDE_DIR})
    target_link_libraries(evoik_bench_core PUBLIC ${EVOIK_KDL_LIBRARY})
    target_compile_definitions(evoik_bench_core PUBLIC EVOIK_BENCH_HAVE_KDL=1
      PRIVATE EVOIK_BENCH_KDL_VERSION="${orocos_kdl_VERSION}")
    message(STATUS "evoik-bench: Orocos KDL ${orocos_kdl_VERSION} found (${EVOIK_KDL_LIBRARY})")
  endif()
endif()
if(NOT EVOIK_BENCH_KDL_FOUND)
  message(STATUS "evoik-bench: Orocos KDL not found: the peers experiment reports 'KDL: not built'")
endif()

add_executable(evoik-bench main.cpp)
target_link_libraries(evoik-bench PRIVATE evoik_bench_core CLI11::CLI11)
