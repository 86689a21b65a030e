cmake_minimum_required(VERSION 3.22)
project(rovsmc VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Output-feedback adaptive terminal sliding-mode control of a 4-DOF ROV")

option(ROVSMC_BUILD_TESTS "Build the unit and integration tests" ON)
option(ROVSMC_BUILD_APPS "Build the rovsmc command-line tool" ON)
option(ROVSMC_BUILD_EXAMPLES "Build the controller-kernel examples in examples/ (C and C++)" ON)
# The instruction set. On x86-64 the default is x86-64-v3 (AVX2 + FMA: every Intel CPU since
# Haswell, every AMD since Zen): one code path on every machine, so the same inputs give the same
# bits on an AVX2 EPYC and an AVX-512 Xeon (docs/reliability.md, "Across machines"). "native"
# tunes for the build machine (measured bit-identical to x86-64-v3 on znver3 and skylake-avx512,
# but not guaranteed elsewhere); an empty value keeps the compiler's default (preset portable).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_rovsmc_default_arch "x86-64-v3")
else()
  set(_rovsmc_default_arch "")
endif()
set(ROVSMC_ARCH "${_rovsmc_default_arch}" CACHE STRING
  "Instruction set (-march=VALUE): x86-64-v3 (default on x86-64), native, or empty for the compiler default")
option(ROVSMC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(ROVSMC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang++ only)" OFF)
set(ROVSMC_SANITIZE "" CACHE STRING
  "Sanitizers for the library and everything linking it, e.g. address,undefined (preset asan)")
set(ROVSMC_WITH_MPI AUTO CACHE STRING
  "MPI mode of `rovsmc study` (Open MPI): AUTO (if found), ON (required) or OFF")
set_property(CACHE ROVSMC_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
option(ROVSMC_BUILD_BENCHMARKS "Build the Google Benchmark timings in bench/ (target bench runs them)" OFF)

# The Python module `rovsmc` (python/bindings, docs/python.md) needs pybind11 and an interpreter
# with numpy: Debian's /usr/bin/python3 (python3-dev, python3-numpy), not whatever `python3` is
# first on PATH (pyenv, conda), unless -DPython3_EXECUTABLE says otherwise. ON when they are
# found; never with sanitizers (an ASan runtime cannot be loaded into an unsanitized Python).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG QUIET)
set(_rovsmc_python_default OFF)
if(Python3_NumPy_FOUND AND pybind11_FOUND AND NOT ROVSMC_SANITIZE)
  set(_rovsmc_python_default ON)
endif()
option(ROVSMC_PYTHON "Build the Python module rovsmc (pybind11; Python 3 with numpy)"
  ${_rovsmc_python_default})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)  # header-only: needed to build, not by consumers

# ---------------------------------------------------------------------------------------------
# Library
add_library(rovsmc
  src/allocation.cpp
  src/ardusub_pid.cpp
  src/c_api.cpp
  src/closed_loop.cpp
  src/composition_controller.cpp
  src/control_law.cpp
  src/csv_log.cpp
  src/current.cpp
  src/json_text.cpp
  src/kalman_estimator.cpp
  src/kernel_from_scenario.cpp
  src/levant_differentiator.cpp
  src/metrics.cpp
  src/metrics_json.cpp
  src/observer.cpp
  src/output_file.cpp
  src/excitation.cpp
  src/plant.cpp
  src/plugin_controller.cpp
  src/presets.cpp
  src/random.cpp
  src/sampled_controller.cpp
  src/scenario_files.cpp
  src/scenario_read_controllers.cpp
  src/scenario_read_vehicle.cpp
  src/scenario_reader.cpp
  src/scenario_relations.cpp
  src/scenario_set.cpp
  src/scenario_sanity.cpp
  src/scenario_tree.cpp
  src/scenario_yaml.cpp
  src/scenario_writer.cpp
  src/sensor.cpp
  src/signals.cpp
  src/simulation.cpp
  src/simulation_bodies_4.cpp
  src/simulation_bodies_5.cpp
  src/simulation_bodies_6.cpp
  src/simulation_bodies_8.cpp
  src/simulation_bodies_12.cpp
  src/study.cpp
  src/study_csv.cpp
  src/study_records.cpp
  src/study_key_lookup.cpp
  src/study_overrides.cpp
  src/study_report.cpp
  src/study_samples.cpp
  src/study_spec.cpp
  src/thrusters.cpp
  src/vehicle.cpp
  src/vehicle_report.cpp
)
# The default scenario is scenarios/paper.yaml itself, compiled in byte for byte as a raw string
# literal (one file, not two copies); editing the file re-runs CMake.
set(ROVSMC_PAPER_YAML ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper.yaml)
file(READ ${ROVSMC_PAPER_YAML} ROVSMC_PAPER_YAML_TEXT)
string(FIND "${ROVSMC_PAPER_YAML_TEXT}" ")paper_yaml" _rovsmc_delimiter)
if(NOT _rovsmc_delimiter EQUAL -1)
  message(FATAL_ERROR "scenarios/paper.yaml contains the raw-string delimiter of src/paper_yaml.cpp.in")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ROVSMC_PAPER_YAML})
configure_file(src/paper_yaml.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_yaml.cpp @ONLY)
target_sources(rovsmc PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_yaml.cpp)
# The built-in vehicles (`vehicle: NAME`), vehicles/NAME.yaml compiled in the same way.
set(ROVSMC_VEHICLES polaris bluerov2_heavy)
set(ROVSMC_VEHICLE_ENTRIES "")
foreach(_rovsmc_vehicle IN LISTS ROVSMC_VEHICLES)
  set(_rovsmc_vehicle_file ${CMAKE_CURRENT_SOURCE_DIR}/vehicles/${_rovsmc_vehicle}.yaml)
  file(READ ${_rovsmc_vehicle_file} _rovsmc_vehicle_text)
  string(FIND "${_rovsmc_vehicle_text}" ")vehicle_yaml" _rovsmc_delimiter)
  if(NOT _rovsmc_delimiter EQUAL -1)
    message(FATAL_ERROR "${_rovsmc_vehicle_file} contains the raw-string delimiter of src/vehicles_yaml.cpp.in")
  endif()
  string(APPEND ROVSMC_VEHICLE_ENTRIES
    "    {\"${_rovsmc_vehicle}\", R\"vehicle_yaml(${_rovsmc_vehicle_text})vehicle_yaml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_rovsmc_vehicle_file})
endforeach()
configure_file(src/vehicles_yaml.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/vehicles_yaml.cpp @ONLY)
target_sources(rovsmc PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/vehicles_yaml.cpp)
# The compiled bodies (src/simulation_loop.hpp): about a dozen simulation loops per translation
# unit, which exhaust GCC's per-unit inlining budget (the paper's ANTSMC then measured 2,845
# instructions per step instead of 2,519: docs/performance.md, "Fourth round"); GCC only, and
# not in a sanitizer build, where it costs compile time (56 -> 88 s a unit) and buys nothing.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT ROVSMC_SANITIZE)
  set_source_files_properties(
    src/simulation_bodies_4.cpp src/simulation_bodies_5.cpp src/simulation_bodies_6.cpp
    src/simulation_bodies_8.cpp src/simulation_bodies_12.cpp
    PROPERTIES COMPILE_OPTIONS "--param=inline-unit-growth=1000;--param=large-unit-insns=1000000")
endif()
add_library(rovsmc::rovsmc ALIAS rovsmc)
target_compile_features(rovsmc PUBLIC cxx_std_20)
target_include_directories(rovsmc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rovsmc PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
  ${CMAKE_DL_LIBS})  # dlopen: controller plugins (plugin_controller.hpp)
set_target_properties(rovsmc PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME rovsmc)

# Warnings and tuning for this project's own targets only (never global flags).
add_library(rovsmc_build_options INTERFACE)
target_compile_options(rovsmc_build_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  # packet.hpp's 32-byte vectors are passed and returned only between inline functions; without
  # AVX (the portable build) GCC and Clang warn that such a return would change the ABI.
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>
  # GCC 12's -Wrestrict misfires on libstdc++'s own std::string operator+ (GCC PR 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  $<$<BOOL:${ROVSMC_WARNINGS_AS_ERRORS}>:-Werror>)
target_link_libraries(rovsmc PRIVATE $<BUILD_INTERFACE:rovsmc_build_options>)
# -march changes the alignment Eigen requires of fixed-size types (AVX: 32 bytes), which is part
# of the ABI of every function taking a Vec4. So it is a PUBLIC option: code that links rovsmc,
# in this tree or through find_package, is compiled for the same instruction set.
if(ROVSMC_ARCH)
  target_compile_options(rovsmc PUBLIC -march=${ROVSMC_ARCH})
endif()
# No floating-point contraction: a*b+c is two roundings on every CPU and with every compiler,
# never a fused multiply-add where the target happens to have FMA. With it the last bits of
# every result depend on the instruction set (docs/reliability.md, "Across machines"), and a
# test or golden file that expects exact bits would hold on one CPU and fail on the next. PUBLIC,
# so the tests, the CLI and a find_package consumer compute their expected values the same way.
target_compile_options(rovsmc PUBLIC $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>
  $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-ffp-contract=off>)
# Sanitizers are PUBLIC for the same reason: the runtime must be linked by whatever links a
# sanitized rovsmc (the CLI, the tests, a find_package consumer). Any error stops the program
# (-fno-sanitize-recover=all), so a test cannot pass over a finding.
if(ROVSMC_SANITIZE)
  target_compile_options(rovsmc PUBLIC -fsanitize=${ROVSMC_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_link_options(rovsmc PUBLIC -fsanitize=${ROVSMC_SANITIZE} -fno-sanitize-recover=all)
endif()

# ---------------------------------------------------------------------------------------------
# The tuner of `rovsmc tune` (docs/tuning.md): NLopt's derivative-free optimizers on the study
# machinery. A library of its own, for the CLI and the tests, not installed: rovsmc itself (and
# a find_package consumer) does not depend on NLopt.
find_package(NLopt 2.6 REQUIRED)
add_library(rovsmc_tune STATIC src/tune.cpp src/tune_evaluation.cpp src/tune_keys.cpp
  src/tune_outputs.cpp src/tune_spec.cpp src/tuning.cpp)
target_include_directories(rovsmc_tune PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rovsmc_tune PUBLIC rovsmc::rovsmc PRIVATE NLopt::nlopt
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> rovsmc_build_options)

# ---------------------------------------------------------------------------------------------
# Command-line tool
if(ROVSMC_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_executable(rovsmc_cli app/main.cpp app/commands.cpp app/interrupt.cpp app/launcher.cpp
    app/progress.cpp
    app/study_command.cpp app/tune_command.cpp)
  set_target_properties(rovsmc_cli PROPERTIES OUTPUT_NAME rovsmc)
  find_package(Threads REQUIRED)
  target_link_libraries(rovsmc_cli PRIVATE rovsmc::rovsmc rovsmc_tune CLI11::CLI11 Threads::Threads
    rovsmc_build_options)
  target_compile_definitions(rovsmc_cli PRIVATE ROVSMC_VERSION="${PROJECT_VERSION}"
    ROVSMC_SOURCE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/python/rovsmc_plot.py"
    ROVSMC_SOURCE_STUDY_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/python/rovsmc_study_plot.py"
    ROVSMC_SOURCE_TUNE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/python/rovsmc_tune_plot.py")
  # MPI only for the CLI (rovsmc study under mpirun); the library never links it.
  set(ROVSMC_HAVE_MPI OFF)
  if(ROVSMC_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
    set(ROVSMC_HAVE_MPI ON)
  elseif(ROVSMC_WITH_MPI STREQUAL "AUTO")
    find_package(MPI QUIET COMPONENTS CXX)
    set(ROVSMC_HAVE_MPI ${MPI_CXX_FOUND})
  endif()
  if(ROVSMC_HAVE_MPI)
    target_link_libraries(rovsmc_cli PRIVATE MPI::MPI_CXX)
    target_compile_definitions(rovsmc_cli PRIVATE ROVSMC_HAVE_MPI=1)
  endif()
  message(STATUS "rovsmc study: MPI mode ${ROVSMC_HAVE_MPI}")
  install(TARGETS rovsmc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------------------------------------
# Install and export: find_package(rovsmc) gives rovsmc::rovsmc.
install(TARGETS rovsmc EXPORT rovsmcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/rovsmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The shipped inputs, laid out as in the source tree so that their relative paths hold (a study's
# `base: ../scenarios/paper.yaml`, an example's `vehicle: bluerov2_vectored6.yaml`). The built-in
# vehicles are compiled in as well: `vehicle: bluerov2_heavy` needs no file.
install(DIRECTORY scenarios studies tunings vehicles DESTINATION ${CMAKE_INSTALL_DATADIR}/rovsmc
        FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY examples/vehicles DESTINATION ${CMAKE_INSTALL_DATADIR}/rovsmc/examples
        FILES_MATCHING PATTERN "*.yaml")
install(PROGRAMS python/rovsmc_plot.py python/rovsmc_study_plot.py python/rovsmc_tune_plot.py
        python/rovsmc_study_table.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rovsmc)
# The modules the two scripts import from their own directory.
install(FILES python/rovsmc_data.py python/rovsmc_figures.py python/rovsmc_report.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/rovsmc)
install(EXPORT rovsmcTargets NAMESPACE rovsmc:: FILE rovsmcTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rovsmc)
configure_package_config_file(cmake/rovsmcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rovsmcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rovsmc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rovsmcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rovsmcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rovsmcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rovsmc)

# ---------------------------------------------------------------------------------------------
if(ROVSMC_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---------------------------------------------------------------------------------------------
# A controller plugin (rovsmc/rovsmc_plugin.h, docs/plugins.md) from one C99 source: a MODULE
# library for dlopen that needs only the header, not the library. No FP contraction (the same
# bits on every CPU, as the library) and the library's sanitizers, so a test that runs the
# plugin checks its code too.
function(rovsmc_add_plugin target source)
  add_library(${target} MODULE ${source})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    C_VISIBILITY_PRESET hidden)
  target_compile_options(${target} PRIVATE
    $<$<C_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wconversion -ffp-contract=off>
    $<$<BOOL:${ROVSMC_WARNINGS_AS_ERRORS}>:-Werror>)
  target_link_libraries(${target} PRIVATE m)
  if(ROVSMC_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${ROVSMC_SANITIZE}
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${ROVSMC_SANITIZE})
  endif()
endfunction()

# ---------------------------------------------------------------------------------------------
if(ROVSMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ROVSMC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(ROVSMC_PYTHON)
  # Its build files apart from BUILD/python, which holds only the module and its stubs.
  add_subdirectory(python/bindings python-bindings)
endif()

if(ROVSMC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
