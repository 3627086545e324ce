# The analysis of packings is one file per measure in src/analysis/.
file(GLOB CUBEPACK_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/*.cpp)
add_library(cubepack_engine
  src/material.cpp
  src/shape.cpp
  src/damping_from_restitution.cpp
  src/contact_model.cpp
  src/neighbor_grid.cpp
  src/simulation.cpp
  src/simulation_step.cpp
  src/time_step.cpp
  src/integrator.cpp
  src/sphere_positions.cpp
  src/contact_list.cpp
  src/contact_forces.cpp
  src/pair_damping.cpp
  src/thread_team.cpp
  src/random_insertion.cpp
  src/snapshot.cpp
  src/vibrated_packing.cpp
  ${CUBEPACK_ANALYSIS_SOURCES}
)
target_include_directories(cubepack_engine PUBLIC include PRIVATE src)
target_link_libraries(cubepack_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# No contraction of a multiply and an add into one FMA instruction: where the compiler would fuse depends on
# how it inlines and arranges the code, so with contraction the same arithmetic could round differently in
# two copies of one function (a contact's force would depend on the batch or thread it was computed in), and
# builds for targets with and without FMA would disagree. Without it every result follows from the source.
target_compile_options(cubepack_engine PRIVATE -ffp-contract=off)
