# cmake -P script run by the install_python_site test:
#   -DBUILD_DIR=<evoik build tree> -DDESTDIR=<scratch root> -DPYTHON=<python3>
# Takes the first of python3's package folders that is PREFIX/lib/python3[.N]/
# (dist|site)-packages, installs the build tree with that PREFIX under DESTDIR,
# and checks that the module landed in that folder and solves from it with no
# EVOIK_C_LIBRARY (it finds the library beside it).
foreach(v BUILD_DIR DESTDIR PYTHON)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "python_site.cmake: -D${v}=... is required")
  endif()
endforeach()
execute_process(COMMAND ${PYTHON} -c "import site; print(';'.join(site.getsitepackages()))"
                OUTPUT_VARIABLE sites OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install_python_site: ${PYTHON} could not list its package folders")
endif()
set(site "")
foreach(s IN LISTS sites)
  if(s MATCHES "^(/.+)/lib/python3(\\.[0-9]+)?/(dist|site)-packages$")
    set(site "${s}")
    set(prefix "${CMAKE_MATCH_1}")
    break()
  endif()
endforeach()
if(NOT site)
  message(STATUS "install_python_site: none of ${PYTHON}'s package folders (${sites}) is PREFIX/lib/python3*/*-packages")
  return()
endif()
file(REMOVE_RECURSE "${DESTDIR}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env DESTDIR=${DESTDIR} ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install_python_site: cmake --install --prefix ${prefix} with DESTDIR failed (${rc})\n${out}\n${err}")
endif()
file(GLOB_RECURSE found "${DESTDIR}/*/evoik.py")
if(NOT EXISTS "${DESTDIR}${site}/evoik.py")
  message(FATAL_ERROR "install_python_site: prefix ${prefix}: evoik.py is not in ${PYTHON}'s folder ${site}; installed: ${found}")
endif()
file(WRITE "${DESTDIR}/use_evoik.py"
     "import sys\nsys.path.insert(0, '${DESTDIR}${site}')\nimport evoik\n"
     "s = evoik.Solver('ur5', threads=1)\nprint('python:', s.solve(s.fk(s.home)).status, evoik.__file__)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=EVOIK_C_LIBRARY ${PYTHON} "${DESTDIR}/use_evoik.py"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^python: converged ${DESTDIR}${site}")
  message(FATAL_ERROR "install_python_site: the module in ${DESTDIR}${site} printed '${out}' ${err}")
endif()
message(STATUS "install_python_site: prefix ${prefix} -> ${site}: ${out}")
