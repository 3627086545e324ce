# The renderer: VTU/PVD files for ParaView and off-screen PNG images (VTK 9.1 drawing through OSMesa, no X
# server; see include/cubepack/render/render_service.hpp).
# Debian's VTK is built with MPI, and its exported targets name MPI::MPI_C, which CMake can only find with the C
# language enabled.
enable_language(C)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel FiltersCore FiltersGeometry FiltersSources IOXML IOImage
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingContext2D
  RenderingContextOpenGL2 ChartsCore)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

# GLX entry points that send GLEW to OSMesa: they must be defined in every executable that renders, so they are
# handed on to consumers as an object file on their link line (an archive member would be left out, as nothing
# in our code calls them).
add_library(cubepack_glx_shim OBJECT src/glx_shim.cpp)
target_include_directories(cubepack_glx_shim PRIVATE ${OSMESA_INCLUDE_DIR})

add_library(cubepack_render
  src/offscreen_context.cpp
  src/render_service.cpp
  src/packing_grid.cpp
  src/vtu_file.cpp
  src/pvd_file.cpp
  src/png_bytes.cpp
  src/orientation_key.cpp
  src/coordination_legend.cpp
  src/container_walls.cpp
  src/packing_image.cpp
  src/chart_scene.cpp
  src/density_plot.cpp
  src/xy_chart.cpp
  src/wall_order_plot.cpp
)
target_include_directories(cubepack_render PUBLIC include PRIVATE src ${OSMESA_INCLUDE_DIR})
# OSMesa first: it must come before VTK's libOpenGL on the link line, or GL calls bind to the X11 library and
# silently do nothing.
target_link_libraries(cubepack_render
  PUBLIC cubepack_engine
  PRIVATE ${OSMESA_LIBRARY} ${VTK_LIBRARIES}
  INTERFACE $<TARGET_OBJECTS:cubepack_glx_shim>)
vtk_module_autoinit(TARGETS cubepack_render MODULES ${VTK_LIBRARIES})
# Consumers link the shim's object file: build it before anything that links the renderer.
add_dependencies(cubepack_render cubepack_glx_shim)
