# The C interface from C and from Python: tests/c_api/example.c built as C99
# against libevoik_c.so and run; tests/c_api/example.py run with the Python 3
# interpreter where one is found (ctypes, no other module). Included by
# tests/CMakeLists.txt.
enable_language(C)
add_executable(evoik_c_example ${CMAKE_CURRENT_SOURCE_DIR}/c_api/example.c)
set_target_properties(evoik_c_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(evoik_c_example PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(evoik_c_example PRIVATE evoik_c m)
add_test(NAME c_api.example_c COMMAND evoik_c_example)
set_tests_properties(c_api.example_c PROPERTIES PASS_REGULAR_EXPRESSION "batch: 1000 of 1000 converged" LABELS c_api)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME c_api.example_python
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/c_api/example.py $<TARGET_FILE:evoik_c>)
  set_tests_properties(c_api.example_python PROPERTIES PASS_REGULAR_EXPRESSION "500 of 500 converged" LABELS c_api)
  # the latency script of bench/ at a smoke-test size (no timing checked)
  add_test(NAME c_api.latency_python
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/c_api_latency.py $<TARGET_FILE:evoik_c> scara 50)
  set_tests_properties(c_api.latency_python PROPERTIES PASS_REGULAR_EXPRESSION "50 converged" LABELS "c_api;bench")
  # the Python module (host/python/evoik.py.in, configured into the build tree's python/)
  # (EVOIK_C_LIBRARY as a test property, not through `cmake -E env`: with a sanitizer's runtime preloaded, below,
  # cmake would run under ThreadSanitizer too, and never reaped the interpreter that had exited)
  add_test(NAME c_api.python_module
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/c_api/test_python_module.py ${CMAKE_BINARY_DIR}/python $<TARGET_FILE:evoik-cli>)
  set_tests_properties(c_api.python_module PROPERTIES LABELS c_api TIMEOUT 300 ENVIRONMENT "EVOIK_C_LIBRARY=$<TARGET_FILE:evoik_c>")
  if(EVOIK_PYTHON_SANITIZER_ENV)  # (tests/CMakeLists.txt)
    set_tests_properties(c_api.example_python c_api.latency_python c_api.python_module
      PROPERTIES ENVIRONMENT_MODIFICATION "${EVOIK_PYTHON_SANITIZER_ENV}")
  endif()
else()
  message(STATUS "evoik tests: no Python 3 interpreter: tests/c_api/example.py is not run (apt-get install python3)")
endif()

# only the interface's functions are exported
if(CMAKE_NM)
  add_test(NAME c_api.exports COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:evoik_c> -DNM=${CMAKE_NM}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/c_api/exports.cmake)
  set_tests_properties(c_api.exports PROPERTIES LABELS c_api)
endif()

# solvers made on several threads at once, in fresh processes (PoCL's lazy
# start-up is not thread-safe: the device enumeration is serialised)
add_executable(evoik_c_create_on_threads ${CMAKE_CURRENT_SOURCE_DIR}/c_api/create_on_threads.c)
set_target_properties(evoik_c_create_on_threads PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(evoik_c_create_on_threads PRIVATE -Wall -Wextra -Wpedantic -Werror)
find_package(Threads REQUIRED)
target_link_libraries(evoik_c_create_on_threads PRIVATE evoik_c Threads::Threads)
foreach(backend threads auto opencl)
  if(backend STREQUAL "threads" OR EVOIK_WITH_OPENCL)
    add_test(NAME c_api.create_on_threads_${backend} COMMAND evoik_c_create_on_threads ${backend})
    set_tests_properties(c_api.create_on_threads_${backend} PROPERTIES PASS_REGULAR_EXPRESSION "all made" LABELS c_api)
  endif()
endforeach()
