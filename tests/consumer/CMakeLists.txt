# A tiny project that uses an installed evoik through its CMake package,
# built by the install_consumer test (tests/install.cmake).
cmake_minimum_required(VERSION 3.25)
project(evoik_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(evoik REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE evoik::evoik)
