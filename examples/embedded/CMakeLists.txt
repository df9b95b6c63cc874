# An outside project using the installed engine: find_package(iaofc), link iaofc::fuzzy.
cmake_minimum_required(VERSION 3.18)
project(iaofc_embedded_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(iaofc REQUIRED)

add_executable(steer steer.cpp)
target_link_libraries(steer PRIVATE iaofc::fuzzy)
