# A downstream project that finds the installed fieldcal package: a C host (the C API:
# fieldcal::c, which needs no Eigen) and a C++ host (every installed C++ header:
# fieldcal::core, which adds Eigen).
cmake_minimum_required(VERSION 3.16)
project(fieldcal_consumer C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fieldcal REQUIRED COMPONENTS c cxx)
add_executable(correct_points correct_points.c)
target_link_libraries(correct_points PRIVATE fieldcal::c)
add_executable(correct_points_cpp correct_points_cpp.cpp)
target_link_libraries(correct_points_cpp PRIVATE fieldcal::core)
