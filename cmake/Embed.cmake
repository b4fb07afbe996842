# evoik_embed(OUT_CPP NAMESPACE NS FUNCTION FN FILES f1 f2 ...)
# Generates a .cpp that defines `const std::vector<evoik::detail::EmbeddedFile>& NS::FN()`
# holding the bytes of each file. Regenerated only when one of the files changes.
set(EVOIK_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/EmbedScript.cmake)
function(evoik_embed out_cpp)
  cmake_parse_arguments(E "" "NAMESPACE;FUNCTION" "FILES" ${ARGN})
  add_custom_command(
    OUTPUT ${out_cpp}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out_cpp} -DNS=${E_NAMESPACE} -DFN=${E_FUNCTION}
            "-DFILES=${E_FILES}" -P ${EVOIK_EMBED_SCRIPT}
    DEPENDS ${E_FILES} ${EVOIK_EMBED_SCRIPT}
    COMMENT "Embedding ${E_FUNCTION}"
    VERBATIM)
endfunction()
