# A downstream project: finds the installed cgakin package and links cgakin::cgakin.
cmake_minimum_required(VERSION 3.18)
project(cgakin_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(cgakin 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cgakin::cgakin)
