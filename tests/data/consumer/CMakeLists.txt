# A separate project that uses an installed kfloc through find_package (test fixture).
cmake_minimum_required(VERSION 3.16)
project(kfloc_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(kfloc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kfloc::filter kfloc::lcmtypes)
