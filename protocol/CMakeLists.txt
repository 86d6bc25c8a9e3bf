# The native protocol's C++ codec: messages generated from sonarsim.proto,
# and the framing around them.
find_package(Protobuf REQUIRED)
find_package(Boost REQUIRED)  # header-only: Boost.CRC for CRC-32C

add_library(sonarsim_protocol STATIC cpp/sonarsim_protocol/framing.cpp)
protobuf_generate(TARGET sonarsim_protocol LANGUAGE cpp
  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/sonarsim.proto
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(sonarsim_protocol PUBLIC cpp ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(sonarsim_protocol PUBLIC protobuf::libprotobuf Boost::headers)
# Generated code trips -Wshadow.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/sonarsim.pb.cc PROPERTIES COMPILE_OPTIONS "-w")
