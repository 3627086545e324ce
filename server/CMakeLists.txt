# The job runner and the subcommands (cubepack_app, so tests can call them), and the cubepack executable.
add_library(cubepack_app
  src/explicit_job_runner.cpp
  src/progress_meter.cpp
  src/commands.cpp
  src/packing_job_runner.cpp
  src/packing_progress.cpp
  src/render_command.cpp
  src/packing_snapshots.cpp
)
target_include_directories(cubepack_app PUBLIC include PRIVATE src)
target_link_libraries(cubepack_app PUBLIC cubepack_io cubepack_render cubepack_engine)

add_executable(cubepack src/main.cpp)
target_link_libraries(cubepack PRIVATE cubepack_app CLI11::CLI11)
