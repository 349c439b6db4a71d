# libFuzzer targets of the input readers (ROCKET6_FUZZ=ON, clang only; see scripts/fuzz.sh).
# Everything is compiled with -fsanitize=fuzzer-no-link,address,undefined (top level); the
# targets link libFuzzer's main.
foreach(target fuzz_scenario_yaml fuzz_cadac_deck fuzz_cadac_table fuzz_table_file fuzz_daveml)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rocket6_cadac rocket6_output)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
foreach(target fuzz_scenario_yaml fuzz_cadac_deck)
  target_compile_definitions(${target} PRIVATE
    ROCKET6_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
