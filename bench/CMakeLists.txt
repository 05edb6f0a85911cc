# Benchmark programs (not timed tests): each prints its figures; see README "Benchmarks".
add_executable(coupling_bench coupling_bench.cpp)
target_link_libraries(coupling_bench PRIVATE cfddem_orchestrator PkgConfig::ZMQ cfddem_warnings)
target_compile_definitions(coupling_bench PRIVATE CFDDEM_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(coupling_bench mock_dem mock_fluid)

add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE cfddem_dem cfddem_config cfddem_warnings)
target_compile_definitions(dem_bench PRIVATE CFDDEM_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The machine's ceiling for two threads in lock-step (the DEM's spin barrier, no shared data).
add_executable(lockstep_bench lockstep_bench.cpp)
target_link_libraries(lockstep_bench PRIVATE cfddem_common Threads::Threads cfddem_warnings)

# The memory bandwidth of this machine, 1 and 2 threads (the roofline of docs/benchmarks.md).
add_executable(stream_bench stream_bench.cpp)
target_link_libraries(stream_bench PRIVATE OpenMP::OpenMP_CXX cfddem_warnings)

add_executable(fluid_bench fluid_bench.cpp)
target_link_libraries(fluid_bench PRIVATE cfddem_fluid cfddem_config cfddem_warnings)
target_compile_definitions(fluid_bench PRIVATE CFDDEM_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(study_bench study_bench.cpp)
target_link_libraries(study_bench PRIVATE yaml-cpp nlohmann_json::nlohmann_json cfddem_warnings)
target_compile_definitions(study_bench PRIVATE CFDDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(study_bench orchestrator fluid_service dem_service)

add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE yaml-cpp nlohmann_json::nlohmann_json cfddem_warnings)
target_compile_definitions(engine_bench PRIVATE CFDDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(engine_bench orchestrator fluid_service dem_service)
if(TARGET dem_liggghts)
  add_dependencies(engine_bench dem_liggghts)
endif()

# Capture tables: streamlines of the frozen flow and coupled particles against filtration theory.
add_executable(capture_bench capture_bench.cpp)
target_link_libraries(capture_bench PRIVATE cfddem_verification cfddem_warnings)
target_compile_definitions(capture_bench PRIVATE CFDDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
