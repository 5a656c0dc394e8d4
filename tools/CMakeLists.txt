# Shared by the tools: the scan simulator's sampling code.
add_library(convect_tools_support STATIC surface_sampler.cpp)
target_link_libraries(convect_tools_support PUBLIC convect_core)

add_executable(convect convect_main.cpp cli_options.cpp shared_flags.cpp)
target_link_libraries(convect PRIVATE convect_streaming)

add_executable(convect-sample convect_sample_main.cpp shared_flags.cpp)
target_link_libraries(convect-sample PRIVATE convect_tools_support convect_streaming)

add_executable(convect-bench convect_bench_main.cpp)
target_link_libraries(convect-bench PRIVATE convect_tools_support)
target_precompile_headers(convect-bench REUSE_FROM convect_core)

add_executable(convectd convectd_main.cpp)
target_link_libraries(convectd PRIVATE convect_server)

add_executable(convect-replay replay_main.cpp replay_client.cpp shared_flags.cpp)
target_link_libraries(convect-replay PRIVATE convect_proto)

add_executable(convect-eval convect_eval_main.cpp)
target_link_libraries(convect-eval PRIVATE convect_core)

# The peer of issue 3's benchmark: CGAL's advancing front reconstruction, same file I/O.
add_executable(convect-afsr convect_afsr_main.cpp)
target_link_libraries(convect-afsr PRIVATE convect_core)
target_precompile_headers(convect-afsr REUSE_FROM convect_core)
