# The contact models without a particle system: the pure formulas (ContactKernels), one
# header per sub-model (contact/), the registry of keys, parameters and combination rules
# (ContactRegistry). The config factory links it to validate a case through the registry.
add_library(dem_models
  models/ContactKernels.cpp
  models/ContactRegistry.cpp)
target_include_directories(dem_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/models)
target_link_libraries(dem_models PUBLIC cfddem_common PRIVATE cfddem_warnings)

add_library(dem_core
  src/ContactLaw.cpp
  src/Insertion.cpp
  src/NeighborList.cpp
  src/DemSystem.cpp
  src/DemSystemAnalysis.cpp
  src/DemSystemFluid.cpp
  src/DemSystemState.cpp
  src/DemService.cpp)
target_include_directories(dem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dem_core PUBLIC dem_models protocol cfddem_common OpenMP::OpenMP_CXX PRIVATE cfddem_warnings)

add_executable(dem_service src/main.cpp)
target_link_libraries(dem_service PRIVATE dem_core cfddem_warnings)
