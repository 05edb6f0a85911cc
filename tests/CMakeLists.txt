# Tests live under tests/: unit/ (label unit), physics/ (label physics), integration/
# (label integration, real executables as separate processes), cluster/ (label cluster:
# real Slurm daemons and network namespaces, root only), fuzz/ (label fuzz).
include(GoogleTest)

# ---- test doubles: mock peers that speak the protocol, in
# mocks/CMakeLists.txt (the top level adds them for the benchmarks too)

# ---- shared helpers
add_library(cfddem_test_support STATIC support/TestSupport.cpp support/XdmfCheck.cpp)
target_include_directories(cfddem_test_support PUBLIC support)
target_link_libraries(cfddem_test_support PUBLIC cfddem_common yaml-cpp PRIVATE cfddem_warnings)
target_compile_definitions(cfddem_test_support PRIVATE
  CFDDEM_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  CFDDEM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

function(cfddem_test name label timeout)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cfddem_test_support GTest::gtest GTest::gtest_main cfddem_warnings)
  set(serial FALSE)
  if(label STREQUAL "cluster")
    set(serial TRUE)
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${label} TIMEOUT ${timeout} RUN_SERIAL ${serial}
    DISCOVERY_TIMEOUT 60)
endfunction()

cfddem_test(test_protocol unit 60 unit/test_protocol.cpp)
target_link_libraries(test_protocol PRIVATE cfddem_protocol)
cfddem_test(test_config unit 60 unit/test_config.cpp)
target_link_libraries(test_config PRIVATE cfddem_config cfddem_sweep)
cfddem_test(test_checkpoint_store unit 60 unit/test_checkpoint_store.cpp)
target_link_libraries(test_checkpoint_store PRIVATE cfddem_orchestrator)
cfddem_test(test_run_directory unit 60 unit/test_run_directory.cpp)
target_link_libraries(test_run_directory PRIVATE cfddem_orchestrator)
cfddem_test(test_socket_directory unit 60 unit/test_socket_directory.cpp)
target_link_libraries(test_socket_directory PRIVATE cfddem_orchestrator)
cfddem_test(test_diagnostics_series unit 60 unit/test_diagnostics_series.cpp)
target_link_libraries(test_diagnostics_series PRIVATE cfddem_rundir)
cfddem_test(test_sha256 unit 60 unit/test_sha256.cpp)
target_link_libraries(test_sha256 PRIVATE cfddem_common)
cfddem_test(test_hdf5_file unit 60 unit/test_hdf5_file.cpp)
target_link_libraries(test_hdf5_file PRIVATE cfddem_common)

cfddem_test(test_coupling_scheme unit 60 unit/test_coupling_scheme.cpp)
target_link_libraries(test_coupling_scheme PRIVATE cfddem_orchestrator)

cfddem_test(test_data_schema unit 60 unit/test_data_schema.cpp)
target_link_libraries(test_data_schema PRIVATE cfddem_protocol)

cfddem_test(test_dem_threads unit 120 unit/test_dem_threads.cpp)
target_link_libraries(test_dem_threads PRIVATE cfddem_dem cfddem_config)
cfddem_test(test_spin_barrier unit 60 unit/test_spin_barrier.cpp)
target_link_libraries(test_spin_barrier PRIVATE cfddem_common)
cfddem_test(test_plot unit 60 unit/test_plot.cpp)
target_link_libraries(test_plot PRIVATE cfddem_analysis PkgConfig::CAIRO)
cfddem_test(test_deposit_analysis unit 60 unit/test_deposit_analysis.cpp)
target_link_libraries(test_deposit_analysis PRIVATE cfddem_analysis)

cfddem_test(test_drag_laws unit 60 unit/test_drag_laws.cpp)
target_link_libraries(test_drag_laws PRIVATE cfddem_models)
cfddem_test(test_dem_kernels unit 60 unit/test_dem_kernels.cpp)
target_link_libraries(test_dem_kernels PRIVATE cfddem_models)
cfddem_test(test_contact_models unit 60 unit/test_contact_models.cpp)
target_link_libraries(test_contact_models PRIVATE cfddem_models)
cfddem_test(test_contact_registry unit 60 unit/test_contact_registry.cpp)
target_link_libraries(test_contact_registry PRIVATE cfddem_models)
cfddem_test(test_deposited unit 60 unit/test_deposited.cpp)
target_link_libraries(test_deposited PRIVATE cfddem_dem cfddem_config)
cfddem_test(test_dem_service_handler unit 60 unit/test_dem_service_handler.cpp)
target_link_libraries(test_dem_service_handler PRIVATE cfddem_dem cfddem_config)
cfddem_test(test_dem_physics physics 300 physics/test_dem_physics.cpp)
target_link_libraries(test_dem_physics PRIVATE cfddem_dem cfddem_config)
cfddem_test(test_dem_liquid physics 300 physics/test_dem_liquid.cpp)
target_link_libraries(test_dem_liquid PRIVATE cfddem_dem cfddem_config)

cfddem_test(test_capture_physics physics 300 physics/test_capture_physics.cpp)
target_link_libraries(test_capture_physics PRIVATE cfddem_verification)

cfddem_test(test_fluid_linear_solvers unit 120 unit/test_fluid_linear_solvers.cpp)
target_link_libraries(test_fluid_linear_solvers PRIVATE cfddem_fluid)
cfddem_test(test_fluid_threads integration 300 unit/test_fluid_threads.cpp)
target_link_libraries(test_fluid_threads PRIVATE cfddem_fluid cfddem_config)
cfddem_test(test_fluid_pressure_guess integration 300 unit/test_fluid_pressure_guess.cpp)
target_link_libraries(test_fluid_pressure_guess PRIVATE cfddem_fluid cfddem_config)
cfddem_test(test_fluid_viscous_paths unit 120 unit/test_fluid_viscous_paths.cpp)
target_link_libraries(test_fluid_viscous_paths PRIVATE cfddem_fluid cfddem_config)
cfddem_test(test_fluid_physics physics 600 physics/test_fluid_physics.cpp)
target_link_libraries(test_fluid_physics PRIVATE cfddem_fluid cfddem_config)

cfddem_test(test_fluid_service integration 300 integration/test_fluid_service.cpp)
target_link_libraries(test_fluid_service PRIVATE cfddem_fluid cfddem_config nlohmann_json::nlohmann_json)
add_dependencies(test_fluid_service orchestrator fluid_service mock_dem)

cfddem_test(test_one_way integration 600 integration/test_one_way.cpp)
target_link_libraries(test_one_way PRIVATE cfddem_fluid cfddem_config nlohmann_json::nlohmann_json)
add_dependencies(test_one_way orchestrator fluid_service dem_service)
cfddem_test(test_rolling_response integration 600 integration/test_rolling_response.cpp)
target_link_libraries(test_rolling_response PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_rolling_response orchestrator fluid_service dem_service)

cfddem_test(test_study integration 900 integration/test_study.cpp)
target_link_libraries(test_study PRIVATE nlohmann_json::nlohmann_json cfddem_sweep)
add_dependencies(test_study orchestrator fluid_service dem_service)

cfddem_test(test_slurm_engine unit 60 unit/test_slurm_engine.cpp)
target_link_libraries(test_slurm_engine PRIVATE cfddem_sweep cfddem_config)
cfddem_test(test_slurm_submit integration 300 integration/test_slurm_submit.cpp)
add_dependencies(test_slurm_submit orchestrator fluid_service dem_service)

# ---- label cluster: a real single-node Slurm, network namespaces (root; skip otherwise).
# One at a time: each starts its own daemons and fills the machine's two cores.
cfddem_test(test_cluster cluster 600 cluster/test_cluster.cpp)
target_link_libraries(test_cluster PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_cluster orchestrator fluid_service dem_service)

cfddem_test(test_schema_services integration 300 integration/test_schema_services.cpp)
target_link_libraries(test_schema_services PRIVATE cfddem_protocol nlohmann_json::nlohmann_json)
add_dependencies(test_schema_services orchestrator fluid_service dem_service)

cfddem_test(test_backbone integration 180 integration/test_backbone.cpp)
target_link_libraries(test_backbone PRIVATE cfddem_protocol cfddem_rundir nlohmann_json::nlohmann_json)
add_dependencies(test_backbone orchestrator mock_dem mock_fluid)
cfddem_test(test_rundir integration 180 integration/test_rundir.cpp)
target_link_libraries(test_rundir PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_rundir orchestrator mock_dem mock_fluid)
cfddem_test(test_dem_service integration 300 integration/test_dem_service.cpp)
target_link_libraries(test_dem_service PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_dem_service orchestrator dem_service mock_fluid)

find_program(CFDDEM_CLANGXX NAMES clang++ clang++-14)
set(CFDDEM_CLANGXX_FOR_TSAN ${CFDDEM_CLANGXX})
# ---- The DEM's threaded loop (issue 11, item 4) and the fluid's (item 2) under
# ThreadSanitizer: each driver is an ordinary target; the suite runs it from a sub-build of this project with clang,
# -fsanitize=thread and LLVM's libomp with its Archer tool (label unit).
add_executable(tsan_dem_threads tsan/tsan_dem_threads.cpp)
target_link_libraries(tsan_dem_threads PRIVATE cfddem_dem cfddem_config)
add_executable(tsan_fluid_threads tsan/tsan_fluid_threads.cpp)
target_link_libraries(tsan_fluid_threads PRIVATE cfddem_fluid cfddem_config)
target_include_directories(tsan_fluid_threads PRIVATE support)
if(CFDDEM_CLANGXX_FOR_TSAN AND NOT CFDDEM_TSAN_SUBBUILD)
  include(ExternalProject)
  set(TSAN_BIN ${CMAKE_BINARY_DIR}/tsan-build)
  ExternalProject_Add(tsan_build
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${TSAN_BIN}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CFDDEM_CLANGXX_FOR_TSAN} -DCMAKE_BUILD_TYPE=RelWithDebInfo
               -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread
               -DCFDDEM_TSAN_SUBBUILD=ON -DCFDDEM_BUILD_FUZZERS=OFF -DCFDDEM_BUILD_BENCHMARKS=OFF
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${TSAN_BIN} --target tsan_dem_threads tsan_fluid_threads
    BUILD_ALWAYS ON
    INSTALL_COMMAND "")
  # Archer (LLVM's OpenMP tool for TSan) lives beside clang's libraries.
  execute_process(COMMAND ${CFDDEM_CLANGXX_FOR_TSAN} -print-resource-dir OUTPUT_VARIABLE _res OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(_llvm_lib "${_res}/../.." ABSOLUTE)
  find_library(CFDDEM_ARCHER NAMES archer HINTS ${_llvm_lib})
  set(_archer "")
  if(CFDDEM_ARCHER)
    set(_archer OMP_TOOL_LIBRARIES=${CFDDEM_ARCHER})
  endif()
  add_test(NAME tsan_dem_threads
    COMMAND ${CMAKE_COMMAND} -E env "TSAN_OPTIONS=halt_on_error=1 exitcode=66 ignore_noninstrumented_modules=1" ${_archer}
            ${TSAN_BIN}/bin/tsan_dem_threads ${CMAKE_CURRENT_SOURCE_DIR}/tsan/threads.yaml 6000)
  set_tests_properties(tsan_dem_threads PROPERTIES LABELS unit TIMEOUT 600)
  # The study's rolling law (cdt): no serial part each step, the ghosts written after the kick.
  add_test(NAME tsan_dem_threads_cdt
    COMMAND ${CMAKE_COMMAND} -E env "TSAN_OPTIONS=halt_on_error=1 exitcode=66 ignore_noninstrumented_modules=1" ${_archer}
            ${TSAN_BIN}/bin/tsan_dem_threads ${CMAKE_CURRENT_SOURCE_DIR}/tsan/threads.yaml 9000 cdt)
  set_tests_properties(tsan_dem_threads_cdt PROPERTIES LABELS unit TIMEOUT 600)
  add_test(NAME tsan_fluid_threads
    COMMAND ${CMAKE_COMMAND} -E env "TSAN_OPTIONS=halt_on_error=1 exitcode=66 ignore_noninstrumented_modules=1" ${_archer}
            ${TSAN_BIN}/bin/tsan_fluid_threads ${PROJECT_SOURCE_DIR}/configs/study.yaml 4)
  set_tests_properties(tsan_fluid_threads PROPERTIES LABELS unit TIMEOUT 600)
endif()

# ---- libFuzzer target for the message decoder, built with clang in a sub-build and run
# for a bounded number of iterations in the suite (label fuzz).
if(CFDDEM_BUILD_FUZZERS AND CFDDEM_CLANGXX)
  include(ExternalProject)
  set(FUZZ_BIN ${CMAKE_BINARY_DIR}/fuzz-build)
  ExternalProject_Add(fuzzers
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${FUZZ_BIN}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CFDDEM_CLANGXX} -DCFDDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
               -DCMAKE_BUILD_TYPE=Release
    BUILD_ALWAYS ON
    INSTALL_COMMAND "")
  # At least 1e6 inputs in all between the two targets, side by side under -j2 in about two
  # minutes (decoder ~8000 inputs/s, config loader ~250/s with ASan+UBSan on a loaded machine).
  add_test(NAME fuzz_decode
    COMMAND ${CMAKE_COMMAND} -DFUZZ_BIN=${FUZZ_BIN} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz-work
            -DFUZZER=fuzz_decode -DRUNS=1000000 -DMAX_LEN=4096
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.cmake)
  set_tests_properties(fuzz_decode PROPERTIES LABELS fuzz TIMEOUT 300)
  # The config loader, seeded with the shipped configs, the test cases and hostile texts.
  add_test(NAME fuzz_config
    COMMAND ${CMAKE_COMMAND} -DFUZZ_BIN=${FUZZ_BIN} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz-config-work
            -DFUZZER=fuzz_config -DRUNS=25000 -DMAX_LEN=8192
            "-DSEED_DIRS=${PROJECT_SOURCE_DIR}/configs|${CMAKE_CURRENT_SOURCE_DIR}/integration/cases|${CMAKE_CURRENT_SOURCE_DIR}/physics/cases|${CMAKE_CURRENT_SOURCE_DIR}/fuzz/config_seeds"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.cmake)
  set_tests_properties(fuzz_config PROPERTIES LABELS fuzz TIMEOUT 300)
endif()

# ---- dem_liggghts cross-validation (issue 12); skips where LIGGGHTS was not found
cfddem_test(test_dem_liggghts integration 900 integration/test_dem_liggghts.cpp)
target_link_libraries(test_dem_liggghts PRIVATE cfddem_config cfddem_common nlohmann_json::nlohmann_json)
add_dependencies(test_dem_liggghts orchestrator dem_service fluid_service mock_fluid)
if(CFDDEM_HAVE_LIGGGHTS)
  target_link_libraries(test_dem_liggghts PRIVATE cfddem_liggghts cfddem_dem)
  target_compile_definitions(test_dem_liggghts PRIVATE CFDDEM_HAVE_LIGGGHTS)
  add_dependencies(test_dem_liggghts dem_liggghts)
endif()

# ---- The AVX2 build's start-up check (CMakeLists.txt, CFDDEM_SIMD; common/src/CpuCheck.cpp),
# under qemu's user-mode emulation (Debian qemu-user): on a CPU without AVX2 (Westmere) a
# program of this build stops with the message and status 70; on one with AVX2 (Haswell) it
# reaches its main (the orchestrator's usage).
if(CFDDEM_USE_AVX2)
  find_program(CFDDEM_QEMU qemu-x86_64)
  if(CFDDEM_QEMU)
    add_test(NAME CpuCheck.AnAvx2BuildStopsWithAMessageOnACpuWithoutAvx2
      COMMAND bash -c "out=$(\"$0\" -cpu Westmere \"$1\" 2>&1); rc=$?; echo \"$out (status $rc)\"; [ $rc -eq 70 ] && grep -q 'this CPU has no AVX2; rebuild with -DCFDDEM_SIMD=none' <<<\"$out\""
              ${CFDDEM_QEMU} $<TARGET_FILE:orchestrator>)
    add_test(NAME CpuCheck.AnAvx2BuildRunsOnACpuWithAvx2
      COMMAND ${CFDDEM_QEMU} -cpu Haswell $<TARGET_FILE:orchestrator>)
    set_tests_properties(CpuCheck.AnAvx2BuildStopsWithAMessageOnACpuWithoutAvx2 PROPERTIES LABELS unit TIMEOUT 60)
    set_tests_properties(CpuCheck.AnAvx2BuildRunsOnACpuWithAvx2 PROPERTIES LABELS unit TIMEOUT 60
                         PASS_REGULAR_EXPRESSION "orchestrator: missing command")
  else()
    message(STATUS "cfddem: qemu-x86_64 not found: the CPU check tests are not built (scripts/install_deps.sh installs qemu-user)")
  endif()
endif()

# A configuration without the test suite still generates (the benchmarks need the mock
# peers, which the test suite used to define): configure only, in the build tree.
add_test(NAME Build.ConfiguresWithoutTheTestSuite
         COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${CMAKE_BINARY_DIR}/configure-without-tests
                 -G "${CMAKE_GENERATOR}" "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}" -DCFDDEM_BUILD_TESTS=OFF
                 -DCFDDEM_BUILD_BENCHMARKS=ON)
set_tests_properties(Build.ConfiguresWithoutTheTestSuite PROPERTIES LABELS unit TIMEOUT 300)
