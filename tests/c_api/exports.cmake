# cmake -P script run by the c_api.exports test: -DLIB=<libevoik_c.so> -DNM=<nm>.
# The library exports the functions of evoik/evoik.h and nothing else (the C++
# inside it, ours and the standard library's templates, stays local).
execute_process(COMMAND ${NM} -D --defined-only ${LIB} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed (${rc}): ${err}")
endif()
string(REGEX MATCHALL "[^\n]+" lines "${out}")
set(exported "")
foreach(line IN LISTS lines)
  string(REGEX REPLACE "^.* " "" name "${line}")
  if(NOT name MATCHES "^evoik_[a-z_]+$")
    message(FATAL_ERROR "libevoik_c exports '${name}', which is not part of evoik/evoik.h")
  endif()
  list(APPEND exported ${name})
endforeach()
list(SORT exported)
set(expected evoik_api_version evoik_backend_description evoik_dof evoik_fk evoik_joint_limits evoik_last_error evoik_path evoik_solutions
    evoik_solve evoik_solver_cancel evoik_solver_create evoik_solver_destroy evoik_version)
if(NOT exported STREQUAL expected)
  message(FATAL_ERROR "libevoik_c exports ${exported}, expected ${expected}")
endif()
message(STATUS "exports: ${exported}")
