add_library(cfddem_common
  src/Log.cpp
  src/Sha256.cpp
  src/Hdf5File.cpp
  src/DiskFull.cpp
  src/PartialFile.cpp
  src/Strings.cpp
  src/Allocator.cpp)
target_include_directories(cfddem_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(cfddem_common SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(cfddem_common PUBLIC ${HDF5_C_LIBRARIES} PRIVATE OpenSSL::Crypto cfddem_warnings)
target_compile_definitions(cfddem_common PUBLIC ${HDF5_DEFINITIONS})
