# Result files: result.h5 and checkpoint.h5 (HDF5), series.csv, trajectory.csv.
add_library(cubepack_io
  src/trajectory_writer.cpp
  src/h5_io.cpp
  src/checkpoint_file.cpp
  src/result_file.cpp
  src/series_csv.cpp
)
target_include_directories(cubepack_io PUBLIC include PRIVATE src)
target_compile_definitions(cubepack_io PRIVATE CUBEPACK_VERSION="${PROJECT_VERSION}")
target_link_libraries(cubepack_io PUBLIC cubepack_engine nlohmann_json::nlohmann_json)

# result.h5 and checkpoint.h5 through HDF5's C++ API. The libraries variable, not the imported target
# hdf5::hdf5_cpp: that target leaves out the C library H5Cpp.h's code calls, and the project enables no C
# language to find it as a component.
find_package(HDF5 REQUIRED COMPONENTS CXX)
target_include_directories(cubepack_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(cubepack_io PUBLIC ${HDF5_CXX_DEFINITIONS})
target_link_libraries(cubepack_io PUBLIC ${HDF5_CXX_LIBRARIES})
