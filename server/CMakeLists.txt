# The job server (HTTP only): SQLite job store, job queue and workers, progress hub, HTTP API and its OpenAPI
# document. It runs jobs through the job layer, as the CLI does.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(Threads REQUIRED)
add_library(cubepack_server
  src/api_routes.cpp
  src/connection_registry.cpp
  src/content_type.cpp
  src/file_download.cpp
  src/http_api.cpp
  src/job_estimate.cpp
  src/job_id.cpp
  src/job_object_json.cpp
  src/job_queue.cpp
  src/job_record.cpp
  src/job_store.cpp
  src/limited_http_server.cpp
  src/openapi_document.cpp
  src/progress_hub.cpp
  src/progress_stream.cpp
  src/request_guard.cpp
  src/progress_record_json.cpp
  src/run_server.cpp
  src/series_follower.cpp
  src/server_log.cpp
  src/slurm_executor.cpp
  src/study_handlers.cpp
  src/study_service.cpp
  src/utc_time.cpp
)
target_include_directories(cubepack_server PUBLIC include PRIVATE src)
target_link_libraries(cubepack_server PUBLIC cubepack_jobs cubepack_cluster PRIVATE PkgConfig::HTTPLIB PkgConfig::SQLITE3 Threads::Threads)
target_compile_definitions(cubepack_server PRIVATE CUBEPACK_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
