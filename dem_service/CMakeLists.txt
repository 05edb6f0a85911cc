add_library(cfddem_dem
  src/NeighborList.cpp
  src/ChunkSchedule.cpp
  src/DemSystem.cpp
  src/DemSystemAnalysis.cpp
  src/DemSystemFluid.cpp
  src/DemSystemState.cpp
  src/DemService.cpp)
target_include_directories(cfddem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cfddem_dem PUBLIC cfddem_models cfddem_protocol cfddem_common OpenMP::OpenMP_CXX PRIVATE cfddem_warnings)

add_executable(dem_service src/main.cpp)
target_link_libraries(dem_service PRIVATE cfddem_dem cfddem_warnings)
