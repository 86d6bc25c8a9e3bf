# sonarsim_client: a small blocking C++ client of the native protocol.
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)

add_library(sonarsim_client STATIC src/client.cpp src/local_daemon.cpp)
target_include_directories(sonarsim_client PUBLIC include PRIVATE ${ASIO_INCLUDE_DIR})
target_compile_definitions(sonarsim_client PRIVATE ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_link_libraries(sonarsim_client PUBLIC sonarsim_protocol Threads::Threads)

add_executable(sonarsim-client-example examples/ping_and_stream.cpp)
target_link_libraries(sonarsim-client-example PRIVATE sonarsim_client)

# The Docker image's HEALTHCHECK: installed with the daemon (make install).
add_executable(sonarsim-health tools/sonarsim_health.cpp)
target_link_libraries(sonarsim-health PRIVATE sonarsim_client)
install(TARGETS sonarsim-health RUNTIME DESTINATION bin)
