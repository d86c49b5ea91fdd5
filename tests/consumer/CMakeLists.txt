# A project of a user's own: the installed lobefx found as a CMake package.
cmake_minimum_required(VERSION 3.25)
project(lobefx_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(lobefx 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE lobefx::model)
