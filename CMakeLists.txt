cmake_minimum_required(VERSION 3.20)
project(convect VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(CONVECT_WERROR "Treat warnings as errors" ON)
add_compile_options(-Wall -Wextra -Wpedantic)
if(CONVECT_WERROR)
  add_compile_options(-Werror)
endif()

# CGAL is header-only here; we only need its include paths and GMP/MPFR.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)

add_subdirectory(core)
add_subdirectory(streaming)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
