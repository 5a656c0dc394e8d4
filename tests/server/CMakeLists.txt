# End-to-end tests of convectd and convect-replay: they run the real executables (the bin folder
# reaches the tests through a generated header) and compare with `convect --stream`.
find_package(Threads REQUIRED)
configure_file(server_test_config.hpp.in ${CMAKE_BINARY_DIR}/generated/server_test_config.hpp @ONLY)
add_executable(server_tests server_e2e_test.cpp)
target_link_libraries(server_tests PRIVATE convect_proto convect_core GTest::gtest_main Threads::Threads)
target_include_directories(server_tests PRIVATE ${CMAKE_BINARY_DIR}/generated ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(server_tests convectd convect-replay convect)
gtest_discover_tests(server_tests DISCOVERY_MODE PRE_TEST)
