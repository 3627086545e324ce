# The cubepack executable and its subcommands (cubepack_cli, so tests can call them).
add_library(cubepack_cli
  src/commands.cpp
  src/packing_progress.cpp
  src/progress_meter.cpp
  src/render_command.cpp
  src/serve_subcommand.cpp
  src/slurm_study.cpp
  src/study_command.cpp
)
target_include_directories(cubepack_cli PUBLIC include PRIVATE src)
target_link_libraries(cubepack_cli PUBLIC cubepack_jobs cubepack_server PRIVATE CLI11::CLI11)

add_executable(cubepack src/main.cpp)
target_link_libraries(cubepack PRIVATE cubepack_cli CLI11::CLI11)
