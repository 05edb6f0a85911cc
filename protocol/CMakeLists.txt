# The wire contract: generated protobuf code plus a small channel library.
# ZeroMQ is linked PRIVATE: nothing outside protocol/ sees it.
set(PROTO_SRC ${CMAKE_CURRENT_SOURCE_DIR}/proto/cfddem/v1/cfddem.proto)
set(PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${PROTO_OUT})
add_custom_command(
  OUTPUT ${PROTO_OUT}/cfddem/v1/cfddem.pb.cc ${PROTO_OUT}/cfddem/v1/cfddem.pb.h
  COMMAND protobuf::protoc --cpp_out=${PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR}/proto ${PROTO_SRC}
  DEPENDS ${PROTO_SRC}
  COMMENT "protoc cfddem/v1/cfddem.proto")

add_library(cfddem_proto_gen OBJECT ${PROTO_OUT}/cfddem/v1/cfddem.pb.cc)
target_include_directories(cfddem_proto_gen SYSTEM PUBLIC ${PROTO_OUT})
target_link_libraries(cfddem_proto_gen PUBLIC protobuf::libprotobuf)

add_library(cfddem_protocol
  src/Choices.cpp
  src/Codec.cpp
  src/Completeness.cpp
  src/Deposited.cpp
  src/DataSchema.cpp
  src/DemExchange.cpp
  src/Channel.cpp
  src/Messages.cpp
  src/ServiceRuntime.cpp
  src/StateFile.cpp
  $<TARGET_OBJECTS:cfddem_proto_gen>)
target_include_directories(cfddem_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(cfddem_protocol SYSTEM PUBLIC ${PROTO_OUT})
target_link_libraries(cfddem_protocol
  PUBLIC protobuf::libprotobuf cfddem_models cfddem_common
  PRIVATE cppzmq PkgConfig::ZMQ Threads::Threads cfddem_warnings)
