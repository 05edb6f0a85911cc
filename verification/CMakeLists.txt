# Verification: what the physics tests and benchmarks compare the solvers with, kept apart
# from the solvers. Filtration theory (single-collector efficiencies of the cell models),
# streamline capture of a frozen flow, and the capture drivers over the real fluid service
# path and the DEM with its case (cases/capture.yaml).
add_library(cfddem_verification
  src/FiltrationTheory.cpp
  src/StreamlineCapture.cpp
  src/CaptureStudy.cpp)
target_include_directories(cfddem_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cfddem_verification PUBLIC cfddem_fluid cfddem_dem cfddem_config PRIVATE cfddem_warnings)
