# A project outside posesynth that uses its installed CMake package.
cmake_minimum_required(VERSION 3.18)
project(posesynth_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(posesynth REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE posesynth::posesynth)
