# cmake -P script run by the install_consumer test:
#   -DBUILD_DIR=<evoik build tree> -DPREFIX=<install prefix> -DCONSUMER_SRC=<tests/consumer>
#   -DCONSUMER_BUILD=<scratch build dir> -DCXX=<compiler> -DGENERATOR=<generator>
#   optional: -DCXX_FLAGS, -DC_FLAGS, -DEXE_LINKER_FLAGS (the build's: a sanitizer's),
#   -DPYTHON=<interpreter> -DPYTHON_DIR=<module dir under the prefix>, -DPYTHON_PRELOAD=<sanitizer runtime>
# Installs the build tree into PREFIX, then configures, builds and runs the
# consumer against it through find_package(evoik).
foreach(v BUILD_DIR PREFIX CONSUMER_SRC CONSUMER_BUILD CXX GENERATOR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run.cmake: -D${v}=... is required")
  endif()
endforeach()

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_consumer: ${what} failed (${rc})\n$ ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# Fresh each time, so that a stale prefix or cache cannot hide a broken package.
file(REMOVE_RECURSE "${PREFIX}" "${CONSUMER_BUILD}")

step("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}")
foreach(f include/evoik/robot_model.hpp include/evoik/solver.hpp include/evoik/evoik.h bin/evoik bin/evoik-urdf)
  if(NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "install_consumer: ${PREFIX}/${f} was not installed")
  endif()
endforeach()
file(GLOB_RECURSE config "${PREFIX}/*/evoikConfig.cmake")
if(NOT config)
  message(FATAL_ERROR "install_consumer: no evoikConfig.cmake under ${PREFIX}")
endif()

# Only the install prefix on the search path: the build tree must not leak in.
step("configure the consumer" ${CMAKE_COMMAND} -S "${CONSUMER_SRC}" -B "${CONSUMER_BUILD}" -G "${GENERATOR}"
     "-DCMAKE_PREFIX_PATH=${PREFIX}" "-DCMAKE_CXX_COMPILER=${CXX}" -DCMAKE_BUILD_TYPE=Release
     "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_C_FLAGS=${C_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}"
     -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DEVOIK_README=${CONSUMER_SRC}/../../README.md")
step("build the consumer" ${CMAKE_COMMAND} --build "${CONSUMER_BUILD}")
step("run the consumer" "${CONSUMER_BUILD}/app")
if(NOT step_output MATCHES "^ok")
  message(FATAL_ERROR "install_consumer: app printed '${step_output}', expected 'ok'")
endif()
message(STATUS "install_consumer: ${step_output}")
step("run the README's C++ example" "${CONSUMER_BUILD}/readme_example")
if(NOT step_output MATCHES " rad after [0-9]+ generations")
  message(FATAL_ERROR "install_consumer: the README's example printed '${step_output}'")
endif()
message(STATUS "install_consumer: the README's example: ${step_output}")
if(EXISTS "${CONSUMER_BUILD}/app_avx")  # (built where the CPU has AVX)
  step("run the consumer built with -mavx" "${CONSUMER_BUILD}/app_avx")
  if(NOT step_output MATCHES "^ok")
    message(FATAL_ERROR "install_consumer: app_avx printed '${step_output}', expected 'ok'")
  endif()
  message(STATUS "install_consumer: with -mavx: ${step_output}")
endif()
step("run the C consumer" "${CONSUMER_BUILD}/c_app")
if(NOT step_output MATCHES "batch: 1000 of 1000 converged")
  message(FATAL_ERROR "install_consumer: c_app printed '${step_output}'")
endif()

# the Python module, installed beside the library, finds it with no help (no EVOIK_C_LIBRARY)
if(PYTHON)
  if(NOT EXISTS "${PREFIX}/${PYTHON_DIR}/evoik.py")
    message(FATAL_ERROR "install_consumer: ${PREFIX}/${PYTHON_DIR}/evoik.py was not installed")
  endif()
  # (a script file: semicolons in a -c argument would split it into a CMake list)
  file(WRITE "${CONSUMER_BUILD}/use_evoik.py"
       "import sys\nsys.path.insert(0, '${PREFIX}/${PYTHON_DIR}')\nimport evoik\n"
       "s = evoik.Solver('ur5', threads=1)\nprint('python:', s.solve(s.fk(s.home)).status, evoik.__file__)\n")
  # (a sanitized build: the interpreter with the sanitizer's runtime preloaded, as tests/CMakeLists.txt says)
  set(preload "")
  if(PYTHON_PRELOAD)
    set(preload "LD_PRELOAD=${PYTHON_PRELOAD}" "ASAN_OPTIONS=$ENV{ASAN_OPTIONS}:detect_leaks=0")
  endif()
  step("run the installed Python module" ${CMAKE_COMMAND} -E env --unset=EVOIK_C_LIBRARY ${preload} ${PYTHON} "${CONSUMER_BUILD}/use_evoik.py")
  if(NOT step_output MATCHES "^python: converged ${PREFIX}")
    message(FATAL_ERROR "install_consumer: the installed Python module printed '${step_output}'")
  endif()
  message(STATUS "install_consumer: ${step_output}")
endif()
