find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: facts about the model, the thrusters, the observer, the law and the integrator.
add_executable(rovsmc_unit_tests
  test_types.cpp
  test_packet.cpp
  test_heading.cpp
  test_excitation.cpp
  test_vehicle.cpp
  test_thrusters.cpp
  test_allocation.cpp
  test_allocation_loop.cpp
  test_vehicles.cpp
  test_signals.cpp
  test_rk4.cpp
  test_control_law.cpp
  test_ardusub_pid.cpp
  test_observer.cpp
  test_estimators.cpp
  test_composition.cpp
  test_metrics.cpp
  test_json_text.cpp
  test_output.cpp
  test_scenario.cpp
  test_current.cpp
  test_sensor.cpp
  test_sensor_loop.cpp
  test_realtime.cpp
  test_performance_equivalence.cpp
  test_compiled_configuration.cpp
  test_study.cpp
  test_study_records.cpp
  test_scenario_set.cpp
  test_sampled_controller.cpp
  test_kernel_fail_safe.cpp
  test_c_api.cpp
  test_kernel_from_scenario.cpp
  test_simulation.cpp
  test_plant.cpp
  test_fuzz_inputs.cpp
  test_plugin_controller.cpp
  test_plugin_smc.cpp
)
target_link_libraries(rovsmc_unit_tests PRIVATE rovsmc::rovsmc GTest::gtest_main rovsmc_build_options
  # yaml-cpp: test_scenario.cpp compares scenarios/paper.yaml with the field lists
  yaml-cpp nlohmann_json::nlohmann_json)
# test_scenario_set.cpp tests the library's internal typed setter (src/scenario_files.hpp).
target_include_directories(rovsmc_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
# GCC 12 reports Eigen's AVX-512 reductions (maxCoeff) as reading uninitialized lanes, a false
# positive that -march=native exposes in these tests' Eigen expressions on AVX-512 machines
# (ROVSMC_ARCH=native).
# The library and the CLI build clean without this.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(rovsmc_unit_tests PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
endif()
target_compile_definitions(rovsmc_unit_tests PRIVATE
  ROVSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# test_plugin_controller.cpp loads the example plugin and three broken ones by path.
if(NOT ROVSMC_BUILD_EXAMPLES)  # examples/CMakeLists.txt builds it otherwise
  rovsmc_add_plugin(rovsmc_pd_plugin ${PROJECT_SOURCE_DIR}/examples/plugin/pd_plugin.c)
endif()
rovsmc_add_plugin(rovsmc_test_plugin_missing_update plugins/broken_plugin.c)
target_compile_definitions(rovsmc_test_plugin_missing_update PRIVATE ROVSMC_BROKEN_MISSING_UPDATE)
rovsmc_add_plugin(rovsmc_test_plugin_wrong_abi plugins/broken_plugin.c)
target_compile_definitions(rovsmc_test_plugin_wrong_abi PRIVATE ROVSMC_BROKEN_WRONG_ABI)
rovsmc_add_plugin(rovsmc_test_plugin_old_abi plugins/broken_plugin.c)
target_compile_definitions(rovsmc_test_plugin_old_abi PRIVATE ROVSMC_BROKEN_OLD_ABI)
rovsmc_add_plugin(rovsmc_test_plugin_faulty plugins/faulty_plugin.c)
# The paper's SMC law as a plugin (test_plugin_smc.cpp: it reproduces the smc run).
if(NOT ROVSMC_BUILD_EXAMPLES)
  rovsmc_add_plugin(rovsmc_smc_plugin ${PROJECT_SOURCE_DIR}/examples/plugin/smc_plugin.c)
endif()
add_dependencies(rovsmc_unit_tests rovsmc_pd_plugin rovsmc_smc_plugin
  rovsmc_test_plugin_missing_update rovsmc_test_plugin_wrong_abi rovsmc_test_plugin_old_abi
  rovsmc_test_plugin_faulty)
target_compile_definitions(rovsmc_unit_tests PRIVATE
  ROVSMC_PD_PLUGIN="$<TARGET_FILE:rovsmc_pd_plugin>"
  ROVSMC_SMC_PLUGIN="$<TARGET_FILE:rovsmc_smc_plugin>"
  ROVSMC_MISSING_UPDATE_PLUGIN="$<TARGET_FILE:rovsmc_test_plugin_missing_update>"
  ROVSMC_WRONG_ABI_PLUGIN="$<TARGET_FILE:rovsmc_test_plugin_wrong_abi>"
  ROVSMC_OLD_ABI_PLUGIN="$<TARGET_FILE:rovsmc_test_plugin_old_abi>"
  ROVSMC_FAULTY_PLUGIN="$<TARGET_FILE:rovsmc_test_plugin_faulty>")
gtest_discover_tests(rovsmc_unit_tests DISCOVERY_TIMEOUT 60)

# What the boundary layer does to ANTSMC's effort, on full 50-s runs (the fact behind the
# report's reading of claim g2; the claims themselves: paper_claims below).
add_executable(rovsmc_boundary_layer_tests test_boundary_layer.cpp)
target_link_libraries(rovsmc_boundary_layer_tests PRIVATE rovsmc::rovsmc GTest::gtest_main rovsmc_build_options)
add_test(NAME boundary_layer_floor COMMAND rovsmc_boundary_layer_tests)
set_tests_properties(boundary_layer_floor PROPERTIES LABELS claims)

# The command-line contract: exit codes, messages, files.
if(ROVSMC_BUILD_APPS)
  add_executable(rovsmc_cli_tests test_cli.cpp test_reliability_cli.cpp test_golden.cpp
    test_vehicle_cli.cpp test_plugin_cli.cpp test_compare_cli.cpp test_external_law_cli.cpp)
  target_link_libraries(rovsmc_cli_tests PRIVATE rovsmc::rovsmc GTest::gtest_main rovsmc_build_options
    nlohmann_json::nlohmann_json)
  # What the golden files' last bits depend on (tests/golden/BUILD): the compiler (family and
  # major version) and the instruction set. Not the build type nor sanitizers: with FP contraction
  # off, -O1 + ASan/UBSan and -O3 give the same bits (docs/reliability.md, "Across machines").
  string(REGEX MATCH "^[0-9]+" _compiler_major "${CMAKE_CXX_COMPILER_VERSION}")
  set(_golden_arch "${ROVSMC_ARCH}")
  if(NOT _golden_arch)
    set(_golden_arch "default")
  endif()
  set(ROVSMC_BUILD_SIGNATURE
    "${CMAKE_CXX_COMPILER_ID} ${_compiler_major} -march=${_golden_arch} -ffp-contract=off")
  target_compile_definitions(rovsmc_cli_tests PRIVATE
    ROVSMC_CLI="$<TARGET_FILE:rovsmc_cli>"
    ROVSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROVSMC_BUILD_SIGNATURE="${ROVSMC_BUILD_SIGNATURE}")
  add_dependencies(rovsmc_cli_tests rovsmc_cli rovsmc_pd_plugin rovsmc_test_plugin_faulty
    rovsmc_test_plugin_missing_update)
  target_compile_definitions(rovsmc_cli_tests PRIVATE  # test_plugin_cli.cpp
    ROVSMC_PD_PLUGIN="$<TARGET_FILE:rovsmc_pd_plugin>"
    ROVSMC_MISSING_UPDATE_PLUGIN="$<TARGET_FILE:rovsmc_test_plugin_missing_update>"
    ROVSMC_FAULTY_PLUGIN="$<TARGET_FILE:rovsmc_test_plugin_faulty>")
  gtest_discover_tests(rovsmc_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()

# rovsmc paper / plot end to end: figures, report, verdicts (Debian's python3 + matplotlib).
if(ROVSMC_BUILD_APPS)
  find_program(ROVSMC_TEST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT ROVSMC_TEST_PYTHON)
    find_program(ROVSMC_TEST_PYTHON NAMES python3 REQUIRED)
  endif()
  add_test(NAME paper_command
    COMMAND ${ROVSMC_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paper/test_paper.py
            $<TARGET_FILE:rovsmc_cli>)
  set_tests_properties(paper_command PROPERTIES LABELS paper TIMEOUT 900)
  # The paper's claims (a)-(g) about Figs. 3-19 (Section IV) on the full 50-s scenario, as the
  # one judge, python/rovsmc_report.py, gives them in report.md.
  add_test(NAME paper_claims
    COMMAND ${ROVSMC_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paper/test_claims.py
            $<TARGET_FILE:rovsmc_cli> ${PROJECT_SOURCE_DIR}/python/rovsmc_plot.py)
  set_tests_properties(paper_claims PROPERTIES LABELS claims TIMEOUT 600)
  # `rovsmc compare` and `rovsmc plot --compare`: the comparison's figures and report.md.
  add_test(NAME compare_command
    COMMAND ${ROVSMC_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paper/test_compare.py
            $<TARGET_FILE:rovsmc_cli>)
  set_tests_properties(compare_command PROPERTIES LABELS "paper;python" TIMEOUT 300)
  # python/rovsmc_study_table.py (the tables of docs/baselines.md from a study's runs.csv).
  add_test(NAME study_table
    COMMAND ${ROVSMC_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/study/test_study_table.py
            ${PROJECT_SOURCE_DIR}/python/rovsmc_study_table.py)
  set_tests_properties(study_table PROPERTIES LABELS study TIMEOUT 60)
endif()

# `rovsmc study`: determinism across threads, shards and MPI ranks; merge; SIGINT; exit codes.
if(ROVSMC_BUILD_APPS)
  add_executable(rovsmc_study_cli_tests test_study_cli.cpp)
  target_link_libraries(rovsmc_study_cli_tests PRIVATE GTest::gtest_main rovsmc_build_options)
  target_compile_definitions(rovsmc_study_cli_tests PRIVATE
    ROVSMC_CLI="$<TARGET_FILE:rovsmc_cli>"
    ROVSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    $<$<BOOL:${ROVSMC_HAVE_MPI}>:ROVSMC_MPIEXEC="${MPIEXEC_EXECUTABLE}">)
  add_dependencies(rovsmc_study_cli_tests rovsmc_cli)
  gtest_discover_tests(rovsmc_study_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS study)
endif()

# `rovsmc tune`'s tuner (NLopt): known optima, budgets, penalties, determinism, validation.
add_executable(rovsmc_tune_tests test_tune.cpp)
target_link_libraries(rovsmc_tune_tests PRIVATE rovsmc_tune GTest::gtest_main rovsmc_build_options)
target_compile_definitions(rovsmc_tune_tests PRIVATE ROVSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rovsmc_tune_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS tune)

# `rovsmc tune` end to end: threads, tuned.yaml under `rovsmc run`, exit codes, SIGINT.
if(ROVSMC_BUILD_APPS)
  add_executable(rovsmc_tune_cli_tests test_tune_cli.cpp)
  target_link_libraries(rovsmc_tune_cli_tests PRIVATE GTest::gtest_main rovsmc_build_options
    nlohmann_json::nlohmann_json)
  target_compile_definitions(rovsmc_tune_cli_tests PRIVATE
    ROVSMC_CLI="$<TARGET_FILE:rovsmc_cli>"
    ROVSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(rovsmc_tune_cli_tests rovsmc_cli)
  gtest_discover_tests(rovsmc_tune_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS tune)
endif()

# bench/calibration/hand_loop.cpp, the single-file loop that calibrates a machine
# (docs/performance.md), against the library within 1e-10: built and run on every CPU, so the
# calibration program measures the library's work wherever it is used.
add_executable(rovsmc_hand_loop_check ${PROJECT_SOURCE_DIR}/bench/hand_loop_check.cpp)
target_link_libraries(rovsmc_hand_loop_check PRIVATE rovsmc::rovsmc)
add_test(NAME hand_loop_matches_library COMMAND rovsmc_hand_loop_check)

# find_package(rovsmc) from another project, against a staged install of this build.
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DROVSMC_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
    -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.cmake)
set_tests_properties(package_consumer PROPERTIES LABELS package)

# The combination matrix (tests/matrix, docs/reliability.md): every user-facing path on every
# vehicle x allocation x sampling x sensor of tests/matrix/matrix.py. One ctest entry per path.
# The Python module's paths run where it is built (they skip elsewhere, e.g. in the asan preset).
if(ROVSMC_BUILD_APPS)
  add_executable(rovsmc_matrix_probe matrix/matrix_probe.cpp)
  target_link_libraries(rovsmc_matrix_probe PRIVATE rovsmc::rovsmc rovsmc_build_options)
  set(_matrix_env
    ROVSMC_CLI=$<TARGET_FILE:rovsmc_cli>
    ROVSMC_MATRIX_PROBE=$<TARGET_FILE:rovsmc_matrix_probe>
    ROVSMC_PD_PLUGIN=$<TARGET_FILE:rovsmc_pd_plugin>
    ROVSMC_SMC_PLUGIN=$<TARGET_FILE:rovsmc_smc_plugin>
    ROVSMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    MPLBACKEND=Agg
    PYTHONDONTWRITEBYTECODE=1)
  set(_matrix_paths run paper study study_mixed_vehicles tune vehicle kernel_and_c_api)
  if(ROVSMC_PYTHON)
    list(APPEND _matrix_env PYTHONPATH=${PROJECT_BINARY_DIR}/python)
    list(APPEND _matrix_paths python_simulate python_study python_study_mixed_vehicles
      python_controller python_plant)
  endif()
  foreach(_path IN LISTS _matrix_paths)
    add_test(NAME matrix_${_path}
      COMMAND ${ROVSMC_TEST_PYTHON} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/matrix/test_matrix.py::test_${_path}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/matrix)
    set_tests_properties(matrix_${_path} PROPERTIES LABELS matrix
      ENVIRONMENT "${_matrix_env}" TIMEOUT 900)
  endforeach()
endif()

# CITATION.cff cites this version under the license of LICENSE.
add_test(NAME citation_cff
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/meta/citation.cmake)

# No file in src/, include/ or app/ over 600 lines (docs/style.md, habit 15).
add_test(NAME file_length
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DMAX_LINES=600
    -P ${CMAKE_CURRENT_SOURCE_DIR}/meta/file_length.cmake)
set_tests_properties(file_length PROPERTIES LABELS layout)

# No source spells a declared name (a Named<T> table: integrators, allocation methods, presets)
# or the per-DOF axis names a second time (issue 24; tests/meta/spelled_once.py).
if(ROVSMC_TEST_PYTHON)
  add_test(NAME spelled_once
    COMMAND ${ROVSMC_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/meta/spelled_once.py
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(spelled_once PROPERTIES LABELS layout)
endif()

# The installed tree on its own: shipped scenarios, vehicles and examples under share/rovsmc,
# run by the installed rovsmc (and its figures drawn by the installed scripts).
if(ROVSMC_BUILD_APPS)
  # No figures under the sanitizers (the asan preset builds no Python module and its CI step
  # need not draw). ROVSMC_SANITIZE is a list like "address,undefined": tested in CMake, not
  # with $<BOOL:...>, which takes one argument and would split at the comma.
  if(ROVSMC_SANITIZE)
    set(_installed_plot OFF)
  else()
    set(_installed_plot ON)
  endif()
  add_test(NAME installed_cli
    COMMAND ${CMAKE_COMMAND}
      -DROVSMC_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_cli
      -DPLOT=${_installed_plot}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
  set_tests_properties(installed_cli PROPERTIES LABELS package TIMEOUT 300)
endif()
