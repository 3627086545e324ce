find_package(GTest REQUIRED)
include(GoogleTest)
# Each test is one source file: nothing to batch (the top CMakeLists.txt batches the libraries' sources).
set(CMAKE_UNITY_BUILD OFF)

# Every tests/test_*.cpp is one test executable, its cases registered with CTest one by one. Each links only
# the layer it tests, with what that layer stands on: an engine test builds without VTK, HDF5 or SQLite.
# The layers, lowest first, and what a test of each links ("all", the top, is everything there is):
set(CUBEPACK_TEST_LINK_engine cubepack_engine)
set(CUBEPACK_TEST_LINK_io cubepack_io)
set(CUBEPACK_TEST_LINK_render cubepack_render)
set(CUBEPACK_TEST_LINK_jobs cubepack_jobs)
set(CUBEPACK_TEST_LINK_server cubepack_server PkgConfig::HTTPLIB)
set(CUBEPACK_TEST_LINK_cli cubepack_cli)
set(CUBEPACK_TEST_LINK_all cubepack_cli PkgConfig::HTTPLIB)
# The tests of each layer. test_server_*.cpp are the server's; a test named nowhere is of layer "all", so that
# a new file builds whatever it uses until it is listed here.
set(CUBEPACK_TESTS_engine
  test_analysis_contact_types test_analysis_crystal test_analysis_random test_energy_balance test_free_rotation
  test_hertz_impact test_mass_properties test_neighbor_grid test_oblique_impact test_resting test_restitution
  test_rolling_friction test_determinism test_contact_lanes test_contact_lists test_analysis_wall_order
  test_batch_pour test_pair_damping)
set(CUBEPACK_TESTS_io)  # none of its own: test_result_files checks summary.json too, the job layer's
set(CUBEPACK_TESTS_render test_render_image test_render_vtu)
set(CUBEPACK_TESTS_jobs test_job_config test_job_limits test_result_files)
set(CUBEPACK_TESTS_cli test_cli test_packing_cli test_render_cli test_resume test_study)
# Tests of these layers run the cubepack executable (CUBEPACK_BINARY): it is built before them.
set(CUBEPACK_TEST_LAYERS_RUNNING_CUBEPACK server cli all)

# Sanitizer build: Mesa's software OpenGL keeps per-process allocations until exit; those (and only those) are
# not reported as leaks. Tests that run the cubepack executable pass the setting on to it.
set(CUBEPACK_TEST_ENVIRONMENT "")
if(CUBEPACK_SANITIZE)
  set(CUBEPACK_TEST_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_mesa.supp")
endif()

# Under the sanitizers the tests' own code is built with AddressSanitizer alone: UndefinedBehaviorSanitizer, which
# stays on for every layer they test (and is linked in), makes the GoogleTest and nlohmann-json templates in each test
# file compile about four times slower, and the tests' own arithmetic is not what the sanitizer build is for. And
# without optimisation: a test file compiles in about 60 % of the time it takes at -O1 (the server's API test, without
# the precompiled header: 23 s against 38 s), and most tests' running time is spent in the libraries, which keep -O1.
if(CUBEPACK_SANITIZE)
  get_directory_property(CUBEPACK_TEST_DIRECTORY_OPTIONS COMPILE_OPTIONS)
  list(TRANSFORM CUBEPACK_TEST_DIRECTORY_OPTIONS REPLACE "^-fsanitize=address,undefined$" "-fsanitize=address")
  list(REMOVE_ITEM CUBEPACK_TEST_DIRECTORY_OPTIONS -fno-sanitize-recover=undefined)
  list(APPEND CUBEPACK_TEST_DIRECTORY_OPTIONS -O0)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${CUBEPACK_TEST_DIRECTORY_OPTIONS}")
  # Except where the test's own code does the computing: the brute-force contact search at every step, the
  # brute-force neighbour lists of clouds large enough to be split between threads, the order parameters of many
  # random beds (at -O0 they take 3, 20 and 1.5 times as long as at -O1).
  set_source_files_properties(test_contact_lists.cpp test_neighbor_grid.cpp test_analysis_random.cpp
    PROPERTIES COMPILE_OPTIONS -O1
    SKIP_PRECOMPILE_HEADERS ON)  # the header was precompiled at -O0, which GCC will not use at -O1
endif()

# In the Release build the tests' own code is compiled at -O1: it mostly calls the libraries (at -O3), and -O1
# compiles a test file in about two thirds of the time. Without FMA contraction, as the engine
# (engine/CMakeLists.txt): the reference laws and set-ups the tests compute themselves then round the same at any
# level of optimisation and on any processor, as the pinned results need.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O1 -ffp-contract=off)
endif()

# The headers every test parses, precompiled once per build tree: Eigen, GoogleTest, nlohmann-json and the standard
# library for all, cpp-httplib too for the tests that link it. Each precompiled header belongs to an object library
# with the usage requirements of the tests that reuse it (GCC takes a precompiled header only if the flags match;
# -Winvalid-pch, which CMake adds, says when it does not). Eigen comes before cpp-httplib, whose <resolv.h> makes
# `_res`, a name Eigen's headers use, a macro.
set(CUBEPACK_TEST_HEADERS <Eigen/Core> <Eigen/Geometry> <gtest/gtest.h> <nlohmann/json.hpp>
  <algorithm> <chrono> <cmath> <filesystem> <fstream> <functional> <map> <optional> <set> <sstream> <string>
  <thread> <vector>)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/precompiled_headers.cpp CONTENT "")
function(cubepack_test_headers target)  # further arguments: what it links and includes beyond the common set
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LINK;HEADERS")
  add_library(${target} OBJECT ${CMAKE_CURRENT_BINARY_DIR}/precompiled_headers.cpp)
  target_link_libraries(${target} PRIVATE cubepack_engine nlohmann_json::nlohmann_json GTest::gtest ${arg_LINK})
  target_precompile_headers(${target} PRIVATE ${CUBEPACK_TEST_HEADERS} ${arg_HEADERS})
endfunction()
cubepack_test_headers(cubepack_test_headers)
cubepack_test_headers(cubepack_test_headers_http LINK PkgConfig::HTTPLIB HEADERS <httplib.h>)

file(GLOB CUBEPACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${CUBEPACK_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  set(layer all)
  if(name MATCHES "^test_server_")
    set(layer server)
  endif()
  foreach(candidate engine io render jobs cli)
    if(name IN_LIST CUBEPACK_TESTS_${candidate})
      set(layer ${candidate})
    endif()
  endforeach()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${CUBEPACK_TEST_LINK_${layer}} GTest::gtest GTest::gtest_main)
  if("PkgConfig::HTTPLIB" IN_LIST CUBEPACK_TEST_LINK_${layer})
    target_precompile_headers(${name} REUSE_FROM cubepack_test_headers_http)
  else()
    target_precompile_headers(${name} REUSE_FROM cubepack_test_headers)
  endif()
  target_compile_definitions(${name} PRIVATE CUBEPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(layer IN_LIST CUBEPACK_TEST_LAYERS_RUNNING_CUBEPACK)
    target_compile_definitions(${name} PRIVATE CUBEPACK_BINARY="$<TARGET_FILE_DIR:cubepack>/cubepack")
    add_dependencies(${name} cubepack)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${CUBEPACK_TEST_ENVIRONMENT}")
endforeach()

# The status page in Debian's Chromium, driven by playwright-core from web/node_modules (scripts/setup.sh
# installs both). "Slow" in the name keeps it out of the sanitizer build: it runs a job and a browser.
find_program(CUBEPACK_NODE node)
if(CUBEPACK_NODE)
  add_test(NAME BrowserStatusPageSlow
    COMMAND ${CUBEPACK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/status_page.test.mjs
      $<TARGET_FILE:cubepack> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(BrowserStatusPageSlow PROPERTIES TIMEOUT 240)
else()
  message(WARNING "node not found: the browser test of the status page is not registered")
endif()
