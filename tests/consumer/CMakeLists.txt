# A tiny project that uses an installed evoik through its CMake package,
# built by the install_consumer test (tests/install.cmake): the C++ library
# (main.cpp) and the C interface (../c_api/example.c).
cmake_minimum_required(VERSION 3.25)
project(evoik_consumer LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(evoik REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE evoik::evoik)

# the C interface: the C example against the installed libevoik_c.so
add_executable(c_app ${CMAKE_CURRENT_SOURCE_DIR}/../c_api/example.c)
set_target_properties(c_app PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(c_app PRIVATE evoik::evoik_c m)
