# Stand-alone sub-build with clang for the libFuzzer targets (the main build uses g++).
# Driven from the top-level CMakeLists through ExternalProject.
cmake_minimum_required(VERSION 3.25)
project(cfddem_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Protobuf REQUIRED)
set(ROOT ${CFDDEM_SOURCE_DIR})
set(PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${PROTO_OUT})
add_custom_command(
  OUTPUT ${PROTO_OUT}/cfddem/v1/cfddem.pb.cc
  COMMAND protobuf::protoc --cpp_out=${PROTO_OUT} -I ${ROOT}/protocol/proto ${ROOT}/protocol/proto/cfddem/v1/cfddem.proto
  DEPENDS ${ROOT}/protocol/proto/cfddem/v1/cfddem.proto)
add_library(decoder STATIC
  ${PROTO_OUT}/cfddem/v1/cfddem.pb.cc
  ${ROOT}/protocol/src/Codec.cpp
  ${ROOT}/protocol/src/Messages.cpp
  ${ROOT}/common/src/Log.cpp
  ${ROOT}/common/src/Strings.cpp)
target_include_directories(decoder PUBLIC ${PROTO_OUT} ${ROOT}/protocol/include ${ROOT}/common/include)
target_link_libraries(decoder PUBLIC protobuf::libprotobuf)
target_compile_options(decoder PUBLIC -O1 -g -fsanitize=fuzzer-no-link,address,undefined)
target_link_options(decoder PUBLIC -fsanitize=address,undefined)

add_executable(fuzz_decode fuzz_decode.cpp)
target_link_libraries(fuzz_decode PRIVATE decoder)
target_link_options(fuzz_decode PRIVATE -fsanitize=fuzzer)
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE decoder)
