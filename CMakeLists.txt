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
file(GLOB SONARSIM_CPP_TESTS CONFIGURE_DEPENDS tests/cpp/*.cpp)
add_executable(sonarsim_tests ${SONARSIM_CPP_TESTS})
target_link_libraries(sonarsim_tests PRIVATE sonarsim_egl sonarsim_client GTest::gtest GTest::gtest_main)
target_compile_definitions(sonarsim_tests PRIVATE SONARSIM_BINARY_DIR="${CMAKE_BINARY_DIR}")
include(GoogleTest)
gtest_discover_tests(sonarsim_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "SONARSIM_TEST_DATA=${SONARSIM_ROOT}/tests/data")
