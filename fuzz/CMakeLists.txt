# libFuzzer targets: the scenario parser from YAML text, and --set overrides on the default
# scenario. clang++ only (preset fuzz); scripts/fuzz builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ROVSMC_BUILD_FUZZERS needs clang++ for libFuzzer: use the preset fuzz")
endif()
# Coverage feedback from the library, where the parser is; the fuzzer's main in each target.
target_compile_options(rovsmc PRIVATE -fsanitize=fuzzer-no-link)
foreach(name scenario_yaml scenario_override)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE rovsmc::rovsmc rovsmc_build_options)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
