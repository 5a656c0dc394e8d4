# convect_proto: the protocol schema (convect.proto), its framing, patch conversions and a
# blocking client connection.
find_package(Protobuf REQUIRED)
find_package(zstd REQUIRED)
find_package(Boost REQUIRED)
find_package(Threads REQUIRED)
add_library(convect_proto STATIC convect.proto src/frame.cpp src/connection.cpp src/patch_messages.cpp)
protobuf_generate(TARGET convect_proto LANGUAGE cpp PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(convect_proto PUBLIC include ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(convect_proto PUBLIC convect_streaming protobuf::libprotobuf Boost::headers Threads::Threads
  PRIVATE zstd::libzstd_shared)
