# The config factory: reads and validates the whole YAML case and builds the services'
# Configure messages (every default and range check lives here). Benchmarks and physics
# tests that only need a case read link this alone.
add_library(cfddem_config
  config/ConfigNode.cpp
  config/RunConfig.cpp
  config/DemSetupFactory.cpp
  config/FluidSetupFactory.cpp
  config/CaseOverrides.cpp)
target_include_directories(cfddem_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/config)
target_link_libraries(cfddem_config PUBLIC cfddem_models cfddem_protocol cfddem_common yaml-cpp PRIVATE cfddem_warnings)

# The run-directory format (what a run leaves on disk): diagnostics series, snapshot index
# and XDMF descriptors, summary.json keys and writing, the directory layout.
add_library(cfddem_rundir
  rundir/AtomicFile.cpp
  rundir/RunDirectory.cpp
  rundir/DiagnosticsSeries.cpp
  rundir/Summary.cpp
  rundir/Xdmf.cpp)
target_include_directories(cfddem_rundir PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/rundir)
target_link_libraries(cfddem_rundir
  PUBLIC cfddem_protocol cfddem_common nlohmann_json::nlohmann_json
  PRIVATE cfddem_warnings)

# Post-processing of a finished run: deposit analysis, the report, PNG plots and pictures.
# Reads runs only through cfddem_rundir and the data schema (protocol/SCHEMA.md).
add_library(cfddem_analysis
  analysis/DepositAnalysis.cpp
  analysis/Plot.cpp
  analysis/Report.cpp)
target_include_directories(cfddem_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/analysis)
target_link_libraries(cfddem_analysis
  PUBLIC cfddem_rundir cfddem_config cfddem_common nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::CAIRO Eigen3::Eigen cfddem_warnings)

# Run control: launching and supervising the services, coupling schemes, checkpoints,
# signals and the window loop.
add_library(cfddem_orchestrator
  src/ChildProcess.cpp
  src/ServiceClient.cpp
  src/CouplingScheme.cpp
  src/StateRequests.cpp
  src/CheckpointStore.cpp
  src/CheckpointManifest.cpp
  src/ExchangeStateFile.cpp
  src/SocketDirectory.cpp
  src/RunLock.cpp
  src/Signals.cpp
  src/SnapshotSchedule.cpp
  src/Orchestrator.cpp)
target_include_directories(cfddem_orchestrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cfddem_orchestrator
  PUBLIC cfddem_config cfddem_rundir cfddem_protocol cfddem_common nlohmann_json::nlohmann_json
  PRIVATE cfddem_warnings)

# The rolling-friction sweep: child orchestrators (run control) and its tables and plots
# (analysis).
add_library(cfddem_sweep sweep/Sweep.cpp sweep/SlurmEngine.cpp)
target_include_directories(cfddem_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
target_link_libraries(cfddem_sweep
  PUBLIC cfddem_config
  PRIVATE cfddem_orchestrator cfddem_analysis cfddem_rundir yaml-cpp nlohmann_json::nlohmann_json cfddem_warnings)

add_executable(orchestrator src/main.cpp)
target_link_libraries(orchestrator PRIVATE cfddem_orchestrator cfddem_analysis cfddem_sweep cfddem_warnings)
