# host/tools/urdf_to_evoik.py (URDF chain -> evoik robot file): its tests in
# tests/urdf/test_urdf_to_evoik.py, run with the Python 3 interpreter against
# the CLI. Included by tests/CMakeLists.txt.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME urdf.to_evoik
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/urdf/test_urdf_to_evoik.py $<TARGET_FILE:evoik-cli>)
  set_tests_properties(urdf.to_evoik PROPERTIES LABELS urdf TIMEOUT 300)  # unittest's exit code
  # the installed converter runs and says where it is
  add_test(NAME urdf.help COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/host/tools/urdf_to_evoik.py --help)
  set_tests_properties(urdf.help PROPERTIES LABELS urdf PASS_REGULAR_EXPRESSION "URDF chain")
else()
  message(STATUS "evoik tests: no Python 3 interpreter: host/tools/urdf_to_evoik.py is not tested (apt-get install python3)")
endif()
