# smd — performance transfer toolkit: spatial motion doodles to animated glTF.
cmake_minimum_required(VERSION 3.25)
project(smd VERSION 0.1.0 DESCRIPTION "Performance transfer: spatial motion doodles to expressive animation" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(SMD_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(SMD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SMD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SMD_BUILD_TESTS "Build the unit tests" ON)
option(SMD_BUILD_TOOLS "Build the command-line tools" ON)
option(SMD_BUILD_BENCH "Build the Google Benchmark benchmarks" OFF)

include(GNUInstallDirs)
include(SmdWarnings)
include(SmdLibrary)
include(SmdSanitize)
include(SmdDependencies)

add_subdirectory(libs/smd)
add_subdirectory(libs/recognition)
add_subdirectory(libs/animation)
add_subdirectory(libs/laban)
add_subdirectory(libs/devices)
add_subdirectory(libs/story)

if(SMD_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(SMD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SMD_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()

if(SMD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(SmdPackage)
