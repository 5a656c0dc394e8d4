find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(core)
add_subdirectory(tools)
