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
# Both outputs named: with the header missing, ninja saw it only through depfiles, checked
# before the regeneration, so a proto change left objects compiled against the old header
# (a heap-use-after-free in fuzz_config until the next build).
add_custom_command(
  OUTPUT ${PROTO_OUT}/cfddem/v1/cfddem.pb.cc ${PROTO_OUT}/cfddem/v1/cfddem.pb.h
  COMMAND protobuf::protoc --cpp_out=${PROTO_OUT} -I ${ROOT}/protocol/proto ${ROOT}/protocol/proto/cfddem/v1/cfddem.proto
  DEPENDS ${ROOT}/protocol/proto/cfddem/v1/cfddem.proto)
add_library(decoder STATIC
  ${PROTO_OUT}/cfddem/v1/cfddem.pb.cc
  ${ROOT}/protocol/src/Choices.cpp
  ${ROOT}/protocol/src/Codec.cpp
  ${ROOT}/protocol/src/Messages.cpp
  ${ROOT}/common/src/Log.cpp
  ${ROOT}/common/src/Strings.cpp
  ${ROOT}/common/src/DiskFull.cpp)
target_include_directories(decoder PUBLIC ${PROTO_OUT} ${ROOT}/protocol/include ${ROOT}/common/include)
target_link_libraries(decoder PUBLIC protobuf::libprotobuf)
target_compile_options(decoder PUBLIC -O1 -g -fsanitize=fuzzer-no-link,address,undefined)
target_link_options(decoder PUBLIC -fsanitize=address,undefined)

add_executable(fuzz_decode fuzz_decode.cpp)
target_link_libraries(fuzz_decode PRIVATE decoder)
target_link_options(fuzz_decode PRIVATE -fsanitize=fuzzer)
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE decoder)

# The config loader (YAML text -> validated RunConfig), with the factories and the model
# registries it validates against; yaml-cpp is the system library (not instrumented).
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
add_library(config_loader STATIC
  ${ROOT}/orchestrator/config/ConfigNode.cpp
  ${ROOT}/orchestrator/config/RunConfig.cpp
  ${ROOT}/orchestrator/config/DemSetupFactory.cpp
  ${ROOT}/orchestrator/config/FluidSetupFactory.cpp
  ${ROOT}/orchestrator/config/CaseOverrides.cpp
  ${ROOT}/models/src/Range.cpp
  ${ROOT}/models/src/ContactKernels.cpp
  ${ROOT}/models/src/ContactRegistry.cpp
  ${ROOT}/models/src/EngineSupport.cpp
  ${ROOT}/models/src/drag/DragRegistry.cpp
  ${ROOT}/models/src/drag/Stokes.cpp
  ${ROOT}/models/src/drag/SchillerNaumann.cpp
  ${ROOT}/models/src/drag/Gidaspow.cpp
  ${ROOT}/models/src/drag/DiFelice.cpp
  ${ROOT}/models/src/drag/Beetstra.cpp
  ${ROOT}/common/src/Sha256.cpp)
target_include_directories(config_loader PUBLIC ${ROOT}/orchestrator/config ${ROOT}/models/include)
target_link_libraries(config_loader PUBLIC decoder yaml-cpp OpenSSL::Crypto)
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE config_loader)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
