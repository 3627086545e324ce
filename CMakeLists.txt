cmake_minimum_required(VERSION 3.25)
project(cubepack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CUBEPACK_NATIVE "Optimise for this machine's processor (-march=native)" ON)
option(CUBEPACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CUBEPACK_BUILD_TESTS "Build the tests" ON)
option(CUBEPACK_BUILD_BENCH "Build the benchmark drivers" ON)
# A library's sources are compiled in batches of eight, each batch as one file: the headers they share (Eigen,
# nlohmann-json, HDF5, VTK) are parsed and their templates compiled once a batch instead of once a file (the whole
# sanitizer tree, tests included, took 33 min of CPU instead of 49). Names private to one source file must then
# differ between the files of a library. The engine rounds the same either way (engine/CMakeLists.txt: no FMA contraction).
option(CUBEPACK_UNITY_BUILD "Compile each library's sources in batches" ON)
set(CMAKE_UNITY_BUILD ${CUBEPACK_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

add_compile_options(-Wall -Wextra)
# The gold linker (binutils, as the default one) links a test executable in half the time; the build links
# about 45 of them per tree.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=gold CUBEPACK_HAVE_GOLD_LINKER)
if(CUBEPACK_HAVE_GOLD_LINKER)
  add_link_options(-fuse-ld=gold)
endif()
if(CUBEPACK_NATIVE AND NOT CUBEPACK_SANITIZE)
  add_compile_options(-march=native)
endif()
if(CUBEPACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(jobs)
add_subdirectory(cluster)
add_subdirectory(server)
add_subdirectory(cli)
if(CUBEPACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CUBEPACK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
