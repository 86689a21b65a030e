# The Python module `rovsmc` (docs/python.md): built into BUILD/python, so that
# `PYTHONPATH=build/release/python python3 -c "import rovsmc"` works from the source tree, and
# installed where the interpreter (Debian's /usr/bin/python3 unless Python3_EXECUTABLE says
# otherwise; see the top-level CMakeLists.txt) finds it.
if(NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "ROVSMC_PYTHON needs pybind11 (pybind11-dev) and a Python 3 with numpy and "
    "its headers (python3-dev, python3-numpy); found Python3 '${Python3_EXECUTABLE}' "
    "(numpy: ${Python3_NumPy_FOUND}), pybind11: ${pybind11_FOUND}. scripts/install-deps installs "
    "them; or configure with -DROVSMC_PYTHON=OFF")
endif()
message(STATUS "rovsmc Python module: ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
  "numpy ${Python3_NumPy_VERSION}), pybind11 ${pybind11_VERSION}")

set(ROVSMC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
# NO_EXTRAS: no LTO of the module (the library it links is not LTO-built, and GCC's lto-wrapper
# warns on every link) and no strip (the build type decides about symbols).
pybind11_add_module(rovsmc_python NO_EXTRAS module.cpp)
set_target_properties(rovsmc_python PROPERTIES OUTPUT_NAME rovsmc
  LIBRARY_OUTPUT_DIRECTORY ${ROVSMC_PYTHON_DIR})
# src/json_documents.hpp: metrics.json and summary.json as values (Run.metrics, Study.summary
# typed, not read back from their text).
target_include_directories(rovsmc_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
# rovsmc_tune: rovsmc.tune (static, so position-independent for the module).
set_target_properties(rovsmc_tune PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(rovsmc_python PRIVATE rovsmc::rovsmc rovsmc_tune
  nlohmann_json::nlohmann_json rovsmc_build_options)
# rovsmc.__version__: the project's version, as `rovsmc --version` gives it.
target_compile_definitions(rovsmc_python PRIVATE ROVSMC_VERSION="${PROJECT_VERSION}")
# The stubs beside the module, for editors and type checkers.
configure_file(rovsmc.pyi ${ROVSMC_PYTHON_DIR}/rovsmc.pyi COPYONLY)

# Where the interpreter looks for modules under the install prefix (Debian:
# PREFIX/lib/python3.X/dist-packages, on sys.path for /usr/local).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '.', 'base': '.'}))"
  OUTPUT_VARIABLE _rovsmc_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX REPLACE "^\\./" "" _rovsmc_platlib "${_rovsmc_platlib}")
string(REGEX REPLACE "^local/" "" _rovsmc_platlib "${_rovsmc_platlib}")
set(ROVSMC_PYTHON_INSTALL_DIR "${_rovsmc_platlib}" CACHE STRING
  "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS rovsmc_python LIBRARY DESTINATION ${ROVSMC_PYTHON_INSTALL_DIR})
install(FILES rovsmc.pyi DESTINATION ${ROVSMC_PYTHON_INSTALL_DIR})

if(ROVSMC_BUILD_TESTS AND ROVSMC_BUILD_APPS)
  add_executable(rovsmc_kernel_trace ${PROJECT_SOURCE_DIR}/tests/python/kernel_trace.cpp)
  target_link_libraries(rovsmc_kernel_trace PRIVATE rovsmc::rovsmc rovsmc_build_options)

  set(_rovsmc_pytest_env
    PYTHONPATH=${ROVSMC_PYTHON_DIR}
    ROVSMC_CLI=$<TARGET_FILE:rovsmc_cli>
    ROVSMC_KERNEL_TRACE=$<TARGET_FILE:rovsmc_kernel_trace>
    ROVSMC_PD_PLUGIN=$<TARGET_FILE:rovsmc_pd_plugin>
    ROVSMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    MPLBACKEND=Agg)
  # One ctest entry per test file, so that ctest -j runs them side by side.
  foreach(_test run errors kernel study interrupt plant external)
    add_test(NAME python_${_test}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${PROJECT_SOURCE_DIR}/tests/python/test_${_test}.py
      WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(python_${_test} PROPERTIES LABELS python
      ENVIRONMENT "${_rovsmc_pytest_env}" TIMEOUT 300)
  endforeach()
  foreach(_example compare_controllers hil_loop)
    add_test(NAME example_python_${_example}
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${_example}.py
              --out ${PROJECT_BINARY_DIR}/python_examples
      WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(example_python_${_example} PROPERTIES LABELS "python;example"
      ENVIRONMENT "${_rovsmc_pytest_env}" TIMEOUT 300)
  endforeach()
  # hil_loop.py on the scenario's own plant of other vehicles: the Heavy's eight thrusters and a
  # user's six-thruster vectored BlueROV2.
  foreach(_scenario scenarios/bluerov2_heavy.yaml
                    examples/vehicles/bluerov2_vectored6_scenario.yaml)
    get_filename_component(_name ${_scenario} NAME_WE)
    add_test(NAME example_python_hil_loop_${_name}
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/hil_loop.py
              --scenario ${PROJECT_SOURCE_DIR}/${_scenario}
      WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(example_python_hil_loop_${_name} PROPERTIES LABELS "python;example"
      ENVIRONMENT "${_rovsmc_pytest_env}" TIMEOUT 300)
  endforeach()
endif()
