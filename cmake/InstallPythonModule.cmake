# Installs the evoik Python module (EVOIK_PY_FILE) at install time, where the
# install prefix is known (cmake --install --prefix may change it): into the
# first of the python3's own package folders (EVOIK_PY_SITE_DIRS, its
# site.getsitepackages() when configured) that lies under the prefix as
# lib/python3[.N]/(dist|site)-packages (Debian's python3: /usr/local ->
# lib/python3.11/dist-packages, /usr -> lib/python3/dist-packages), else into
# lib/python3/dist-packages, which then goes on PYTHONPATH. Every folder taken
# is three below the prefix, as the module's relative path to the library
# (configured for lib/python3/dist-packages) needs. Run by cmake_install.cmake.
set(_evoik_py_dir "lib/python3/dist-packages")
get_filename_component(_prefix "${CMAKE_INSTALL_PREFIX}" ABSOLUTE)  # (--prefix may be relative: to the current folder)
foreach(_site IN LISTS EVOIK_PY_SITE_DIRS)
  file(RELATIVE_PATH _rel "${_prefix}" "${_site}")
  if(_rel MATCHES "^lib/python3(\\.[0-9]+)?/(dist|site)-packages$")
    set(_evoik_py_dir "${_rel}")
    break()
  endif()
endforeach()
file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/${_evoik_py_dir}" TYPE FILE FILES "${EVOIK_PY_FILE}")
