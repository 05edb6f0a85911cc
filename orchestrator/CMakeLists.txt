add_library(orchestrator_core
  src/ConfigNode.cpp
  src/RunConfig.cpp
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
  PUBLIC protocol cfddem_common yaml-cpp nlohmann_json::nlohmann_json PNG::PNG
  PRIVATE cfddem_warnings)

add_executable(orchestrator src/main.cpp)
target_link_libraries(orchestrator PRIVATE orchestrator_core cfddem_warnings)
