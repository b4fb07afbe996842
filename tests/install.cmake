# The installed package works: `cmake --install` the build tree into a scratch
# prefix, then build and run tests/consumer against it with find_package(evoik).
# One sequential test (tests/consumer/run.cmake does the steps). Included by
# tests/CMakeLists.txt.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DPREFIX=${CMAKE_BINARY_DIR}/install-test
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${CMAKE_BINARY_DIR}/install-test-consumer
    -DCXX=${CMAKE_CXX_COMPILER}
    # a sanitized build's static libevoik.a links only into a program built with the same flags
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DC_FLAGS=${CMAKE_C_FLAGS}" "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DPYTHON_PRELOAD=${EVOIK_SANITIZER_PRELOAD}"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DPYTHON=${Python3_EXECUTABLE}" "-DPYTHON_DIR=$<IF:$<BOOL:${EVOIK_PYTHON_DIR}>,${EVOIK_PYTHON_DIR},lib/python3/dist-packages>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
# It installs what the build produced (library, headers, CLI): those must exist.
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 LABELS install)

# Without EVOIK_PYTHON_DIR the module goes where python3 itself searches under
# the install prefix (cmake/InstallPythonModule.cmake): installed with DESTDIR
# under the prefix of one of python3's own package folders (Debian's:
# /usr/local), it must land in that folder and import from there.
if(Python3_Interpreter_FOUND AND NOT EVOIK_PYTHON_DIR)
  add_test(NAME install_python_site
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DDESTDIR=${CMAKE_BINARY_DIR}/install-site-test
      -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/python_site.cmake)
  set_tests_properties(install_python_site PROPERTIES TIMEOUT 120 LABELS install)
endif()
