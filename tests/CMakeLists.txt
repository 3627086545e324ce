find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp is one test executable linked against the whole project; its cases are
# registered with CTest one by one.
# Sanitizer build: Mesa's software OpenGL keeps per-process allocations until exit; those (and only those) are
# not reported as leaks. Tests that run the cubepack executable pass the setting on to it.
set(CUBEPACK_TEST_ENVIRONMENT "")
if(CUBEPACK_SANITIZE)
  set(CUBEPACK_TEST_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_mesa.supp")
endif()

file(GLOB CUBEPACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${CUBEPACK_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE cubepack_engine GTest::gtest GTest::gtest_main)
  if(TARGET cubepack_io)
    target_link_libraries(${name} PRIVATE cubepack_io)
  endif()
  if(TARGET cubepack_render)
    target_link_libraries(${name} PRIVATE cubepack_render)
  endif()
  if(TARGET cubepack_cli)
    target_link_libraries(${name} PRIVATE cubepack_cli cubepack_jobs)
  endif()
  if(TARGET cubepack_server)
    target_link_libraries(${name} PRIVATE cubepack_server PkgConfig::HTTPLIB)
  endif()
  target_compile_definitions(${name} PRIVATE
    CUBEPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CUBEPACK_BINARY="$<TARGET_FILE_DIR:cubepack>/cubepack")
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
