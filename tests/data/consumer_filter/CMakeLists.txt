# A project that uses only the installed filter core: find_package(kfloc COMPONENTS filter)
# needs Eigen and the Boost headers, not LCM (test fixture).
cmake_minimum_required(VERSION 3.16)
project(kfloc_filter_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(kfloc 0.1 REQUIRED COMPONENTS filter)
add_executable(filter_consumer main.cpp)
target_link_libraries(filter_consumer PRIVATE kfloc::filter)
