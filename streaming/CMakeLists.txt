# convect_streaming: the streaming engine (paper 001 section 3.2) over core's convection.
add_library(convect_streaming STATIC
  src/cell_archive.cpp
  src/future_region.cpp
  src/heap_memory.cpp
  src/hole_refill.cpp
  src/scaffolding.cpp
  src/streaming_density.cpp
  src/nested_candidates.cpp
  src/held_sheets.cpp
  src/sample_window.cpp
  src/stream_engine.cpp
  src/automatic_spacing.cpp
  src/plane_projection.cpp
  src/slice_source.cpp
  src/spacing_filter.cpp
  src/patch_writer.cpp
  src/file_stream.cpp
  src/external_sort.cpp
)
target_include_directories(convect_streaming PUBLIC include PRIVATE src)
find_package(zstd REQUIRED)
target_link_libraries(convect_streaming PUBLIC convect_core PRIVATE zstd::libzstd_shared)
target_precompile_headers(convect_streaming REUSE_FROM convect_core)
