add_library(cfddem_fluid
  src/Grid.cpp
  src/PressureSolver.cpp
  src/Stencil7.cpp
  src/Kernel.cpp
  src/FluidSolver.cpp
  src/ImmersedGrains.cpp
  src/StaggeredUnknowns.cpp
  src/MomentumAssembly.cpp
  src/Piso.cpp
  src/ViscousStress.cpp
  src/ParticleCoupling.cpp
  src/FluidDiagnostics.cpp
  src/MacInterpolation.cpp
  src/FluidService.cpp)
target_include_directories(cfddem_fluid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cfddem_fluid PUBLIC cfddem_models cfddem_protocol cfddem_common OpenMP::OpenMP_CXX PRIVATE cfddem_warnings)

add_executable(fluid_service src/main.cpp)
target_link_libraries(fluid_service PRIVATE cfddem_fluid cfddem_warnings)
