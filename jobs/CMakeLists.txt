# The job layer: a job file parsed and checked into a typed job, the runners that carry it through the engine
# and write its outputs, and the names of those outputs. The CLI and the server both stand on it.
add_library(cubepack_jobs
  src/atomic_file.cpp
  src/default_job.cpp
  src/job_config.cpp
  src/job_cost.cpp
  src/job_submission.cpp
  src/explicit_job_runner.cpp
  src/packing_job_runner.cpp
  src/packing_snapshots.cpp
  src/progress_tracker.cpp
  src/result_files.cpp
  src/summary_json.cpp
  src/study_config.cpp
  src/study_pictures.cpp
  src/study_plan.cpp
  src/study_results.cpp
  src/study_runner.cpp
)
target_include_directories(cubepack_jobs PUBLIC include PRIVATE src)
target_link_libraries(cubepack_jobs PUBLIC cubepack_io cubepack_render cubepack_engine nlohmann_json::nlohmann_json)
target_compile_definitions(cubepack_jobs PRIVATE CUBEPACK_VERSION="${PROJECT_VERSION}")

# The default job, examples/default.json (the job `make run` runs), built in as text: the server serves it without
# the source tree, and the file stays its one definition. Editing the file makes CMake write the header again.
set(CUBEPACK_DEFAULT_JOB_FILE ${PROJECT_SOURCE_DIR}/examples/default.json)
file(READ ${CUBEPACK_DEFAULT_JOB_FILE} CUBEPACK_DEFAULT_JOB_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CUBEPACK_DEFAULT_JOB_FILE})
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/default_job_text.hpp @ONLY CONTENT [[#pragma once
// Written by CMake from examples/default.json: edit that file, not this one.
namespace cubepack::generated {
inline constexpr char kDefaultJobText[] = R"cubepack_json(@CUBEPACK_DEFAULT_JOB_TEXT@)cubepack_json";
}  // namespace cubepack::generated
]])
target_include_directories(cubepack_jobs PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
