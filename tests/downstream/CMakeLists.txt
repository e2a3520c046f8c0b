# A downstream project that finds an installed dissel with find_package and links to it.
cmake_minimum_required(VERSION 3.20)
project(dissel_downstream LANGUAGES CXX)
find_package(dissel REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE dissel::dissel)
