# Job files and result files: config parsing (nlohmann-json), trajectory.csv.
add_library(cubepack_io
  src/job_config.cpp
  src/trajectory_writer.cpp
)
target_include_directories(cubepack_io PUBLIC include PRIVATE src)
target_link_libraries(cubepack_io PUBLIC cubepack_engine nlohmann_json::nlohmann_json)
target_compile_definitions(cubepack_io PRIVATE CUBEPACK_VERSION="${PROJECT_VERSION}")
