set(CONVECT_TOOLS_DATASETS_DIR "${CMAKE_SOURCE_DIR}/../shared/datasets")
configure_file(tools_test_config.hpp.in ${CMAKE_BINARY_DIR}/generated/tools_test_config.hpp @ONLY)
add_executable(tools_tests convect_cli_test.cpp surface_sampler_test.cpp)
target_link_libraries(tools_tests PRIVATE convect_tools_support GTest::gtest_main)
target_include_directories(tools_tests PRIVATE ${CMAKE_BINARY_DIR}/generated ${CMAKE_SOURCE_DIR}/tests
  ${CMAKE_SOURCE_DIR}/tools)
target_precompile_headers(tools_tests REUSE_FROM convect_core)
add_dependencies(tools_tests convect convect-eval convect-sample)
gtest_discover_tests(tools_tests DISCOVERY_MODE PRE_TEST)
