# convect_server: convectd's sessions, metrics and listener over Boost.Asio.
add_library(convect_server STATIC src/server.cpp src/session.cpp src/metrics.cpp)
target_include_directories(convect_server PUBLIC include PRIVATE src)
target_link_libraries(convect_server PUBLIC convect_proto)
