add_executable(convect convect_main.cpp cli_options.cpp)
target_precompile_headers(convect REUSE_FROM convect_core)
target_link_libraries(convect PRIVATE convect_core)
