# The fuzz harnesses' committed inputs (tests/fuzz/corpus/NAME/: seeds, and
# the input of every finding fixed) run through each harness by one driver
# (tests/fuzz/corpus_main.cpp), without libFuzzer: ctest fuzz.corpus.NAME. The
# libFuzzer binaries themselves: cmake -DEVOIK_FUZZ=ON (tests/fuzz/CMakeLists.txt).
# Included by tests/CMakeLists.txt.
file(GLOB EVOIK_FUZZ_HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
list(SORT EVOIK_FUZZ_HARNESSES)
add_executable(evoik_fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_main.cpp ${EVOIK_FUZZ_HARNESSES})
target_include_directories(evoik_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(evoik_fuzz_corpus PRIVATE evoik_cli_core evoik_c)
foreach(src IN LISTS EVOIK_FUZZ_HARNESSES)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${name})
  # on a stack of 1 MiB, an eighth of the usual, so that a recursion as deep as the input shows here too
  add_test(NAME fuzz.corpus.${name} COMMAND sh -c "ulimit -s 1024 && exec \"$0\" \"$@\"" $<TARGET_FILE:evoik_fuzz_corpus> ${name}
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
  set_tests_properties(fuzz.corpus.${name} PROPERTIES LABELS fuzz TIMEOUT 300 PASS_REGULAR_EXPRESSION "^${name}: [0-9]+ inputs run")
endforeach()
