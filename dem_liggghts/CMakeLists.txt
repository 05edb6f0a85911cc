# dem_liggghts: the DEM service backed by LIGGGHTS 3.8 as a library (one process, one MPI
# rank). Built only when LIGGGHTS (libliggghts-dev) and MPI are found: the top-level
# CMakeLists adds this folder then.
add_library(liggghts_engine STATIC
  src/LiggghtsEngine.cpp
  src/ErrorTrap.cpp
  src/InputScript.cpp
  src/LiggghtsService.cpp)
target_include_directories(liggghts_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# LIGGGHTS' headers are included as system headers: their own warnings are not ours.
target_include_directories(liggghts_engine SYSTEM PUBLIC ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(liggghts_engine PUBLIC cfddem_models protocol cfddem_common ${LIGGGHTS_LIBRARY} MPI::MPI_CXX
                      PRIVATE cfddem_warnings)

add_executable(dem_liggghts src/main.cpp)
target_link_libraries(dem_liggghts PRIVATE liggghts_engine cfddem_warnings)

# The stand-alone check that LIGGGHTS opens as a library in one process and one rank and
# runs a Hertz binary collision (dem_liggghts/tools/liggghts_smoke.cpp).
add_executable(liggghts_smoke tools/liggghts_smoke.cpp)
target_link_libraries(liggghts_smoke PRIVATE liggghts_engine cfddem_warnings)
