# A tiny project that uses an installed smd through find_package, as a user's project would.
cmake_minimum_required(VERSION 3.25)
project(smd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(smd CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE smd::smd smd::devices)
