# libFuzzer targets of the parsers (docs/design.md, "Sanitizer and fuzz builds"); only with
# -DFIELDTRACK_FUZZ=ON and clang, in their own build directory (build-san, which
# scripts/sanitize.sh makes). Each target is one reader and its contract;
# tests/fuzz/make_corpus.sh builds their seed corpora from a Release build's own outputs,
# tests/fuzz/run_fuzzers.sh runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FIELDTRACK_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake ...")
endif()

# ft_add_fuzzer(NAME SOURCE LIBS...): NAME_fuzz, linked with libFuzzer's main.
function(ft_add_fuzzer name source)
  add_executable(${name}_fuzz ${source})
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY FT_FUZZERS ${name}_fuzz)
endfunction()

ft_add_fuzzer(scenario_yaml scenario_yaml_fuzz.cc ft_experiments)
ft_add_fuzzer(set_spec set_spec_fuzz.cc ft_experiments)
ft_add_fuzzer(vary_spec vary_spec_fuzz.cc ft_experiments)
ft_add_fuzzer(reference_csv reference_csv_fuzz.cc ft_controller)
ft_add_fuzzer(batch_manifest batch_manifest_fuzz.cc ft_experiments)
ft_add_fuzzer(failure_json failure_json_fuzz.cc ft_experiments)
ft_add_fuzzer(samples_csv samples_csv_fuzz.cc ft_video)
ft_add_fuzzer(measurement_log measurement_log_fuzz.cc ft_engine)

get_property(fuzzers GLOBAL PROPERTY FT_FUZZERS)
add_custom_target(fuzzers DEPENDS ${fuzzers})
