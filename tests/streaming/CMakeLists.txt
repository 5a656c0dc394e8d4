add_executable(streaming_tests stream_engine_test.cpp bounded_stream_test.cpp nested_stream_test.cpp nested_candidates_test.cpp spacing_filter_test.cpp slice_validation_test.cpp future_region_test.cpp streaming_density_test.cpp
  external_sort_test.cpp patch_writer_test.cpp file_stream_test.cpp cell_archive_test.cpp cell_room_test.cpp finality_queue_test.cpp
  hole_refill_test.cpp packed_cells_test.cpp flat_map_test.cpp automatic_spacing_test.cpp scaffolding_test.cpp plane_projection_test.cpp)
target_link_libraries(streaming_tests PRIVATE convect_streaming convect_tools_support GTest::gtest_main)
target_include_directories(streaming_tests PRIVATE ${CMAKE_BINARY_DIR}/generated ${CMAKE_SOURCE_DIR}/streaming/src
  ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tools)
target_precompile_headers(streaming_tests REUSE_FROM convect_core)
gtest_discover_tests(streaming_tests DISCOVERY_MODE PRE_TEST)
