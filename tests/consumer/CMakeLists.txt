# A downstream project that finds the installed fieldcal package.
cmake_minimum_required(VERSION 3.16)
project(fieldcal_consumer C CXX)
find_package(fieldcal REQUIRED)
add_executable(correct_points correct_points.c)
target_link_libraries(correct_points PRIVATE fieldcal::core)
