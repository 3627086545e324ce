# The benchmark driver of bench/run.sh: settles (and caches) a bed of cubes, then times its vibration.
add_executable(vibration_bench vibration_bench.cpp)
target_link_libraries(vibration_bench PRIVATE cubepack_engine CLI11::CLI11)

# Time to draw packing.png and write packing.vtu of 2000 and 20 000 cubes at 1280 x 960 (bench/README.md).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE cubepack_render)
