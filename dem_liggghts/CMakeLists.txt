# dem_liggghts: the DEM service backed by LIGGGHTS 3.8 as a library (one process, one MPI
# rank). Built only when LIGGGHTS (libliggghts-dev) and MPI are found: the top-level
# CMakeLists adds this folder then.
add_library(cfddem_liggghts STATIC
  src/LiggghtsEngine.cpp
  src/ErrorTrap.cpp
  src/InputScript.cpp
  src/LiggghtsService.cpp)
target_include_directories(cfddem_liggghts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# LIGGGHTS' headers are included as system headers: their own warnings are not ours.
target_include_directories(cfddem_liggghts SYSTEM PRIVATE ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(cfddem_liggghts PUBLIC cfddem_models cfddem_protocol cfddem_common ${LIGGGHTS_LIBRARY} MPI::MPI_CXX
                      PRIVATE cfddem_warnings)

add_executable(dem_liggghts src/main.cpp)
target_link_libraries(dem_liggghts PRIVATE cfddem_liggghts cfddem_warnings)

# The stand-alone check that LIGGGHTS opens as a library in one process and one rank and
# runs a Hertz binary collision (dem_liggghts/tools/liggghts_smoke.cpp).
add_executable(liggghts_smoke tools/liggghts_smoke.cpp)
target_link_libraries(liggghts_smoke PRIVATE cfddem_liggghts cfddem_warnings)
