# CLI tests (tests/test_cli.cpp) parse the CLI's --json output.
# Included by tests/CMakeLists.txt.
target_link_libraries(evoik_tests PRIVATE nlohmann_json::nlohmann_json)
