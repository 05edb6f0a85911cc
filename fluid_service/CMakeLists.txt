add_library(fluid_core
  src/Grid.cpp
  src/DragLaws.cpp
  src/PressureSolver.cpp
  src/Stencil7.cpp
  src/Kernel.cpp
  src/FluidSolver.cpp
  src/FluidService.cpp)
target_include_directories(fluid_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fluid_core PUBLIC protocol cfddem_common PRIVATE cfddem_warnings)

add_executable(fluid_service src/main.cpp)
target_link_libraries(fluid_service PRIVATE fluid_core cfddem_warnings)
