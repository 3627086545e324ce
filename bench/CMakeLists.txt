# The benchmark driver of bench/run.sh: settles (and caches) a bed of cubes, then times its vibration.
add_executable(vibration_bench vibration_bench.cpp)
target_link_libraries(vibration_bench PRIVATE cubepack_engine CLI11::CLI11)
