add_library(dem_core
  src/NeighborList.cpp
  src/ChunkSchedule.cpp
  src/DemSystem.cpp
  src/DemSystemAnalysis.cpp
  src/DemSystemFluid.cpp
  src/DemSystemState.cpp
  src/DemService.cpp)
target_include_directories(dem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dem_core PUBLIC cfddem_models protocol cfddem_common OpenMP::OpenMP_CXX PRIVATE cfddem_warnings)

add_executable(dem_service src/main.cpp)
target_link_libraries(dem_service PRIVATE dem_core cfddem_warnings)
