# A downstream project: uses the installed package only.
cmake_minimum_required(VERSION 3.16)
project(hitmap_consumer LANGUAGES C CXX)
find_package(hitmap REQUIRED)
add_executable(hitmap_consumer main.cpp)
target_link_libraries(hitmap_consumer PRIVATE hitmap::sim hitmap::world hitmap::common)
