# libFuzzer binaries (cmake -DEVOIK_FUZZ=ON with clang): evoik-fuzz-NAME for
# each harness tests/fuzz/fuzz_NAME.cpp, in the build tree's tests/fuzz/.
# Their committed inputs run in the normal build too (tests/fuzz.cmake).
file(GLOB EVOIK_FUZZ_HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src IN LISTS EVOIK_FUZZ_HARNESSES)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${name})
  add_executable(evoik-fuzz-${name} ${src})
  target_compile_definitions(evoik-fuzz-${name} PRIVATE EVOIK_FUZZ_LIBFUZZER=1)
  target_include_directories(evoik-fuzz-${name} PRIVATE ${PROJECT_SOURCE_DIR}/host)
  target_link_libraries(evoik-fuzz-${name} PRIVATE evoik_cli_core evoik_c)
  target_link_options(evoik-fuzz-${name} PRIVATE -fsanitize=fuzzer)
endforeach()
