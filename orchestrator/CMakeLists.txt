# The config factory: reads and validates the whole YAML case and builds the services'
# Configure messages (every default and range check lives here). Benchmarks and physics
# tests that only need a case read link this alone.
add_library(cfddem_config
  config/ConfigNode.cpp
  config/RunConfig.cpp
  config/FluidSetupFactory.cpp)
target_include_directories(cfddem_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/config)
target_link_libraries(cfddem_config PUBLIC protocol cfddem_common yaml-cpp PRIVATE fluid_models cfddem_warnings)

add_library(orchestrator_core
  src/ChildProcess.cpp
  src/ServiceClient.cpp
  src/CouplingScheme.cpp
  src/CheckpointStore.cpp
  src/DiagnosticsSeries.cpp
  src/Xdmf.cpp
  src/Orchestrator.cpp
  src/DepositAnalysis.cpp
  src/Plot.cpp
  src/Report.cpp
  src/Sweep.cpp)
target_include_directories(orchestrator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(orchestrator_core
  PUBLIC cfddem_config protocol cfddem_common yaml-cpp nlohmann_json::nlohmann_json PNG::PNG
  PRIVATE cfddem_warnings)

add_executable(orchestrator src/main.cpp)
target_link_libraries(orchestrator PRIVATE orchestrator_core cfddem_warnings)
