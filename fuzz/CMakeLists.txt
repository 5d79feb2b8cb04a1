# libFuzzer harnesses (clang only): configure with -DPUSHGRASP_FUZZ=ON and clang++ (scripts/test.sh
# does, in build-asan). Each harness's seed corpus is fuzz/corpus/<name>/; docs in fuzz/README.md.
foreach(name fuzz_scenario fuzz_polygon fuzz_candidates_csv fuzz_simulate fuzz_dxf fuzz_svg fuzz_part)
  add_executable(${name} ${name}.cc)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scenario PRIVATE pushgrasp::scenario)
target_link_libraries(fuzz_polygon PRIVATE pushgrasp::evaluator)
target_link_libraries(fuzz_candidates_csv PRIVATE pushgrasp::candidates)
target_link_libraries(fuzz_simulate PRIVATE pushgrasp::evaluator)
# The part-file harnesses share part_file_harness.h.
foreach(name fuzz_dxf fuzz_svg fuzz_part)
  target_link_libraries(${name} PRIVATE pushgrasp::scenario)
endforeach()
