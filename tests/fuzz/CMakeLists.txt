# libFuzzer targets (BEAMLQR_BUILD_FUZZERS, clang): every target of the build is compiled
# with coverage instrumentation and AddressSanitizer + UBSan (top-level CMakeLists.txt);
# these link libFuzzer's main. scripts/fuzz builds and runs them on tests/fuzz/corpus/.
function(beamlqr_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} beamlqr_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

beamlqr_add_fuzzer(cli_parser_fuzzer beamlqr_cli_commands)
beamlqr_add_fuzzer(care_input_fuzzer beamlqr::control)
beamlqr_add_fuzzer(care_scaling_fuzzer beamlqr::control)
