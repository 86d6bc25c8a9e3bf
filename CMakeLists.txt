# sonarsim: the daemon, the native protocol's C++ codec and the C++ client.
cmake_minimum_required(VERSION 3.22)
project(sonarsim VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)

find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
set(SONARSIM_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")
# Every executable in the top of the build folder: build/sonarsimd, ...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(clients/cpp)

enable_testing()
include(GoogleTest)
# Two suites, run by `make test` and apart by `make unit` / `make integration`:
# - unit tests, beside the code they test (server/src/sonar/range_binner_test.cpp
#   by range_binner.cpp): pure functions, codecs and config files, no renderer,
#   no socket, no child process;
# - integration tests, in tests/integration/cpp/: the real renderer, loopback
#   sockets and the built executables.
file(GLOB_RECURSE SONARSIM_UNIT_TESTS CONFIGURE_DEPENDS
  server/src/*_test.cpp protocol/cpp/*_test.cpp tests/fuzz/*_test.cpp)
file(GLOB SONARSIM_INTEGRATION_TESTS CONFIGURE_DEPENDS tests/integration/cpp/*_test.cpp)
foreach(suite unit integration)
  string(TOUPPER ${suite} SUITE)
  add_executable(sonarsim_${suite}_tests ${SONARSIM_${SUITE}_TESTS})
  target_include_directories(sonarsim_${suite}_tests PRIVATE tests/support)
  target_link_libraries(sonarsim_${suite}_tests PRIVATE sonarsim_egl GTest::gtest GTest::gtest_main)
  target_compile_definitions(sonarsim_${suite}_tests PRIVATE SONARSIM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(sonarsim_${suite}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${suite} ENVIRONMENT "SONARSIM_TEST_DATA=${SONARSIM_ROOT}/tests/data")
endforeach()
target_link_libraries(sonarsim_integration_tests PRIVATE sonarsim_client)
