# Where the shared datasets are (a generated header, so that targets sharing a precompiled
# header keep identical compile flags).
set(CONVECT_DATASETS_DIR "${CMAKE_SOURCE_DIR}/../shared/datasets")
configure_file(test_config.hpp.in ${CMAKE_BINARY_DIR}/generated/test_config.hpp @ONLY)

# File-format tests (fast to build: no CGAL).
add_executable(core_io_tests
  io/point_reader_test.cpp
  io/ply_reader_test.cpp
  io/mesh_io_test.cpp
)
target_link_libraries(core_io_tests PRIVATE convect_core GTest::gtest_main)
target_compile_definitions(core_io_tests PRIVATE CONVECT_DATASETS_DIR="${CONVECT_DATASETS_DIR}")
gtest_discover_tests(core_io_tests DISCOVERY_MODE PRE_TEST)

# Engine tests.
add_executable(core_engine_tests
  engine/cell_set_test.cpp
  engine/convection_test.cpp
  engine/delaunay_insertion_test.cpp
  engine/degenerate_input_test.cpp
  engine/delaunay_noise_test.cpp
  engine/local_density_test.cpp
  engine/nested_passes_test.cpp
  engine/pseudo_surface_test.cpp
  engine/predicates_test.cpp
  engine/thin_parts_test.cpp
  engine/reconstruct_smoothing_test.cpp
  engine/point_feed_test.cpp
)
target_link_libraries(core_engine_tests PRIVATE convect_core GTest::gtest_main)
target_precompile_headers(core_engine_tests REUSE_FROM convect_core)
target_include_directories(core_engine_tests PRIVATE ${CMAKE_BINARY_DIR}/generated)
gtest_discover_tests(core_engine_tests DISCOVERY_MODE PRE_TEST)

# Mesh figures.
add_executable(core_mesh_tests mesh/mesh_topology_test.cpp mesh/mesh_quality_test.cpp mesh/manifold_split_test.cpp
  mesh/surface_normals_test.cpp mesh/tunnel_plugs_test.cpp mesh/bubble_sides_test.cpp
  mesh/hole_filling_test.cpp mesh/surface_smoothing_test.cpp mesh/key_sort_test.cpp)
target_link_libraries(core_mesh_tests PRIVATE convect_core GTest::gtest_main)
target_include_directories(core_mesh_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
gtest_discover_tests(core_mesh_tests DISCOVERY_MODE PRE_TEST)
