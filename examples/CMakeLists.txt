# Examples of the controller kernel as a vehicle would use it: from C (rovsmc_c.h) and from C++
# (sampled_controller.hpp) in a fixed-rate loop against the plant model. Built with the project and run
# as short tests.
add_executable(rovsmc_c_controller c_controller.c)
set_target_properties(rovsmc_c_controller PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF
  LINKER_LANGUAGE CXX)  # the library is C++: link with the C++ runtime
target_link_libraries(rovsmc_c_controller PRIVATE rovsmc::rovsmc m)
target_compile_options(rovsmc_c_controller PRIVATE
  $<$<C_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wconversion>
  $<$<BOOL:${ROVSMC_WARNINGS_AS_ERRORS}>:-Werror>)

add_executable(rovsmc_vehicle_loop vehicle_loop.cpp)
target_link_libraries(rovsmc_vehicle_loop PRIVATE rovsmc::rovsmc rovsmc_build_options)

# A controller plugin (docs/plugins.md): PD with gravity compensation, loaded with dlopen
# (tests/test_plugin_controller.cpp runs it).
rovsmc_add_plugin(rovsmc_pd_plugin plugin/pd_plugin.c)
# The paper's SMC law as a plugin, on the estimator's estimates: with law.update continuous it
# reproduces the smc controller (docs/plugins.md, "Reproducing smc"; tests/test_plugin_smc.cpp).
rovsmc_add_plugin(rovsmc_smc_plugin plugin/smc_plugin.c)

if(ROVSMC_BUILD_TESTS)
  add_test(NAME example_c_controller COMMAND rovsmc_c_controller)
  add_test(NAME example_vehicle_loop COMMAND rovsmc_vehicle_loop 15)
  set_tests_properties(example_c_controller example_vehicle_loop PROPERTIES LABELS example)
endif()
