# Mock peers that speak the cfddem_protocol (style.md lesson 10): the integration tests' peers and
# the coupling benchmark's.
add_library(mock_faults STATIC MockFaults.cpp)
target_link_libraries(mock_faults PUBLIC cfddem_protocol PRIVATE cfddem_warnings)
add_executable(mock_dem MockDem.cpp)
target_link_libraries(mock_dem PRIVATE mock_faults cfddem_protocol cfddem_common cfddem_warnings)
add_executable(mock_fluid MockFluid.cpp)
target_link_libraries(mock_fluid PRIVATE mock_faults cfddem_protocol cfddem_common cfddem_warnings)
