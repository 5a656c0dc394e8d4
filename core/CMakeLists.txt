# convect_core: kernel types, predicates, convection, surface extraction, point/mesh file formats.

# File formats (no CGAL: these compile fast).
set(CONVECT_CORE_IO_SOURCES
  src/io/input_file.cpp
  src/io/text_scanner.cpp
  src/io/ply_header.cpp
  src/io/ply_body.cpp
  src/io/ply_reader.cpp
  src/io/xyz_reader.cpp
  src/io/off_reader.cpp
  src/io/obj_reader.cpp
  src/io/point_reader.cpp
  src/io/mesh_writer.cpp
  src/io/scratch_file.cpp
  src/io/mesh_stream_writer.cpp
  src/io/mesh_reader.cpp
)

# Mesh figures (no CGAL, except the distances: CGAL's AABB and kd-trees).
set(CONVECT_CORE_MESH_SOURCES
  src/mesh/mesh_topology.cpp
  src/mesh/mesh_quality.cpp
  src/mesh/manifold_split.cpp
  src/mesh/tunnel_plugs.cpp
  src/mesh/bubble_sides.cpp
  src/mesh/hole_filling.cpp
  src/mesh/key_sort.cpp
  src/mesh/sheet_decision.cpp
  src/mesh/surface_normals.cpp
  src/mesh/surface_smoothing.cpp
  src/mesh/surface_distance.cpp
)

# The reconstruction engine (CGAL).
set(CONVECT_CORE_ENGINE_SOURCES
  src/engine/delaunay_insertion.cpp
  src/engine/delaunay_k_nearest.cpp
  src/engine/predicates.cpp
  src/engine/local_density.cpp
  src/engine/nested_passes.cpp
  src/engine/delaunay_noise.cpp
  src/engine/bubbles.cpp
  src/engine/convection.cpp
  src/engine/pseudo_surface.cpp
  src/engine/reconstruct.cpp
  src/engine/thin_parts.cpp
)

add_library(convect_core STATIC ${CONVECT_CORE_IO_SOURCES} ${CONVECT_CORE_MESH_SOURCES}
  ${CONVECT_CORE_ENGINE_SOURCES})
target_include_directories(convect_core PUBLIC include PRIVATE src)
find_package(Threads REQUIRED)
target_link_libraries(convect_core PUBLIC CGAL::CGAL Threads::Threads)
# CGAL's triangulation headers dominate build time: precompile them once; the tests and tools
# that use the engine reuse this header (target_precompile_headers REUSE_FROM convect_core).
target_precompile_headers(convect_core PRIVATE include/convect/core/delaunay.hpp)
