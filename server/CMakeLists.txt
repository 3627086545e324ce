# The job runner and the subcommands (cubepack_app, so tests can call them), and the cubepack executable.
add_library(cubepack_app
  src/explicit_job_runner.cpp
  src/progress_meter.cpp
  src/commands.cpp
  src/packing_job_runner.cpp
  src/packing_progress.cpp
)
target_include_directories(cubepack_app PUBLIC include PRIVATE src)
target_link_libraries(cubepack_app PUBLIC cubepack_io cubepack_engine)

# The job server (`cubepack serve`): SQLite job store, job queue and workers, progress hub, HTTP API.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(Threads REQUIRED)
add_library(cubepack_server
  src/api_routes.cpp
  src/http_api.cpp
  src/job_id.cpp
  src/job_object_json.cpp
  src/job_queue.cpp
  src/job_record.cpp
  src/job_store.cpp
  src/job_submission.cpp
  src/openapi_document.cpp
  src/progress_hub.cpp
  src/progress_record_json.cpp
  src/progress_tracker.cpp
  src/result_files.cpp
  src/serve_command.cpp
  src/server_log.cpp
  src/utc_time.cpp
)
target_include_directories(cubepack_server PUBLIC include PRIVATE src)
target_link_libraries(cubepack_server PUBLIC cubepack_app PRIVATE PkgConfig::HTTPLIB PkgConfig::SQLITE3 CLI11::CLI11
                      Threads::Threads)
target_compile_definitions(cubepack_server PRIVATE CUBEPACK_WEB_DIR="${PROJECT_SOURCE_DIR}/web")

add_executable(cubepack src/main.cpp)
target_link_libraries(cubepack PRIVATE cubepack_app cubepack_server CLI11::CLI11)
