find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: facts about the model, the thrusters, the observer, the law and the integrator.
add_executable(rovsmc_unit_tests
  test_types.cpp
  test_vehicle.cpp
  test_thrusters.cpp
  test_signals.cpp
  test_rk4.cpp
  test_control_law.cpp
  test_observer.cpp
  test_metrics.cpp
  test_output.cpp
  test_scenario.cpp
  test_realtime.cpp
)
target_link_libraries(rovsmc_unit_tests PRIVATE rovsmc::rovsmc GTest::gtest_main rovsmc_build_options)
target_compile_definitions(rovsmc_unit_tests PRIVATE
  ROVSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rovsmc_unit_tests DISCOVERY_TIMEOUT 60)

# The paper's claims on full 50-s runs (Section IV; interpretation section 6).
add_executable(rovsmc_claims_tests test_claims.cpp)
target_link_libraries(rovsmc_claims_tests PRIVATE rovsmc::rovsmc GTest::gtest_main rovsmc_build_options)
gtest_discover_tests(rovsmc_claims_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS claims)

# The command-line contract: exit codes, messages, files.
if(ROVSMC_BUILD_APPS)
  add_executable(rovsmc_cli_tests test_cli.cpp)
  target_link_libraries(rovsmc_cli_tests PRIVATE rovsmc::rovsmc GTest::gtest_main rovsmc_build_options)
  target_compile_definitions(rovsmc_cli_tests PRIVATE
    ROVSMC_CLI="$<TARGET_FILE:rovsmc_cli>"
    ROVSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(rovsmc_cli_tests rovsmc_cli)
  gtest_discover_tests(rovsmc_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()

# find_package(rovsmc) from another project, against a staged install of this build.
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DROVSMC_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
    -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.cmake)
set_tests_properties(package_consumer PROPERTIES LABELS package)
