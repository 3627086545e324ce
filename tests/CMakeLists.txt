find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp is one test executable linked against the whole project; its cases are
# registered with CTest one by one.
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
  if(TARGET cubepack_app)
    target_link_libraries(${name} PRIVATE cubepack_app)
  endif()
  target_compile_definitions(${name} PRIVATE
    CUBEPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CUBEPACK_BINARY="$<TARGET_FILE_DIR:cubepack>/cubepack")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
